# Bad: mass_matrix[1][1] = t1*t2 (line 8) is not linear in the parameters.
name: bad_not_linear
form: explicit
joints: [link1, link2]
parameters: {t1: 5.68, t2: 0.43}
mass_matrix:
  - ["t1", "0"]
  - ["0", "t1*t2"]
friction: ["0", "0"]
actuators:
  J: [2.5, 0.2]
  B: [1.3, 0.8]
  K_m: [150, 18]
  J_bar: 3
  K_m_bar: 200
