# Study (a), second box (docs/gain_search.md): the first search
# (psfb_imi2_chirp.yaml) found its only survivors of the 60 s at the edges of
# its box (alpha1 and Psi1 near /10, alpha2 near x10 of Table II), all over
# the torque and deflection limits. This box extends the first one past those
# edges: k1 and k_m1 up to x100, Psi1 and alpha1 down to /100 (up to x1),
# alpha2 from x1 up to x100, k_n3 and k_n6 up to x1000 of Table II; the
# other gains as before (/10..x10). Same
# scenario, limits and horizon.
# Run: rlfj sweep scenarios/searches/psfb_imi2_chirp_wide.yaml -o OUT --threads 2
name: psfb_imi2_chirp_wide
base: ../paper_imi2.yaml
set:
  duration: 60
  outputs.steady_state_window: 10
  stop_when.max_abs_u: 10000
seed: 2027
search:
  gains:
    - {key: "controller.gains.k[0]", low: 0.305, high: 305}
    - {key: "controller.gains.k[1]", low: 0.1625, high: 16.25}
    - {key: "controller.gains.Psi[0]", low: 0.013, high: 1.3}
    - {key: "controller.gains.Psi[1]", low: 0.185, high: 18.5}
    - {key: "controller.gains.k_L[0]", low: 4, high: 400}
    - {key: "controller.gains.k_L[1]", low: 0.7, high: 70}
    - {key: "controller.gains.k_m[0]", low: 6.7, high: 6700}
    - {key: "controller.gains.k_m[1]", low: 4, high: 400}
    - {key: controller.gains.alpha1, low: 0.017, high: 1.7}
    - {key: controller.gains.alpha2, low: 0.6, high: 60}
    - {key: controller.gains.alpha3, low: 0.125, high: 12.5}
    - {key: controller.gains.k_f1, low: 0.1, high: 10}
    - {key: controller.gains.k_f2, low: 0.5, high: 50}
    - {key: controller.gains.k_n2, low: 0.00015, high: 0.15}
    - {key: controller.gains.k_n3, low: 1.0e-7, high: 1.0e-3}
    - {key: controller.gains.k_n4, low: 5.0e-7, high: 5.0e-4}
    - {key: controller.gains.k_n5, low: 7.5e-6, high: 7.5e-3}
    - {key: controller.gains.k_n6, low: 1.0e-5, high: 1.0e-1}
  candidates: 1500
  refine: {rounds: 2, parents: 10, children: 20, step: 0.05, shrink: 0.5}
  objective: max_ss_error_deg
  limits: {max_abs_u: 500, max_abs_deflection_deg: 20}
