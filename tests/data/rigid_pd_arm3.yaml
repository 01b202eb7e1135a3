# The held-out arm3 (tests/data/arm3.yaml) under the motor-side PD baseline,
# 5 s: the first simulation of a robot reached only as a module.
name: rigid_pd_arm3
description: arm3 (module), smooth-start chirp, rigid-model PD on the motors, 5 s, continuous
robot: arm3
controller:
  name: rigid_pd
  gains:
    K_p: [400, 400, 200]  # N m/rad
    K_d: [60, 60, 30]     # N m s/rad
    tau: 0.002            # s, dirty-derivative filter for q_m velocity
    feedforward: rigid
trajectory:
  type: smooth_start_chirp
  amplitude: 0.5
  omega: 2.0
  c: 0.01
duration: 5
mode: continuous
tolerances:
  rtol: 1e-8
  atol: 1e-8
outputs:
  log_rate: 100
  steady_state_window: 1
