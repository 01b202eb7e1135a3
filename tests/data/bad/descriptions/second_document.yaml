name: badbot
description: single flexible-joint link
form: explicit
joints: [link]
parameters:
  I1: {value: 1.0, description: "link inertia"}
  mgl: 10.0
  fv: 0.05
mass_matrix:
  - ["I1"]
potential_energy: "mgl*(1 - cos(q1))"
friction: ["fv"]
actuators:
  J: [1.0]
  B: [0.1]
  K_m: [100.0]
  J_bar: 2
  K_m_bar: 150
---
name: x
