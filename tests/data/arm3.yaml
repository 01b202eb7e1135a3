# Held-out robot for the loadable-module route (docs/library.md): an
# anthropomorphic 3R arm (base yaw, shoulder and elbow pitch), standard DH,
# gravity along −z. Not shipped in robots/, so no rlfj build knows it: it
# reaches rlfj only as a module (rlfj codegen -o DIR, then RLFJ_ROBOT_PATH).
name: arm3
description: anthropomorphic 3R arm, standard DH, flexible joints (held-out module test robot)
form: serial_chain
convention: standard
gravity: [0, 0, -9.81]
links:
  - name: base
    dh: {a: 0, alpha: pi/2, d: 0.35}
    mass: 5.0
    com: [0, -0.1, 0]
    inertia: {xx: 0.05, yy: 0.03, zz: 0.05, xy: 0, xz: 0, yz: 0}
    friction: 0.5
  - name: shoulder
    dh: {a: 0.4, alpha: 0, d: 0}
    mass: 3.0
    com: [-0.2, 0, 0.02]
    inertia: {xx: 0.004, yy: 0.045, zz: 0.045, xy: 0, xz: 0.001, yz: 0}
    friction: 0.3
  - name: elbow
    dh: {a: 0.35, alpha: 0, d: 0}
    mass: 1.5
    com: [-0.175, 0, 0]
    inertia: {xx: 0.002, yy: 0.016, zz: 0.016, xy: 0, xz: 0, yz: 0}
    friction: 0.2
actuators:
  J: [0.6, 0.4, 0.2]
  B: [0.8, 0.5, 0.3]
  K_m: [800, 500, 300]
  J_bar: 1
  K_m_bar: 1000
