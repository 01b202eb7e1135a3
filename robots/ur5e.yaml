# Universal Robots UR5e with flexible joints: the rigid-link model from
# robots/ur5e.urdf (kinematics and link masses/COMs from Universal Robots'
# published DH table, inertia tensors assumed; see the URDF's header), the
# actuator block and friction below.
#
# ASSUMED (not from a source; plausible orders for harmonic-drive joints of
# this size, for studying joint flexibility): reflected rotor inertias
# J = J_rotor N^2 with N = 101 and J_rotor ~ 1e-4 kg m^2 (base, shoulder,
# elbow) and ~ 2e-5 kg m^2 (wrists); motor-side viscous damping B; joint
# stiffnesses K_m of 1e4 N m/rad (size-3 joints) and 2e3 N m/rad (wrists);
# link-side viscous friction.
name: ur5e
description: Universal Robots UR5e (URDF from UR's published DH and mass data), assumed harmonic-drive flexibility
form: urdf
urdf: ur5e.urdf
base_link: base_link
tip_link: tool0
gravity: [0, 0, -9.81]
friction: [0.8, 0.8, 0.6, 0.2, 0.2, 0.2]   # assumed (N m s/rad)
controllers: [psfb, ofb]
actuators:
  J: [1.02, 1.02, 1.02, 0.204, 0.204, 0.204]     # assumed: 1e-4*101^2, 2e-5*101^2 (kg m^2)
  B: [5, 5, 4, 1, 1, 1]                          # assumed (N m s/rad)
  K_m: [10000, 10000, 10000, 2000, 2000, 2000]   # assumed (N m/rad)
  J_bar: 2
  K_m_bar: 12000
