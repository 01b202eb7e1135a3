# Test fixture: a non-planar 3R arm in standard DH with twists, link offsets,
# joint-angle offsets and full inertia tensors (products of inertia non-zero),
# for conventions the PUMA 560 data leave untested (its tensors are diagonal,
# it has no theta_offset).
name: spatial3_standard
description: spatial 3R arm, standard DH, full inertia tensors (test fixture)
form: serial_chain
convention: standard
gravity: [0, 0, -9.81]
links:
  - name: j1
    dh: {a: 0.1, alpha: pi/2, d: 0.3, theta_offset: pi/6}
    mass: 3.0
    com: [0.02, -0.1, 0.03]
    inertia: {xx: 0.04, yy: 0.03, zz: 0.05, xy: 0.004, xz: -0.003, yz: 0.002}
    friction: 0.4
  - name: j2
    dh: {a: 0.45, alpha: 0, d: 0.05, theta_offset: -pi/2}
    mass: 2.0
    com: [-0.2, 0.01, 0.04]
    inertia: {xx: 0.01, yy: 0.06, zz: 0.062, xy: -0.002, xz: 0.001, yz: -0.003}
    friction: 0.3
  - name: j3
    dh: {a: 0.05, alpha: -pi/2, d: 0.1}
    mass: 1.0
    com: [0.01, 0.02, 0.15]
    inertia: {xx: 0.02, yy: 0.021, zz: 0.004, xy: 0.0005, xz: 0.001, yz: -0.0008}
    friction: 0.2
actuators:
  J: [0.5, 0.3, 0.1]
  B: [0.2, 0.1, 0.05]
  K_m: [500, 300, 100]
  J_bar: 1
  K_m_bar: 1000
