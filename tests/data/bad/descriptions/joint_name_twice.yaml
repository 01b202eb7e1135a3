name: badbot2
form: explicit
joints: [a, a]
parameters: {m1: 1.0, m2: 2.0}
mass_matrix:
  - ["m1", "0"]
  - ["0", "m2"]
friction: ["0", "0"]
actuators: {J: [1, 1], B: [0.1, 0.1], K_m: [100, 100], J_bar: 2, K_m_bar: 150}
