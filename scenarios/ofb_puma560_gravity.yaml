# PUMA 560 holding and tracking a gravity-loaded motion under the
# output-feedback (OFB) controller of Section 5, in continuous time (docs/arms.md):
# link positions only, the actuator observed. Trajectory: a two-harmonic
# Fourier series per joint (10 s period) about
# q = [0, -0.6, 0.9, 0, 0.6, 0] rad, the PSFB scenario's. The gains are those of
# scenarios/ofb_puma560_gravity_1khz.yaml.
#
# Observer gain k_o (docs/ofb.md): the paper's is K_m (here 600..10000), with
# which no stable OFB set was found for these arms; k_o is of order 1 here.
# Gains: `rlfj tune` at 1 kHz from one value per block, k = 1, Psi = 0.5,
# k_o = 1, alpha = (2, 6, 4), k_s = 30, k_n7 = 1e-9, k_n8 = 1e-13 (the
# start of the earlier OFB searches of docs/arms.md with k_o = 1 for K_m):
#   rlfj tune START.yaml -o OUT.yaml --rate 1000 --max-factor 1000 --evaluations 400
# Its report:
# Objective: spectral radius of the sampled-data loop (1000 Hz, forward Euler controller step) and the continuous loop's exp(T Re lambda) linearised
#   at rest at q_d0 = [0, -0.6, 0.9, 0, 0.6, 0] (the held equilibrium), neutral adaptation modes excluded
#   (verify/gain_tuning.h).
# Constraints: each tuned gain within [g0/1000, g0*1000] of the start above; adaptation gains untouched.
# Method: deterministic compass search on log(g/g0), steps x2 halved to x1.01; 400 evaluations.
# Result: spectral radius 1.011408763 -> 0.995107375 +- 3.3e-15; continuous rightmost mode -4.925+108.7j rad/s,
#   fastest |lambda| 3909 1/s. Changes:
#   Psi[0]: 0.5 -> 0.0441942 (x0.08839)
#   alpha1[0]: 2 -> 0.002 (x0.001)
#   alpha2[0]: 6 -> 12 (x2)
#   alpha3[0]: 4 -> 0.176777 (x0.04419)
#   k_s[0]: 30 -> 240 (x8)
#   k_n7[0]: 1e-09 -> 1e-12 (x0.001)
#   k_n8[0]: 1e-13 -> 3.125e-15 (x0.03125)
#   k_o[0]: 1 -> 0.5 (x0.5)
# Rest point of the result: |f(X0)| = 9.61e-12, 0.41 times what one ulp of every state changes in f: an equilibrium to rounding (the gains amplify it)
# Start: the excursion is ramped in by (1 - exp(-0.05 t^4)) (trajectory c),
# so q_d starts at rest at the offsets, and the arm starts held there
# (initial_state: held_equilibrium: q_m = q + K_m^-1 G(q), the controller's
# states settled). Adaptation is off (Gamma = 0), the estimates at the
# nominal model.
name: ofb_puma560_gravity
description: PUMA 560 tracking a gravity-loaded Fourier motion, OFB in continuous time, the gains of ofb_puma560_gravity_1khz (see its header), adaptation off
robot: puma560
controller:
  name: ofb
  gains:
    k: 1
    Psi: 0.0441942
    k_o: 0.5
    alpha1: 0.002
    alpha2: 12
    alpha3: 0.176777
    k_s: 240
    k_n7: 1e-12
    k_n8: 3.125e-15
    Gamma: 0
    Phi_v_hat0: nominal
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
