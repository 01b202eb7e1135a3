# UR5e (6 DOF) holding and tracking a gravity-loaded motion under the
# output-feedback (OFB) controller of Section 5, sampled at 1 kHz (docs/arms.md):
# link positions only, the actuator observed. Trajectory: a two-harmonic
# Fourier series per joint (10 s period) about
# q = [0, -1.2, 1.3, -1.6, -1.57, 0] rad, the PSFB scenario's. Measurement: a 19-bit link
# encoder (assumed).
#
# Observer gain k_o (docs/ofb.md): the paper's is K_m (here 600..10000), with
# which no stable OFB set was found for these arms; k_o is of order 1 here.
# Gains: `rlfj tune` at 1 kHz from one value per block, k = 1, Psi = 0.5,
# k_o = 1, alpha = (2, 6, 4), k_s = 30, k_n7 = 1e-9, k_n8 = 1e-13 (the
# start of the earlier OFB searches of docs/arms.md with k_o = 1 for K_m):
#   rlfj tune START.yaml -o OUT.yaml --rate 1000 --max-factor 1000 --evaluations 400
# Its report:
# Objective: spectral radius of the sampled-data loop (1000 Hz, forward Euler controller step) and the continuous loop's exp(T Re lambda) linearised
#   at rest at q_d0 = [0, -1.2, 1.3, -1.6, -1.57, 0] (the held equilibrium), neutral adaptation modes excluded
#   (verify/gain_tuning.h).
# Constraints: each tuned gain within [g0/1000, g0*1000] of the start above; adaptation gains untouched.
# Method: deterministic compass search on log(g/g0), steps x2 halved to x1.01; 401 evaluations.
# Result: spectral radius 1.016531514 -> 0.994582819 +- 1.1e-13; continuous rightmost mode -5.432+108.2j rad/s,
#   fastest |lambda| 2331 1/s. Changes:
#   k[0]: 1 -> 2.59368 (x2.594)
#   Psi[0]: 0.5 -> 0.0202631 (x0.04053)
#   alpha1[0]: 2 -> 0.002 (x0.001)
#   alpha2[0]: 6 -> 13.0861 (x2.181)
#   alpha3[0]: 4 -> 0.004 (x0.001)
#   k_s[0]: 30 -> 142.705 (x4.757)
#   k_n7[0]: 1e-09 -> 1.07635e-07 (x107.6)
#   k_n8[0]: 1e-13 -> 5e-11 (x500)
#   k_o[0]: 1 -> 0.64842 (x0.6484)
# Rest point of the result: |f(X0)| = 3.59e-11, 0.42 times what one ulp of every state changes in f: an equilibrium to rounding (the gains amplify it)
# Start: the excursion is ramped in by (1 - exp(-0.05 t^4)) (trajectory c),
# so q_d starts at rest at the offsets, and the arm starts held there
# (initial_state: held_equilibrium: q_m = q + K_m^-1 G(q), the controller's
# states settled). Adaptation is off (Gamma = 0), the estimates at the
# nominal model.
name: ofb_ur5e_gravity_1khz
description: UR5e (6 DOF) tracking a gravity-loaded Fourier motion, OFB at 1 kHz with a 19-bit link encoder, gains by rlfj tune (see header), adaptation off
robot: ur5e
controller:
  name: ofb
  gains:
    k: 2.59368
    Psi: 0.0202631
    k_o: 0.64842
    alpha1: 0.002
    alpha2: 13.0861
    alpha3: 0.004
    k_s: 142.705
    k_n7: 1.07635e-07
    k_n8: 5e-11
    Gamma: 0
    Phi_v_hat0: nominal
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
