# The rigid-model baseline of the comparison, in the paper's sampled-data
# setting: the motor-side PD of scenarios/rigid_pd_imi2.yaml (it ignores the
# spring) at 2.5 kHz with the link encoders quantised to 20000 counts/rev.
name: paper_imi2_rigid_pd
description: imi2, eq. (98) as printed, rigid-model PD on the motors, 2.5 kHz, quantised encoders
robot: imi2
controller:
  name: rigid_pd
  gains:
    K_p: [400, 40]
    K_d: [60, 4]
    tau: 0.002
    feedforward: rigid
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
