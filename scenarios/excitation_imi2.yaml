# Excitation experiment for identification (rlfj identify, README
# "Identification"): the IMI two-link arm (robots/imi2.yaml) tracks a
# Fourier-series trajectory under the motor-side PD baseline with the
# rigid-joint inverse-dynamics feedforward (rigid_pd, runtime/rigid_pd.h),
# which is stable on this plant. Base frequency 0.1 Hz (period 10 s), five
# harmonics per joint (0.1 .. 0.5 Hz), different on the two joints so that
# the columns of the regressor (inertia, Coriolis/centripetal, friction) and
# the actuator terms (q̈_m, q̇_m, deflection) are not collinear. Measured:
# peak torques 29.3 N m (link 1) and 2.0 N m (link 2), spring deflections up
# to 0.146 and 0.119 rad; tracking errors up to 9° (the PD ignores the spring).
# Continuous mode with exact measurements; the log is written at 2.5 kHz
# (the paper's sample rate), at which the central differences of rlfj
# identify are exact to 1e-6 in the excitation band.
#   build/cli/rlfj simulate scenarios/excitation_imi2.yaml -o runs/excitation_imi2
#   build/cli/rlfj identify runs/excitation_imi2/log.csv --robot imi2 -o runs/excitation_imi2/identification
name: excitation_imi2
description: imi2, Fourier excitation (0.1-0.5 Hz), rigid-model PD on the motors, 60 s, continuous, log at 2.5 kHz
robot: imi2
controller:
  name: rigid_pd
  gains:
    K_p: [400, 40]      # N m/rad
    K_d: [60, 4]        # N m s/rad
    tau: 0.002          # s, dirty-derivative filter for q_m velocity
    feedforward: rigid  # (M(q_d) + J) q̈_d + V_m q̇_d + G + (F_d + B) q̇_d
trajectory:
  type: fourier         # q_d,i = offset + Σ a_k sin(k ω_f t) + b_k cos(k ω_f t)
  omega_f: 0.6283185307179586  # 2π · 0.1 Hz
  joints:
    - {offset: 0.0, a: [0.5, -0.3, 0.2, 0.1, -0.08], b: [0.2, 0.15, -0.1, 0.05, 0.04]}
    - {offset: 0.3, a: [0.4, 0.25, -0.15, 0.1, 0.06], b: [-0.3, 0.1, 0.12, -0.08, 0.05]}
duration: 60
mode: continuous
tolerances:
  rtol: 1e-10
  atol: 1e-10
outputs:
  log_rate: 2500
  steady_state_window: 10
  plots: false
