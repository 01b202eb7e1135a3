# Excitation experiment for identifying the Franka Emika Panda
# (robots/panda.yaml; rlfj identify, docs/identification.md "The 6- and
# 7-DOF arms"): seven joints track a Fourier-series trajectory (base period
# 5 s, four harmonics 0.2 .. 0.8 Hz, different per joint) under the
# motor-side PD baseline with the rigid-joint inverse-dynamics feedforward
# (rigid_pd: every robot has it, model-only ones too); gravity on. The
# offsets centre joints 4 and 6 in their one-sided ranges. Measured on this
# file: every joint within its Panda limit (q4 in [-2.68, -0.93] of
# [-3.07, -0.07], q6 in [0.81, 2.27] of [-0.02, 3.75], the others within
# +-0.8 of +-1.76 and +-2.90), |q̇| <= 2.06 rad/s (limits 2.175 / 2.61),
# |u| <= 8.8, 44.1, 18.2, 25.4, 2.3, 3.2, 2.4 N m (limits 87 / 12 N m),
# deflections <= 6.1e-3 rad. The gains are stable in continuous time and
# sampled at 1 kHz (K_d T / J <= 0.33). Continuous mode with exact
# measurements, logged at 1 kHz.
#   build/cli/rlfj simulate scenarios/excitation_panda.yaml -o runs/excitation_panda
#   build/cli/rlfj identify runs/excitation_panda/log.csv --robot panda -o runs/excitation_panda/idim
name: excitation_panda
description: panda, Fourier excitation (0.2-0.8 Hz), rigid-model PD on the motors, gravity, 20 s, continuous, log at 1 kHz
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
mode: continuous
outputs: {log_rate: 1000}
