# The UR5e excitation of scenarios/excitation_ur5e.yaml as a sampled-data
# experiment: the controller runs at 1 kHz on quantised, noisy encoders and
# the log is written at 1 kHz, 60 s (rlfj identify then uses the measured
# q_meas, q_m_meas and the held torque, docs/identification.md "The 6- and
# 7-DOF arms"). A test mass on the flange gives joint 6 a gravity torque.
#   build/cli/rlfj simulate scenarios/excitation_ur5e_sampled.yaml -o runs/excitation_ur5e_sampled
#   build/cli/rlfj identify runs/excitation_ur5e_sampled/log.csv --robot ur5e -o runs/excitation_ur5e_sampled/idim
name: excitation_ur5e_sampled
description: ur5e + 1 kg flange test mass, Fourier excitation, rigid_pd at 1 kHz, quantised noisy encoders, 60 s
robot: ur5e
controller:
  name: rigid_pd
  gains:
    K_p: [5000, 5000, 5000, 1000, 1000, 1000]  # N m/rad
    K_d: [300, 300, 300, 40, 40, 40]           # N m s/rad
    tau: 0.002                                 # s, dirty-derivative filter for q_m velocity
    feedforward: rigid
trajectory:
  type: fourier
  omega_f: 1.2566370614359172  # 2π · 0.2 Hz
  joints:
    - {offset: 0.0, a: [0.4, -0.2, 0.1, 0.05], b: [0.1, 0.1, -0.05, 0.03]}
    - {offset: -1.2, a: [0.3, 0.15, -0.1, 0.05], b: [-0.2, 0.1, 0.08, -0.04]}
    - {offset: 1.2, a: [-0.3, 0.2, 0.1, -0.05], b: [0.2, -0.1, 0.06, 0.04]}
    - {offset: -1.5, a: [0.5, -0.2, 0.15, 0.1], b: [0.3, 0.2, -0.1, 0.05]}
    - {offset: 1.2, a: [0.4, 0.25, -0.1, 0.08], b: [-0.2, 0.15, 0.1, -0.06]}
    - {offset: 0.1, a: [0.6, -0.3, 0.2, 0.1], b: [0.2, 0.3, -0.15, 0.05]}
duration: 60
mode: sampled
sample_rate: 1000
# ASSUMED encoders: a 19-bit absolute encoder on the link side (2^19 counts/rev,
# step 1.2e-5 rad) and a 14-bit motor encoder behind the 101:1 harmonic drive
# (2^14 x 101 = 1654784 counts per link revolution), white noise of 1e-5 rad on both.
measurement: {link_counts_per_rev: 524288, motor_counts_per_rev: 1654784, link_noise_std: 1e-5, motor_noise_std: 1e-5, seed: 7}
# A 1 kg test mass on the flange, 5 cm off the joint-6 axis (a point mass at
# x6 = 0.05 m): m6 + 1, mx6 = 1 x 0.05, yy6 and zz6 + 1 x 0.05^2. Without it the
# joint-6 link torque is almost only friction and the scale of (fv6, K_m6)
# against B6 is lost in the encoder noise (docs/identification.md).
plant:
  theta: {m6: 1.365, mx6: 0.05, yy6: 0.006297903042232, zz6: 0.0028695625}
outputs: {log_rate: 1000}
