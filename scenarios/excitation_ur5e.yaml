# Excitation experiment for identifying the UR5e (robots/ur5e.yaml; rlfj
# identify, docs/identification.md "The 6- and 7-DOF arms";
# tests/identification_arms_test): six joints track a Fourier-series
# trajectory (base period 5 s, four harmonics 0.2 .. 0.8 Hz, different per
# joint so that the regressor's columns are not collinear) under the
# motor-side PD baseline with the rigid-joint inverse-dynamics feedforward
# (rigid_pd: every robot has it, model-only ones too); gravity on (the
# robot description's [0, 0, -9.81]). Offsets put the shoulder and elbow
# away from the singular stretched pose and the wrist off its singular
# q5 = 0. Measured on this file: q within [-2.58, 1.81] rad (UR5e range
# +-2 pi), |q̇| <= 2.73 rad/s (limit pi), |u| <= 15.8, 66.2, 27.2, 4.7, 2.8,
# 3.6 N m (efforts 150 / 28 N m), deflections <= 6.1e-3 rad. The gains are
# stable in continuous time and sampled at 1 kHz (K_d T / J <= 0.3).
# Continuous mode with exact measurements, logged at 1 kHz.
#   build/cli/rlfj simulate scenarios/excitation_ur5e.yaml -o runs/excitation_ur5e
#   build/cli/rlfj identify runs/excitation_ur5e/log.csv --robot ur5e -o runs/excitation_ur5e/idim
name: excitation_ur5e
description: ur5e, Fourier excitation (0.2-0.8 Hz), rigid-model PD on the motors, gravity, 20 s, continuous, log at 1 kHz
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
duration: 20
mode: continuous
outputs: {log_rate: 1000}
