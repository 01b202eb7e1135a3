# Persistency of excitation, shown on the adaptive controller: the tuned PSFB
# gains of scenarios/paper_imi2_tuned.yaml (their adaptation gains are Table
# II's) tracking a Fourier-series excitation (half the amplitudes of
# scenarios/excitation_imi2.yaml), continuous time, 60 s. Compare the final
# theta_L_hat with those of the same controller on a single sinusoid
# (trajectory smooth_start_envelope, amplitude 0.5, omega 1): README,
# "Why the adaptive estimates need not converge to the truth".
controller:
  gains:
    Gamma:
    - 0.19
    - 0.04
    - 0.001
    - 0.31
    - 0
    - 0.1
    - 0
    - 0
    - 0
    - 0
    Gamma_L:
    - 3.1
    - 6.4
    - 6.4
    - 0.0
    - 55.0
    - 25.0
    Gamma_f:
    - 0.0005
    - 1e-05
    - 0.06
    - 1e-06
    - 5e-05
    - 1e-06
    J_bar: 3
    K_m_bar: 200
    Psi:
    - 1.24488
    - 0.193191
    alpha1: 1.77527
    alpha2: 0.613138
    alpha3: 0.638686
    k:
    - 0.831512
    - 3.54415
    k_L:
    - 42.6856
    - 29.8799
    k_f1: 2.18102
    k_f2: 11.1439
    k_m:
    - 8.74579
    - 5.3357
    k_n2: 0.00160071
    k_n3: 3.83041e-06
    k_n4: 2.13428e-05
    k_n5: 1.00044e-05
    k_n6: 1.33393e-05
  name: psfb
description: Section 6 as printed - Table II gains, eq. (98) chirp, 2.5 kHz, quantised
  encoders - PSFB gains tuned by rlfj tune for 2500 Hz (see header)
duration: 60
mode: continuous
name: adaptive_fourier_imi2
outputs:
  log_rate: 100
  steady_state_window: 10
robot: imi2
tolerances:
  atol: 1e-10
  rtol: 1e-10
trajectory:
  joints:
  - a:
    - 0.25
    - -0.15
    - 0.1
    - 0.05
    - -0.04
    b:
    - 0.1
    - 0.075
    - -0.05
    - 0.025
    - 0.02
    offset: 0.0
  - a:
    - 0.2
    - 0.125
    - -0.075
    - 0.05
    - 0.03
    b:
    - -0.15
    - 0.05
    - 0.06
    - -0.04
    - 0.025
    offset: 0.15
  omega_f: 0.6283185307179586
  type: fourier
