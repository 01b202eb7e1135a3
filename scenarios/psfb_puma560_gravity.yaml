# PUMA 560 holding and tracking a gravity-loaded motion under the adaptive
# PSFB controller, in continuous time (docs/arms.md). Trajectory: a
# two-harmonic Fourier series per joint (10 s period) about
# q = [0, -0.6, 0.9, 0, 0.6, 0] rad, where gravity loads the shoulder and
# elbow. The gains are those of scenarios/psfb_puma560_gravity_1khz.yaml.
#
# Gains: found by `rlfj tune` in two passes at the held equilibrium of q_d(0)
# (objective: the larger of the 1 kHz sampled loop's spectral radius, forward
# Euler controller step, and exp(T Re lambda) of the continuous loop):
#   1. from imi2's tuned PSFB values (scenarios/paper_imi2_tuned.yaml) as one
#      value per block, --max-factor 10, 300 evaluations: radius 3.5e5 -> 105;
#   2. the same set written per joint, --max-factor 100, 800 evaluations:
#      radius 105 -> 0.999563 (stable sampled), continuous rightmost mode
#      -0.439 +- 1.951j rad/s, fastest |lambda| 3905 1/s.
# Start: the excursion is ramped in by (1 - exp(-0.05 t^4)) (trajectory c),
# so q_d starts at rest at the offsets, and the arm starts held there
# (initial_state: held_equilibrium: q_m = q + K_m^-1 G(q), the controller's
# filters settled). Without both, the filters start at 0 and the first
# 0.35 s needed up to 4 645 N m (docs/arms.md).
# Adaptation is off (Gamma = 0) and the estimates start at the nominal model:
# with Gamma = 1e-3 on Phi_v the same run drifts to 55 deg of error
# (docs/arms.md), so no adaptation gain has been found for this arm yet.
name: psfb_puma560_gravity
description: PUMA 560 tracking a gravity-loaded Fourier motion, PSFB in continuous time, the gains of psfb_puma560_gravity_1khz (see its header), adaptation off
robot: puma560
controller:
  name: psfb
  gains:
    k: [0.0594605, 0.0297302, 0.475684, 0.00185814, 0.237842, 0.00743256]
    Psi: [0.957603, 0.957603, 0.239401, 0.478801, 0.0299251, 0.0149625]
    k_L: [8, 1, 400, 8, 0.08, 0.5]
    k_m: [32, 8, 64, 8, 0.02, 0.25]
    alpha1: 1.5026
    alpha2: 48
    alpha3: 12
    k_f1: 0.878126
    k_f2: 4
    k_n2: 3.2e-06
    k_n3: 6.4e-08
    k_n4: 8e-08
    k_n5: 3.2e-07
    k_n6: 1.6e-07
    Gamma: 0
    Gamma_L: 0
    Gamma_f: 0
    Phi_v_hat0: nominal
    theta_L_hat0: nominal
    theta_f_hat0: nominal
trajectory:
  type: fourier
  omega_f: 0.6283185307179586
  c: 0.05
  joints:
    - {offset: 0.0, a: [0.3, 0.1], b: [0, 0]}
    - {offset: -0.6, a: [0.2, -0.1], b: [0, 0]}
    - {offset: 0.9, a: [-0.25, 0.1], b: [0, 0]}
    - {offset: 0.0, a: [0.3, 0.1], b: [0, 0]}
    - {offset: 0.6, a: [0.2, -0.1], b: [0, 0]}
    - {offset: 0.0, a: [0.3, 0.1], b: [0, 0]}
initial_state: held_equilibrium
duration: 20
mode: continuous
outputs:
  log_rate: 100
  steady_state_window: 5
