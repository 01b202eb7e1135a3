# The IMI two-link arm exactly as printed in Section 6 of the paper, including
# M12 = 0.43 + 0.01 c2. That M is inconsistent with the V_m printed next to it
# (which needs 0.10 c2); the model here derives V_m from Christoffel symbols of
# this M as always, and keeps the printed V_m only to show the difference:
# `rlfj verify model imi2_printed` reports Ṁ − 2 V_m(printed) is not skew.
# Use robots/imi2.yaml for simulation.
#
# Parameters (p = 6): M11 = a + c cos(q2), M12 = b + e cos(q2), M22 = b.
name: imi2_printed
description: IMI 2-link arm with the paper's printed (inconsistent) M12 = 0.43 + 0.01 c2
form: explicit
joints: [link1, link2]
parameters:
  a: {value: 5.68, description: "constant part of M11"}
  b: {value: 0.43, description: "M22 and constant part of M12"}
  c: {value: 0.2, description: "cos(q2) coefficient of M11"}
  e: {value: 0.01, description: "cos(q2) coefficient of M12 as printed"}
  f1: {value: 0.7, description: "link 1 viscous friction"}
  f2: {value: 0.1, description: "link 2 viscous friction"}
mass_matrix:
  - ["a + c*cos(q2)", "b + e*cos(q2)"]
  - ["b + e*cos(q2)", "b"]
potential_energy: "0"
friction: ["f1", "f2"]
printed_coriolis_matrix:
  - ["-0.10*sin(q2)*qd2", "-0.10*sin(q2)*(qd1 + qd2)"]
  - ["0.10*sin(q2)*qd1", "0"]
actuators:
  J: [2.5, 0.2]
  B: [1.3, 0.8]
  K_m: [150, 18]
  J_bar: 3
  K_m_bar: 200
