# Bad: actuators.K_m (line 13) has one entry for two joints.
name: bad_actuator_wrong_length
form: explicit
joints: [link1, link2]
parameters: {t1: 5.68, t2: 0.43}
mass_matrix:
  - ["t1", "0"]
  - ["0", "t2"]
friction: ["0", "0"]
actuators:
  J: [2.5, 0.2]
  B: [1.3, 0.8]
  K_m: [150]
  J_bar: 3
  K_m_bar: 200
