# Franka Emika Panda (7 DOF) with a 1 kg payload that the controller does not know, under
# the adaptive output-feedback (OFB) controller at 1 kHz with a 19-bit link
# encoder (docs/arms.md, "Adaptation with an unknown payload"). The gains,
# trajectory and held start are those of scenarios/ofb_panda_gravity_1khz.yaml
# (see its header), but for the adaptation gain Gamma = 1e-5 on every entry of
# Phi_v; Phi_v_hat(0) is the nominal model, without the payload.
# Payload: a 1 kg point mass 5 cm along x of link 7 (m7 + 1, mx7 + 0.05, yy7 and zz7 + 0.0025;
# plant.theta below), so that it loads every joint including the last.
# Max steady-state |e| (last 5 s): 1.76 deg (links 2, 4) with Gamma = 0, 0.24 deg (link 3) with Gamma = 1e-5.
# Chosen from Gamma = 1e-6 .. 1e-2 by decades; Gamma = 1e-4 diverges at 13.6 s, 1e-6 gives 0.41 deg.
name: ofb_panda_payload_1khz
description: Franka Emika Panda (7 DOF) with an unknown 1 kg payload, adaptive OFB at 1 kHz with a 19-bit link encoder, Gamma = 1e-5 (see header)
robot: panda
controller:
  name: ofb
  gains:
    k: 2.18102
    Psi: 0.0286564
    k_o: 0.64842
    alpha1: 0.002
    alpha2: 22.0081
    alpha3: 0.004
    k_s: 261.722
    k_n7: 1e-12
    k_n8: 3.125e-15
    Gamma: 1e-5
    Phi_v_hat0: nominal
trajectory:
  type: fourier
  omega_f: 0.6283185307179586
  c: 0.05
  joints:
    - {offset: 0.0, a: [0.3, 0.1], b: [0, 0]}
    - {offset: -0.6, a: [0.2, -0.1], b: [0, 0]}
    - {offset: 0.0, a: [-0.25, 0.1], b: [0, 0]}
    - {offset: -2.2, a: [0.3, 0.1], b: [0, 0]}
    - {offset: 0.0, a: [0.2, -0.1], b: [0, 0]}
    - {offset: 1.6, a: [0.3, 0.1], b: [0, 0]}
    - {offset: 0.8, a: [0.2, -0.1], b: [0, 0]}
initial_state: held_equilibrium
duration: 20
mode: sampled
sample_rate: 1000
controller_discretisation: euler
inter_sample_method: erk
measurement:
  link_counts_per_rev: 524288
  motor_counts_per_rev: 0
plant:
  theta: {m7: 1.735522, mx7: 0.057735, yy7: 0.015399, zz7: 0.00741}
outputs:
  log_rate: 100
  steady_state_window: 5
