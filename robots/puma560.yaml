# Unimation PUMA 560, standard Denavit–Hartenberg convention, gravity along −z
# of the base frame.
#
# Kinematic and inertial data (link masses, centres of mass in the link frame,
# inertia tensors about the centre of mass with link-frame axes) are the
# consensus values of
#   P. I. Corke and B. Armstrong-Hélouvry, "A search for consensus among model
#   parameters reported for the PUMA 560 robot", Proc. IEEE ICRA 1994,
#   pp. 1608–1613,
# which build on B. Armstrong, O. Khatib and J. Burdick, "The explicit dynamic
# model and inertial parameters of the PUMA 560 arm", Proc. IEEE ICRA 1986, and
# are the values tabulated in P. Corke's Robotics Toolbox (model "puma560",
# d3 = 0.15005 m). Link 1's mass is not known; it does not enter the dynamics
# once its inertia is taken about the joint axis.
#
# Actuator block: J = J_motor G² and B = B_motor G² reflected through the gear
# ratios G of the same sources. The joint stiffnesses K_m and the link-side
# viscous friction are NOT from those sources (the PUMA's gear trains are
# treated as rigid there); they are assumed values of a plausible order for
# studying joint flexibility, and are marked as such.
name: puma560
description: Unimation PUMA 560, standard DH, Corke & Armstrong-Helouvry (1994) consensus parameters
form: serial_chain
convention: standard
gravity: [0, 0, -9.81]
links:
  - name: waist
    dh: {a: 0, alpha: pi/2, d: 0}
    mass: 0
    com: [0, 0, 0]
    inertia: {xx: 0, yy: 0.35, zz: 0, xy: 0, xz: 0, yz: 0}
    friction: 0.5        # assumed
  - name: shoulder
    dh: {a: 0.4318, alpha: 0, d: 0}
    mass: 17.4
    com: [-0.3638, 0.006, 0.2275]
    inertia: {xx: 0.13, yy: 0.524, zz: 0.539, xy: 0, xz: 0, yz: 0}
    friction: 0.5        # assumed
  - name: elbow
    dh: {a: 0.0203, alpha: -pi/2, d: 0.15005}
    mass: 4.8
    com: [-0.0203, -0.0141, 0.070]
    inertia: {xx: 0.066, yy: 0.086, zz: 0.0125, xy: 0, xz: 0, yz: 0}
    friction: 0.5        # assumed
  - name: wrist_roll
    dh: {a: 0, alpha: pi/2, d: 0.4318}
    mass: 0.82
    com: [0, 0.019, 0]
    inertia: {xx: 1.8e-3, yy: 1.3e-3, zz: 1.8e-3, xy: 0, xz: 0, yz: 0}
    friction: 0.05       # assumed
  - name: wrist_bend
    dh: {a: 0, alpha: -pi/2, d: 0}
    mass: 0.34
    com: [0, 0, 0]
    inertia: {xx: 0.3e-3, yy: 0.4e-3, zz: 0.3e-3, xy: 0, xz: 0, yz: 0}
    friction: 0.05       # assumed
  - name: flange
    dh: {a: 0, alpha: 0, d: 0}
    mass: 0.09
    com: [0, 0, 0.032]
    inertia: {xx: 0.15e-3, yy: 0.15e-3, zz: 0.04e-3, xy: 0, xz: 0, yz: 0}
    friction: 0.05       # assumed
controllers: [psfb, ofb]
actuators:
  J: ["200e-6*62.6111^2", "200e-6*107.815^2", "200e-6*53.7063^2", "33e-6*76.0364^2", "33e-6*71.923^2", "33e-6*76.686^2"]
  B: ["1.48e-3*62.6111^2", "0.817e-3*107.815^2", "1.38e-3*53.7063^2", "71.2e-6*76.0364^2", "82.6e-6*71.923^2", "36.7e-6*76.686^2"]
  K_m: [8000, 8000, 4000, 600, 600, 600]   # assumed joint stiffnesses (N m/rad)
  J_bar: 3
  K_m_bar: 10000
