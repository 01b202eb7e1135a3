# Study (a) of issue 15 (docs/gain_search.md): is there a PSFB gain set that
# survives the printed chirp (scenarios/paper_imi2.yaml: eq. (98) as printed,
# 2.5 kHz, Euler controller step, 20000-count link encoders, zero initial
# estimates) within a torque and a deflection limit? The 18 non-adaptive gains
# of Table II are searched on a log scale, each within /10..x10 of the printed
# value (the damping gains k_n2..k_n6 up to x100); the adaptation gains stay
# as printed. Every candidate runs the full 60 s (no shorter screen: most
# fail within 3 s and the stop_when guard ends them, ~20 ms of CPU each).
# Run: rlfj sweep scenarios/searches/psfb_imi2_chirp.yaml -o OUT --threads 2
name: psfb_imi2_chirp
base: ../paper_imi2.yaml
set:
  duration: 60
  outputs.steady_state_window: 10
  stop_when.max_abs_u: 10000
seed: 2026
search:
  gains:
    - {key: "controller.gains.k[0]", low: 0.305, high: 30.5}
    - {key: "controller.gains.k[1]", low: 0.1625, high: 16.25}
    - {key: "controller.gains.Psi[0]", low: 0.13, high: 13}
    - {key: "controller.gains.Psi[1]", low: 0.185, high: 18.5}
    - {key: "controller.gains.k_L[0]", low: 4, high: 400}
    - {key: "controller.gains.k_L[1]", low: 0.7, high: 70}
    - {key: "controller.gains.k_m[0]", low: 6.7, high: 670}
    - {key: "controller.gains.k_m[1]", low: 4, high: 400}
    - {key: controller.gains.alpha1, low: 0.17, high: 17}
    - {key: controller.gains.alpha2, low: 0.06, high: 6}
    - {key: controller.gains.alpha3, low: 0.125, high: 12.5}
    - {key: controller.gains.k_f1, low: 0.1, high: 10}
    - {key: controller.gains.k_f2, low: 0.5, high: 50}
    - {key: controller.gains.k_n2, low: 0.00015, high: 0.15}
    - {key: controller.gains.k_n3, low: 1.0e-7, high: 1.0e-4}
    - {key: controller.gains.k_n4, low: 5.0e-7, high: 5.0e-4}
    - {key: controller.gains.k_n5, low: 7.5e-6, high: 7.5e-3}
    - {key: controller.gains.k_n6, low: 1.0e-5, high: 1.0e-2}
  candidates: 10000
  refine: {rounds: 2, parents: 20, children: 25, step: 0.05, shrink: 0.5}
  objective: max_ss_error_deg
  limits: {max_abs_u: 500, max_abs_deflection_deg: 20}
