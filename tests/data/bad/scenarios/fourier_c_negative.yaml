name: bad_scenario
robot: imi2
controller:
  name: rigid_pd
  gains:
    K_p: [400, 40]
    K_d: [60, 4]
trajectory:
  type: fourier
  omega_f: 1
  joints:
    - {a: [0.1], b: [0]}
    - {a: [0.1], b: [0]}
  c: -0.1
duration: 1
