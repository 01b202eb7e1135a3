# IMI two-link direct-drive arm with spring-coupled joints: the experiment of
# Dixon, Zergeroglu, Dawson, Hannan, Section 6 (shared/000_8fde7bebdf1700b3.txt).
#
# Erratum corrected here: the paper prints M12 = 0.43 + 0.01 c2, but its printed
# V_m needs the c2 coefficient of M12 to be half that of M11 (0.2 / 2 = 0.10),
# which is also what a planar two-link arm gives. robots/imi2_printed.yaml keeps
# the printed value so that the inconsistency can be shown (rlfj verify model).
#
# Link parameters θ (p = 5): M = [[t1 + 2 t3 c2, t2 + t3 c2], [t2 + t3 c2, t2]],
# F_d = diag(t4, t5). The arm is horizontal: G = 0.
name: imi2
description: IMI 2-link direct-drive arm, horizontal, spring-coupled joints (paper, Section 6)
form: explicit
joints: [link1, link2]
parameters:
  t1: {value: 5.68, description: "constant part of M11 (kg m^2)"}
  t2: {value: 0.43, description: "M22 and constant part of M12 (kg m^2)"}
  t3: {value: 0.10, description: "half the cos(q2) coefficient of M11 (kg m^2)"}
  t4: {value: 0.7, description: "link 1 viscous friction (N m s/rad)"}
  t5: {value: 0.1, description: "link 2 viscous friction (N m s/rad)"}
mass_matrix:
  - ["t1 + 2*t3*cos(q2)", "t2 + t3*cos(q2)"]
  - ["t2 + t3*cos(q2)", "t2"]
potential_energy: "0"
friction: ["t4", "t5"]
printed_coriolis_matrix:
  - ["-0.10*sin(q2)*qd2", "-0.10*sin(q2)*(qd1 + qd2)"]
  - ["0.10*sin(q2)*qd1", "0"]
actuators:
  J: [2.5, 0.2]
  B: [1.3, 0.8]
  K_m: [150, 18]
  # Assumption 2 bounds; not given in the paper (DESIGN.md).
  J_bar: 3
  K_m_bar: 200
