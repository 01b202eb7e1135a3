name: bad_scenario
robot: imi2
controller:
  name: rigid_pd
  gains:
    K_p: [400, 40]
    K_d: [60, 4]
trajectory:
  type: smooth_start_envelope
  amplitude: 1.0
duration: 1
initial_state: held
