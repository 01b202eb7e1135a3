# Excitation experiment for identifying the PUMA 560 (rlfj identify, README
# "Identification"; tests/idim_ls_test and bench/identify_bench): six joints
# track a Fourier-series trajectory (base period 10 s, four harmonics,
# different per joint so the regressor's columns are not collinear) under the
# motor-side PD baseline with the rigid-joint inverse-dynamics feedforward;
# gravity on. Continuous mode with exact measurements, logged at 2.5 kHz.
name: excitation_puma560
robot: puma560
controller:
  name: rigid_pd
  gains: {K_p: [3000, 3000, 2000, 300, 300, 300], K_d: [300, 300, 200, 20, 20, 20], tau: 0.002, feedforward: rigid}
trajectory:
  type: fourier
  omega_f: 0.6283185307179586
  joints:
    - {offset: 0.0, a: [0.4, -0.2, 0.1, 0.05], b: [0.1, 0.1, -0.05, 0.03]}
    - {offset: -0.5, a: [0.3, 0.15, -0.1, 0.05], b: [-0.2, 0.1, 0.08, -0.04]}
    - {offset: 0.8, a: [-0.3, 0.2, 0.1, -0.05], b: [0.2, -0.1, 0.06, 0.04]}
    - {offset: 0.2, a: [0.5, -0.2, 0.15, 0.1], b: [0.3, 0.2, -0.1, 0.05]}
    - {offset: -0.3, a: [0.4, 0.25, -0.1, 0.08], b: [-0.2, 0.15, 0.1, -0.06]}
    - {offset: 0.1, a: [0.6, -0.3, 0.2, 0.1], b: [0.2, 0.3, -0.15, 0.05]}
duration: 60
mode: continuous
outputs: {log_rate: 2500}
