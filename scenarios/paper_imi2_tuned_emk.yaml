# The emk baseline of the comparison: scenarios/paper_imi2_tuned.yaml with
# controller emk (PSFB with the estimates fixed at the true values and the
# adaptation gains zero). Its header below is that of the tuned scenario.
# Written by: rlfj tune scenarios/paper_imi2.yaml -o scenarios/paper_imi2_tuned.yaml --rate 2500 --scheme euler --max-factor 10
# Objective: spectral radius of the sampled-data loop (2500 Hz, forward Euler controller step) linearised
#   at rest, neutral adaptation modes excluded (verify/gain_tuning.h).
# Constraints: each tuned gain within [g0/10, g0*10] of scenarios/paper_imi2.yaml; adaptation gains untouched.
# Method: deterministic compass search on log(g/g0), steps x2 halved to x1.01; 571 evaluations.
# Result: spectral radius 1.000709375 -> 0.999564593; continuous rightmost mode -1.091+3.155j rad/s,
#   fastest |lambda| 52.05 1/s. Changes:
#   k[0]: 3.05 -> 0.831512 (x0.2726)
#   k[1]: 1.625 -> 3.54415 (x2.181)
#   Psi[0]: 1.3 -> 1.24488 (x0.9576)
#   Psi[1]: 1.85 -> 0.193191 (x0.1044)
#   k_L[0]: 40 -> 42.6856 (x1.067)
#   k_L[1]: 7 -> 29.8799 (x4.269)
#   k_m[0]: 67 -> 8.74579 (x0.1305)
#   k_m[1]: 40 -> 5.3357 (x0.1334)
#   alpha1[0]: 1.7 -> 1.77527 (x1.044)
#   alpha2[0]: 0.6 -> 0.613138 (x1.022)
#   alpha3[0]: 1.25 -> 0.638686 (x0.5109)
#   k_f1[0]: 1 -> 2.18102 (x2.181)
#   k_f2[0]: 5 -> 11.1439 (x2.229)
#   k_n2[0]: 0.0015 -> 0.00160071 (x1.067)
#   k_n3[0]: 1e-06 -> 3.83041e-06 (x3.83)
#   k_n4[0]: 5e-06 -> 2.13428e-05 (x4.269)
#   k_n5[0]: 7.5e-05 -> 1.00044e-05 (x0.1334)
#   k_n6[0]: 0.0001 -> 1.33393e-05 (x0.1334)
name: paper_imi2_tuned_emk
description: exact-model-knowledge variant (estimates fixed at the truth, no adaptation) with the tuned gains of paper_imi2_tuned.yaml
robot: imi2
controller:
  name: emk
  gains:
    k: [0.831512, 3.54415]
    Psi: [1.24488, 0.193191]
    k_L: [42.6856, 29.8799]
    k_m: [8.74579, 5.3357]
    alpha1: 1.77527
    alpha2: 0.613138
    alpha3: 0.638686
    k_f1: 2.18102
    k_f2: 11.1439
    k_n2: 0.00160071
    k_n3: 3.83041e-06
    k_n4: 2.13428e-05
    k_n5: 1.00044e-05
    k_n6: 1.33393e-05
    J_bar: 3
    K_m_bar: 200
    Gamma: [0.19, 0.04, 0.001, 0.31, 0, 0.1, 0, 0, 0, 0]
    Gamma_L: [3.1, 6.4, 6.4, 0, 55, 25]
    Gamma_f: [0.0005, 1e-05, 0.06, 1e-06, 5e-05, 1e-06]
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
