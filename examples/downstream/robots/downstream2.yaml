# The downstream example's own robot (examples/downstream): a planar two-link
# arm in a vertical plane, standard DH, uniform slender links (centre of mass
# mid-link, inertia m a²/12 about the in-plane normals). No rlfj build knows
# it; rlfj_add_robot compiles it into the example.
name: downstream2
description: planar 2-link arm, vertical plane, uniform links (downstream example)
form: serial_chain
convention: standard
gravity: [0, -9.81, 0]
controllers: [psfb]
links:
  - name: upper
    dh: {a: 0.6, alpha: 0, d: 0}
    mass: 3.0
    com: [-0.3, 0, 0]
    inertia: {xx: 0.001, yy: "3.0*0.6^2/12", zz: "3.0*0.6^2/12", xy: 0, xz: 0, yz: 0}
    friction: 0.4
  - name: fore
    dh: {a: 0.5, alpha: 0, d: 0}
    mass: 2.0
    com: [-0.25, 0, 0]
    inertia: {xx: 0.001, yy: "2.0*0.5^2/12", zz: "2.0*0.5^2/12", xy: 0, xz: 0, yz: 0}
    friction: 0.2
actuators:
  J: [0.4, 0.2]
  B: [0.6, 0.3]
  K_m: [400, 250]
  J_bar: 1
  K_m_bar: 500
