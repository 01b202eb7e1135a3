# The Panda excitation of scenarios/excitation_panda.yaml as a sampled-data
# experiment: the controller runs at 1 kHz on quantised, noisy encoders and
# the log is written at 1 kHz, 20 s (docs/identification.md "The 6- and
# 7-DOF arms").
#   build/cli/rlfj simulate scenarios/excitation_panda_sampled.yaml -o runs/excitation_panda_sampled
#   build/cli/rlfj identify runs/excitation_panda_sampled/log.csv --robot panda -o runs/excitation_panda_sampled/idim
name: excitation_panda_sampled
description: panda, Fourier excitation, rigid_pd at 1 kHz, quantised noisy encoders, 20 s
robot: panda
controller:
  name: rigid_pd
  gains:
    K_p: [3000, 3000, 3000, 3000, 1000, 1000, 1000]  # N m/rad
    K_d: [200, 200, 200, 200, 40, 40, 40]            # N m s/rad
    tau: 0.002                                       # s, dirty-derivative filter for q_m velocity
    feedforward: rigid
trajectory:
  type: fourier
  omega_f: 1.2566370614359172  # 2π · 0.2 Hz
  joints:
    - {offset: 0.0, a: [0.4, -0.2, 0.1, 0.05], b: [0.1, 0.1, -0.05, 0.03]}
    - {offset: 0.0, a: [0.3, 0.15, -0.1, 0.05], b: [-0.2, 0.1, 0.08, -0.04]}
    - {offset: 0.0, a: [-0.3, 0.2, 0.1, -0.05], b: [0.2, -0.1, 0.06, 0.04]}
    - {offset: -1.6, a: [0.5, -0.2, 0.15, 0.1], b: [0.3, 0.2, -0.1, 0.05]}
    - {offset: 0.0, a: [0.4, 0.25, -0.1, 0.08], b: [-0.2, 0.15, 0.1, -0.06]}
    - {offset: 1.8, a: [0.45, -0.25, 0.15, 0.05], b: [0.2, 0.2, -0.1, 0.05]}
    - {offset: 0.0, a: [-0.35, 0.3, 0.12, -0.06], b: [0.3, -0.15, 0.1, 0.04]}
duration: 20
mode: sampled
sample_rate: 1000
# ASSUMED encoders: a 19-bit absolute encoder on the link side (2^19 counts/rev,
# step 1.2e-5 rad) and a 14-bit motor encoder behind a 100:1 harmonic drive
# (2^14 x 100 = 1638400 counts per link revolution), white noise of 1e-5 rad on both.
measurement: {link_counts_per_rev: 524288, motor_counts_per_rev: 1638400, link_noise_std: 1e-5, motor_noise_std: 1e-5, seed: 7}
outputs: {log_rate: 1000}
