# Written by: rlfj tune scenarios/ofb_imi2_start.yaml -o scenarios/ofb_imi2.yaml --rate 2500 --scheme euler --max-factor 10
# (then renamed from ofb_imi2_tuned to ofb_imi2, the scenario of record for the OFB).
# Objective: spectral radius of the sampled-data loop (2500 Hz, forward Euler controller step) linearised
#   at rest, neutral adaptation modes excluded (verify/gain_tuning.h).
# Constraints: each tuned gain within [g0/10, g0*10] of scenarios/ofb_imi2_start.yaml; adaptation gains untouched.
# Method: deterministic compass search on log(g/g0), steps x2 halved to x1.01; 292 evaluations.
# Result: spectral radius 0.999980907 -> 0.998432725; continuous rightmost mode -3.842+15.95j rad/s,
#   fastest |lambda| 316.2 1/s. Changes:
#   alpha1[0]: 1 -> 8 (x8)
#   alpha2[0]: 3 -> 6 (x2)
#   alpha3[0]: 1 -> 8 (x8)
#   k_s[0]: 20 -> 32.5605 (x1.628)
#   k_n7[0]: 0.001 -> 0.00110238 (x1.102)
#   k_n8[0]: 1e-07 -> 1.33967e-07 (x1.34)
name: ofb_imi2
description: Section 6 setup (eq. (98) chirp, 2.5 kHz, quantised) under the adaptive output-feedback controller of Section 5 - gains tuned by rlfj tune for 2500 Hz (see header)
robot: imi2
controller:
  name: ofb
  gains:
    k: 30
    Psi: 0.1
    alpha1: 8
    alpha2: 6
    alpha3: 8
    k_s: 32.5605
    k_n7: 0.00110238
    k_n8: 1.33967e-07
    Gamma: [0.19, 0.04, 0.001, 0.31, 0, 0, 0.04, 0.001, 0, 0.31]
trajectory:
  type: smooth_start_chirp
  amplitude: 1.0
  omega: 2.5
  c: 0.01
duration: 60
mode: sampled
sample_rate: 2500
controller_discretisation: euler
measurement:
  link_counts_per_rev: 20000
  motor_counts_per_rev: 0
tolerances:
  rtol: 1e-10
  atol: 1e-10
outputs:
  log_rate: 100
  steady_state_window: 10
