# Continuous-time comparison for the paper's experiment: Table II with every
# nonlinear damping gain k_n2..k_n6 raised 100x. Of the sets tried (README,
# "Why no gain set reproduces Table I here") it is the only one that stays
# bounded along the printed chirp - but its closed loop is stiff (fastest
# |lambda| = 4.2e7 1/s at rest), so it is stable sampled only near 1 MHz and
# is simulated here in continuous time (CVODE BDF with the exact Jacobian).
# Slow: the stiffness costs CVODE millions of steps late in the run (over 20
# minutes for 58 s of the 60 on this machine); not part of scripts/demo.
name: paper_imi2_damped_continuous
description: Table II with k_n2..k_n6 x100, eq. (98) chirp, continuous time
robot: imi2
controller:
  name: psfb
  gains:
    k: [3.05, 1.625]
    Psi: [1.3, 1.85]
    k_L: [40, 7]
    k_m: [67, 40]
    alpha1: 1.7
    alpha2: 0.6
    alpha3: 1.25
    k_f1: 1
    k_f2: 5
    k_n2: 0.15
    k_n3: 0.0001
    k_n4: 0.0005
    k_n5: 0.0075
    k_n6: 0.01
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
duration: 60
mode: continuous
tolerances:
  rtol: 1e-10
  atol: 1e-10
  max_steps: 5000000
outputs:
  log_rate: 100
  steady_state_window: 10
