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
