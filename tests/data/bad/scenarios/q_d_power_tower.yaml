name: bad_scenario
robot: imi2
controller:
  name: rigid_pd
  gains:
    K_p: [400, 40]
    K_d: [60, 4]
trajectory:
  type: expression
  q_d: ["10^(10^10)*t", "0"]
duration: 1
