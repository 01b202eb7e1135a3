# The stabilising Table II variant of issue 15 item 5 over 20 s of the chirp,
# in continuous time. Gains: Table II of the paper as read in
# scenarios/paper_imi2.yaml, with k_n2 = 0.15 (100x the printed 0.0015),
# k_f1 = 2 (printed 1), Psi = [1.3, 3.7] and k = [3.05, 3.25] (printed
# Psi2 = 1.85, k2 = 1.625): the set found by the independent study of issue 16
# (a separate implementation of the paper), which stays bounded along the
# chirp. k_n3..k_n6 are as printed. Same gains as scenarios/paper_imi2_stiff.yaml
# (its first second, with the accuracy check); here the whole run that
# issue 15 times (docs/simulation.md, "Stiff continuous runs"). The closed
# loop is stiff (|lambda| up to ~5e6 1/s): 0.7 M CVODE steps, about 30 s of
# CPU with the atol below; not part of scripts/demo; its first 0.2 s is
# tests/stiff_variant_test.
name: paper_imi2_variant_continuous
description: Table II with k_n2 = 0.15, k_f1 = 2, Psi = [1.3, 3.7], k = [3.05, 3.25]; eq. (98) chirp, continuous, 20 s
robot: imi2
controller:
  name: psfb
  gains:
    k: [3.05, 3.25]
    Psi: [1.3, 3.7]
    k_L: [40, 7]
    k_m: [67, 40]
    alpha1: 1.7
    alpha2: 0.6
    alpha3: 1.25
    k_f1: 2
    k_f2: 5
    k_n2: 0.15
    k_n3: 1.0e-6
    k_n4: 5.0e-6
    k_n5: 7.5e-5
    k_n6: 1.0e-4
    J_bar: 3
    K_m_bar: 200
    Gamma: [0.19, 0.04, 0.001, 0.31, 0, 0.10, 0, 0, 0, 0]
    Gamma_L: [3.1, 6.4, 6.4, 0, 55, 25]
    Gamma_f: [0.0005, 1.0e-5, 0.06, 1.0e-6, 5.0e-5, 1.0e-6]
trajectory:
  type: smooth_start_chirp
  amplitude: 1.0
  omega: 2.5
  c: 0.01
duration: 20
mode: continuous
tolerances:
  rtol: 1e-10
  # One atol per closed-loop state: q, qdot, q_m, qdot_m (2 each), then the
  # 40 controller states. 1e-9 on the velocities, 1e-10 elsewhere: with 1e-10
  # on every state the steps are chosen for qdot_m2's error and shrink to
  # ~0.3 us; the run did not finish (t = 13.59 s after 419 s CPU). With this
  # vector it finishes (0.7 M steps); its states are as far from an
  # rtol = atol = 1e-11 run as the uniform 1e-10's within a factor 2, its
  # logged u 2-4x further (docs/simulation.md, "Stiff continuous runs").
  atol: [1e-10, 1e-10, 1e-9, 1e-9, 1e-10, 1e-10, 1e-9, 1e-9,
         1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10]
  max_steps: 5000000
outputs:
  log_rate: 100
  steady_state_window: 5
