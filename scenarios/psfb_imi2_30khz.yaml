# The PSFB of Sections 3-4 on the experiment of Section 6 at the lowest sample
# rate at which rlfj found it to survive the printed chirp (issue 4: "report the
# comparison at the lowest rate that works and in continuous time").
#
# Gains: the link side (k, Ψ, α1..α3, Γ) of scenarios/ofb_imi2.yaml — the PSFB
# and the OFB share the link-side design (codegen/link_design.cc), and Table
# II's k = 3.05 / 1.625 lets χ's α1 M η part outweigh α2 k M η (29) — and the
# actuator side (k_L, k_m, k_f1, k_f2, k_n2..k_n6, Γ_L, Γ_f) of Table II as
# printed. rlfj verify gains: stable at rest in continuous time (rightmost
# −0.446 ± 2.168j rad/s, fastest |λ| 5990 1/s); sampled with the Euler step,
# spectral radius 1.4156 at 2.5 kHz, 0.99991 at 5 kHz, 0.99996 at 10 kHz.
# Along the chirp (quantised link encoders): fails at t = 0.046 s (2.5 kHz),
# 2.36 s (5 kHz), 2.96 s (10 kHz), 3.04 s (20 kHz); completes 60 s at 30 kHz
# and 50 kHz, and in continuous time. The same gains with the estimates at the
# truth (emk) track to 4e-4 deg at 30 kHz: the PSFB's remaining error is its
# adaptation from zero initial estimates.
name: psfb_imi2_30khz
description: Section 6 (eq. (98) chirp, quantised encoders) under the adaptive PSFB with the link-side gains of ofb_imi2 and Table II actuator gains, sampled at 30 kHz - the lowest rate tried at which it survives the chirp
robot: imi2
controller:
  name: psfb
  gains:
    k: 30
    Psi: 0.1
    k_L: [40, 7]
    k_m: [67, 40]
    alpha1: 8
    alpha2: 6
    alpha3: 8
    k_f1: 1
    k_f2: 5
    k_n2: 0.0015
    k_n3: 1.0e-6
    k_n4: 5.0e-6
    k_n5: 7.5e-5
    k_n6: 1.0e-4
    J_bar: 3
    K_m_bar: 200
    Gamma: [0.19, 0.04, 0.001, 0.31, 0, 0, 0.04, 0.001, 0, 0.31]
    Gamma_L: [3.1, 6.4, 6.4, 0, 55, 25]
    Gamma_f: [0.0005, 1.0e-5, 0.06, 1.0e-6, 5.0e-5, 1.0e-6]
trajectory:
  type: smooth_start_chirp
  amplitude: 1.0
  omega: 2.5
  c: 0.01
duration: 60
mode: sampled
sample_rate: 30000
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
