# The experiment of Section 6 of the paper, as printed: the IMI two-link arm
# (robots/imi2.yaml, with the corrected M12), the smooth-start sinusoid of
# eq. (98) as printed (a chirp), the adaptive PSFB controller with the gains of
# Table II, all initial estimates zero, sampled at 2.5 kHz like the
# experiment, J_bar = 3 and K_m_bar = 200 (Assumption 2; not in the paper).
#
# Reading of the garbled Table II (our θ has p = 5 per joint, so Γ has n·p = 10
# entries; the paper's θ had p = 7, see Remark 4):
#   Γ: the printed Γ1..Γ7 = 0.19, 0.04, 0.001, 0.31, 0, 0.10, 0 taken literally
#      as the first seven entries, Γ8..Γ10 = 0. Γ5 then sits on link 1's
#      structurally zero column (t5), consistent with Remark 4, and Γ6 on link
#      2's zero column (t1): Φ̂_v of link 2 is not adapted under this reading.
#   Γ_L (order J1, B1, K_m1, J2, B2, K_m2): Γ_L1 = 3.1, the two printed
#      "Γ_L3 = 6.4" read as Γ_L2 and Γ_L3, Γ_L4 (not printed) = 0, Γ_L5 = 55,
#      Γ_L6 = 25.
#   Γ_f (the table's Γ_m, order B1/J1, K_m1/J1, 1/J1, B2/J2, K_m2/J2, 1/J2):
#      Γ_m1..Γ_m6 = 0.0005, 1e-5, 0.06, 1e-6, 5e-5, 1e-6 (all six are printed).
#   Ψ2 = 1.85 (printed as a second "Ψ1"); k_f1 = 1, k_f2 = 5 are scalars.
# rlfj verify gains scenarios/paper_imi2.yaml reports what (79) and the
# linearised closed loop say about these gains.
name: paper_imi2
description: Section 6 as printed - Table II gains, eq. (98) chirp, 2.5 kHz, quantised encoders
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
    k_n2: 0.0015
    k_n3: 1.0e-6
    k_n4: 5.0e-6
    k_n5: 7.5e-5
    k_n6: 1.0e-4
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
