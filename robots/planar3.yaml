# Planar three-link arm moving in a vertical plane (joint axes along base z,
# gravity along −y), standard DH. Uniform slender links: centre of mass at the
# middle of each link (−a/2 along the link-frame x axis, which points along
# the link towards its end), inertia about the centre of mass m a²/12 about
# the in-plane normal axes. A 3-DOF test robot for the controller generator.
name: planar3
description: planar 3-link arm in a vertical plane, uniform links, flexible joints
form: serial_chain
convention: standard
gravity: [0, -9.81, 0]
links:
  - name: shoulder
    dh: {a: 0.5, alpha: 0, d: 0}
    mass: 4.0
    com: [-0.25, 0, 0]
    inertia: {xx: 0.001, yy: "4.0*0.5^2/12", zz: "4.0*0.5^2/12", xy: 0, xz: 0, yz: 0}
    friction: 0.3
  - name: elbow
    dh: {a: 0.4, alpha: 0, d: 0}
    mass: 3.0
    com: [-0.2, 0, 0]
    inertia: {xx: 0.001, yy: "3.0*0.4^2/12", zz: "3.0*0.4^2/12", xy: 0, xz: 0, yz: 0}
    friction: 0.2
  - name: wrist
    dh: {a: 0.3, alpha: 0, d: 0}
    mass: 2.0
    com: [-0.15, 0, 0]
    inertia: {xx: 0.001, yy: "2.0*0.3^2/12", zz: "2.0*0.3^2/12", xy: 0, xz: 0, yz: 0}
    friction: 0.1
actuators:
  J: [0.5, 0.3, 0.1]
  B: [1.0, 0.5, 0.2]
  K_m: [300, 200, 100]
  J_bar: 1
  K_m_bar: 400
