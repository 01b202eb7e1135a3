# Start point for the output-feedback scenario (Section 5, docs/ofb.md): the
# experiment of Section 6 (eq. (98) chirp as printed, 2.5 kHz, quantised link
# encoders) under the adaptive OFB controller, which measures q only and knows
# J, B, K_m (from robots/imi2.yaml). The paper gives no OFB gains.
#
# How these gains were chosen (the OFB's own gains k_s, k_n7, k_n8 have no
# printed values; Table II's link-side gains are unstable at rest here too):
# `rlfj verify gains` on a grid k ∈ {10, 30, 100}, Ψ ∈ {0.1, 0.5},
# α1 ∈ {0.3, 1}, α2 ∈ {1, 3} (α3 = 1, k_s = 20, k_n7 = 1e-3, k_n8 = 1e-7) and
# k_n7 ∈ {1e-4, 1e-3, 1e-2} × k_n8 ∈ {1e-8, 1e-7, 1e-6} × k_s ∈ {5, 20, 50}.
# Stability at rest needs α2 k M to dominate the α1 M η part of χ (26) —
# the role of k in (29) — while k = 100 or Ψ = 0.5 make the loop too fast for
# 2.5 kHz (|λ| ≥ 1.2e4 1/s). The one grid point stable both in continuous time
# and at 2.5 kHz (spectral radius 0.99998) is this file; scenarios/ofb_imi2.yaml
# is `rlfj tune` from here.
#
# Γ: Table II's Γ1..Γ4 on link 1's columns (t1..t4), and the same values on
# link 2's non-zero columns (t2, t3 and its friction t5, which take t2's, t3's
# and t4's values). Table II's literal reading (scenarios/paper_imi2.yaml)
# adapts nothing on link 2; with it the OFB leaves link 2 at 9.6° of error
# (continuous and sampled), with this Γ at 0.08° (continuous, 30 s).
name: ofb_imi2
description: Section 6 setup (eq. (98) chirp, 2.5 kHz, quantised) under the adaptive output-feedback controller of Section 5
robot: imi2
controller:
  name: ofb
  gains:
    k: 30
    Psi: 0.1
    alpha1: 1
    alpha2: 3
    alpha3: 1
    k_s: 20
    k_n7: 1e-3
    k_n8: 1e-7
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
