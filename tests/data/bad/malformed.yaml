# Bad: not YAML; line 4 has a second ':' in a plain scalar value.
name: bad_malformed
form: explicit
description: two-link arm: horizontal
joints: [link1, link2]
parameters: {t1: 5.68, t2: 0.43}
mass_matrix:
  - ["t1", "0"]
  - ["0", "t2"]
friction: ["0", "0"]
actuators:
  J: [2.5, 0.2]
  B: [1.3, 0.8]
  K_m: [150, 18]
  J_bar: 3
  K_m_bar: 200
