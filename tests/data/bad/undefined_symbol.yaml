# Bad: mass_matrix[0][1] (line 7) uses 't9', which is not a parameter.
name: bad_undefined_symbol
form: explicit
joints: [link1, link2]
parameters: {t1: 5.68, t2: 0.43, t3: 0.10}
mass_matrix:
  - ["t1 + 2*t3*cos(q2)", "t2 + t9*cos(q2)"]
  - ["t2 + t3*cos(q2)", "t2"]
friction: ["0", "0"]
actuators:
  J: [2.5, 0.2]
  B: [1.3, 0.8]
  K_m: [150, 18]
  J_bar: 3
  K_m_bar: 200
