# Franka Emika Panda with flexible joints: the rigid-link model from
# robots/panda.urdf (kinematics from Franka's documentation, inertials from
# Gaz et al., IEEE RA-L 2019; see the URDF's header), the actuator block and
# friction below.
#
# ASSUMED (not from a source; plausible orders for the Panda's harmonic-drive
# joints, for studying joint flexibility): reflected rotor inertias
# J = J_rotor N^2 with N = 100 and J_rotor ~ 6e-5 kg m^2 (joints 1-4) and
# ~ 2e-5 kg m^2 (joints 5-7); motor-side viscous damping B; joint stiffnesses
# K_m of 7000 N m/rad (joints 1-4) and 2500 N m/rad (5-7); link-side viscous
# friction (Gaz et al. identify a sigmoidal friction model, which rlfj's
# viscous F_d does not represent).
name: panda
description: Franka Emika Panda (URDF from Franka's DH and Gaz et al. 2019 inertials), assumed harmonic-drive flexibility
form: urdf
urdf: panda.urdf
base_link: panda_link0
tip_link: panda_link8
gravity: [0, 0, -9.81]
friction: [0.5, 0.5, 0.5, 0.5, 0.2, 0.2, 0.2]   # assumed (N m s/rad)
controllers: [psfb, ofb]
actuators:
  J: [0.6, 0.6, 0.6, 0.6, 0.2, 0.2, 0.2]              # assumed: 6e-5*100^2, 2e-5*100^2 (kg m^2)
  B: [3, 3, 3, 3, 1, 1, 1]                             # assumed (N m s/rad)
  K_m: [7000, 7000, 7000, 7000, 2500, 2500, 2500]      # assumed (N m/rad)
  J_bar: 1
  K_m_bar: 8000
