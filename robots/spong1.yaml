# Single flexible-joint link moving in a vertical plane (the classic example of
# M. W. Spong, "Modeling and control of elastic joint robots", ASME J. Dyn.
# Syst. Meas. Control 109, 1987): I q̈ + m g l sin q + F q̇ = K_m (q_m − q),
# J q̈_m + B q̇_m + K_m (q_m − q) = u. Numbers are the usual textbook values
# (I = 1, m g l = 10, J = 1, K = 100), with small viscous friction added.
name: spong1
description: single flexible-joint link with gravity (Spong 1987)
form: explicit
joints: [link]
parameters:
  I1: {value: 1.0, description: "link inertia about the joint axis (kg m^2)"}
  mgl: {value: 10.0, description: "mass x gravity x distance to centre of mass (N m)"}
  fv: {value: 0.05, description: "link viscous friction (N m s/rad)"}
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
