# UR5e (6 DOF) holding and tracking a gravity-loaded motion under the PSFB
# controller, sampled at 1 kHz (docs/arms.md). Trajectory: a two-harmonic
# Fourier series per joint (10 s period) about
# q = [0, -1.2, 1.3, -1.6, -1.57, 0] rad, where gravity loads the shoulder
# and elbow. Measurement: a 19-bit link encoder (assumed), motor positions
# exact.
#
# Gains: the PUMA's tuned per-joint set (scenarios/psfb_puma560_gravity_1khz.yaml,
# found by `rlfj tune` in two passes, 1 100 evaluations) joint for joint,
# with k_n2 halved (3.2e-6 -> 1.6e-6). As carried over, the set is stable in
# continuous time at the held equilibrium of q_d(0) but not sampled at 1 kHz
# (radius 1.3017, forward Euler). Single-gain probes with
# `rlfj verify gains --rate 1000` (x0.25..x10 on one block or joint, 30
# probes) showed the radius depends on k_n2 (x2: 3.56, x4: 8.09) and on the
# wrist's joint 4, hardly on the others; k_n2 x0.5 gives a 1 kHz radius of
# 0.999562862 +- 2e-9 (stable) and keeps the continuous rightmost mode at
# -0.439 +- 1.951j rad/s, fastest |lambda| 2326 1/s (the wrist's light
# links on the joint stiffness). The 20 s 1 kHz run below survives
# (docs/arms.md). An `rlfj tune` pass from the carried-over set
# (--max-factor 10) was stopped unfinished in favour of this.
# Start: the excursion is ramped in by (1 - exp(-0.05 t^4)) (trajectory c),
# so q_d starts at rest at the offsets, and the arm starts held there
# (initial_state: held_equilibrium: q_m = q + K_m^-1 G(q), the controller's
# filters settled).
# Adaptation is off (Gamma = 0) and the estimates start at the nominal model,
# as for the PUMA.
name: psfb_ur5e_gravity_1khz
description: UR5e tracking a gravity-loaded Fourier motion, PSFB at 1 kHz with a 19-bit link encoder, the PUMA tuned gains with k_n2 halved (see header), adaptation off
robot: ur5e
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
    k_n2: 1.6e-06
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
    - {offset: -1.2, a: [0.2, -0.1], b: [0, 0]}
    - {offset: 1.3, a: [-0.25, 0.1], b: [0, 0]}
    - {offset: -1.6, a: [0.3, 0.1], b: [0, 0]}
    - {offset: -1.57, a: [0.2, -0.1], b: [0, 0]}
    - {offset: 0.0, a: [0.3, 0.1], b: [0, 0]}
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
