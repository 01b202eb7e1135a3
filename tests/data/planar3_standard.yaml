# Test fixture: planar 3R arm in a vertical plane, standard DH. Frame i sits at
# the distal joint of link i with x_i along the link, so a centre of mass c_i
# from joint i lies at x = c_i - l_i. planar3_modified.yaml describes the same
# bodies with frame i at the proximal joint (x = c_i); inertia about the centre
# of mass, with the same axes, is identical in both.
name: planar3_standard
description: planar 3R arm, standard DH (test fixture)
form: serial_chain
convention: standard
gravity: [0, -9.81, 0]
links:
  - name: j1
    dh: {a: 0.5, alpha: 0, d: 0}
    mass: 2.0
    com: [-0.3, 0.02, -0.01]
    inertia: {xx: 0.010, yy: 0.050, zz: 0.055, xy: 0.002, xz: -0.001, yz: 0.0005}
    friction: 0.3
  - name: j2
    dh: {a: 0.4, alpha: 0, d: 0}
    mass: 1.5
    com: [-0.25, -0.01, 0.015]
    inertia: {xx: 0.008, yy: 0.030, zz: 0.033, xy: -0.001, xz: 0.0008, yz: -0.0004}
    friction: 0.2
  - name: j3
    dh: {a: 0.3, alpha: 0, d: 0}
    mass: 0.8
    com: [-0.2, 0.005, 0.0]
    inertia: {xx: 0.002, yy: 0.010, zz: 0.011, xy: 0.0003, xz: 0, yz: 0.0001}
    friction: 0.1
actuators:
  J: [0.5, 0.3, 0.1]
  B: [0.2, 0.1, 0.05]
  K_m: [500, 300, 100]
  J_bar: 1
  K_m_bar: 1000
