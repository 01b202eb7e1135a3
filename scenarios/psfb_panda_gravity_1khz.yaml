# Franka Panda (7 DOF) holding and tracking a gravity-loaded motion under
# the PSFB controller, sampled at 1 kHz (docs/arms.md). Trajectory: a
# two-harmonic Fourier series per joint (10 s period) about
# q = [0, -0.6, 0, -2.2, 0, 1.6, 0.8] rad (inside the joint limits), where
# gravity loads joints 2 to 4. Measurement: a 19-bit link encoder
# (assumed), motor positions exact.
#
# Gains: the PUMA's tuned per-joint set (scenarios/psfb_puma560_gravity_1khz.yaml,
# found by `rlfj tune` in two passes, 1 100 evaluations) carried over joint
# for joint by actuator size: panda joints 1-4 (J = 0.6 kg m^2, K_m = 7000)
# take the PUMA's joints 1, 2, 3, 3; joints 5-7 (J = 0.2, K_m = 2500) its
# joints 4-6. No search was needed: `rlfj verify gains --rate 1000` at the
# held equilibrium of q_d(0) gives the 1 kHz sampled loop (forward Euler
# controller step) a spectral radius of 0.999562888 +- 6.4e-10 (stable) and
# the continuous loop its rightmost mode at -0.439 +- 1.951j rad/s (stable),
# fastest |lambda| 1064 1/s; the 20 s 1 kHz run below survives (docs/arms.md).
# Start: the excursion is ramped in by (1 - exp(-0.05 t^4)) (trajectory c),
# so q_d starts at rest at the offsets, and the arm starts held there
# (initial_state: held_equilibrium: q_m = q + K_m^-1 G(q), the controller's
# filters settled).
# Adaptation is off (Gamma = 0) and the estimates start at the nominal model,
# as for the PUMA.
name: psfb_panda_gravity_1khz
description: Panda tracking a gravity-loaded Fourier motion, PSFB at 1 kHz with a 19-bit link encoder, the PUMA tuned gains carried over (see header), adaptation off
robot: panda
controller:
  name: psfb
  gains:
    k: [0.0594605, 0.0297302, 0.475684, 0.475684, 0.00185814, 0.237842, 0.00743256]
    Psi: [0.957603, 0.957603, 0.239401, 0.239401, 0.478801, 0.0299251, 0.0149625]
    k_L: [8, 1, 400, 400, 8, 0.08, 0.5]
    k_m: [32, 8, 64, 64, 8, 0.02, 0.25]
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
    - {offset: 0.0, a: [-0.25, 0.1], b: [0, 0]}
    - {offset: -2.2, a: [0.3, 0.1], b: [0, 0]}
    - {offset: 0.0, a: [0.2, -0.1], b: [0, 0]}
    - {offset: 1.6, a: [0.3, 0.1], b: [0, 0]}
    - {offset: 0.8, a: [0.2, -0.1], b: [0, 0]}
initial_state: held_equilibrium
duration: 20
mode: sampled
sample_rate: 1000
controller_discretisation: euler
inter_sample_method: erk
measurement:
  link_counts_per_rev: 524288
  motor_counts_per_rev: 0
outputs:
  log_rate: 100
  steady_state_window: 5
