# Baseline for the paper's experiment (Section 6, Table I): the IMI two-link
# arm with spring-coupled joints tracking the smooth-start sinusoid of eq. (98)
# as printed, for 60 s, under a motor-side PD that ignores the spring
# (rigid_pd, runtime/rigid_pd.h) with the rigid-joint inverse-dynamics
# feedforward. Continuous mode: exact measurements, CVODE at rtol 1e-10.
# The adaptive PSFB controller of the paper runs the same experiment in
# scenarios/paper_imi2.yaml once it is generated.
name: rigid_pd_imi2
description: imi2, eq. (98) as printed, rigid-model PD on the motors, 60 s, continuous
robot: imi2
controller:
  name: rigid_pd
  gains:
    K_p: [400, 40]      # N m/rad
    K_d: [60, 4]        # N m s/rad
    tau: 0.002          # s, dirty-derivative filter for q_m velocity
    feedforward: rigid  # (M(q_d) + J) q̈_d + V_m q̇_d + G + (F_d + B) q̇_d
trajectory:
  type: smooth_start_chirp  # q_d = A sin(ω t (1 − e^{−c t⁴})), eq. (98) as printed
  amplitude: 1.0
  omega: 2.5
  c: 0.01
duration: 60
mode: continuous
tolerances:
  rtol: 1e-10
  atol: 1e-10
outputs:
  log_rate: 100
  steady_state_window: 10
