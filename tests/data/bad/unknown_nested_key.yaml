# Bad: links[1].inertia has a key 'zx' (line 19); products are xy, xz, yz.
name: bad_unknown_nested_key
form: serial_chain
convention: standard
gravity: [0, 0, -9.81]
links:
  - name: j1
    dh: {a: 0.5, alpha: 0, d: 0}
    mass: 1.0
    com: [-0.25, 0, 0]
    inertia: {xx: 0.01, yy: 0.02, zz: 0.02, xy: 0, xz: 0, yz: 0}
  - name: j2
    dh: {a: 0.4, alpha: 0, d: 0}
    mass: 1.0
    com: [-0.2, 0, 0]
    inertia:
      xx: 0.01
      yy: 0.02
      zx: 0
      zz: 0.02
      xy: 0
      yz: 0
actuators:
  J: [0.5, 0.3]
  B: [0.2, 0.1]
  K_m: [500, 300]
  J_bar: 1
  K_m_bar: 1000
