# UR5e (6 DOF) with a 1 kg payload that the controller does not know, under
# the adaptive output-feedback (OFB) controller at 1 kHz with a 19-bit link
# encoder (docs/arms.md, "Adaptation with an unknown payload"). The gains,
# trajectory and held start are those of scenarios/ofb_ur5e_gravity_1khz.yaml
# (see its header), but for the adaptation gain Gamma = 1e-4 on every entry of
# Phi_v; Phi_v_hat(0) is the nominal model, without the payload.
# Payload: a 1 kg point mass 5 cm along x of link 6 (the flange) (m6 0.365 -> 1.365, mx6 0 -> 0.05, yy6 and zz6 + 0.0025;
# plant.theta below), so that it loads every joint including the last.
# Max steady-state |e| (last 5 s): 1.94 deg (link 2) with Gamma = 0, 0.047 deg (link 2) with Gamma = 1e-4.
# Chosen from Gamma = 1e-6 .. 1e-2 by decades; Gamma = 1e-3 leaves the tanh filter's range at 9.3 s.
name: ofb_ur5e_payload_1khz
description: UR5e (6 DOF) with an unknown 1 kg payload, adaptive OFB at 1 kHz with a 19-bit link encoder, Gamma = 1e-4 (see header)
robot: ur5e
controller:
  name: ofb
  gains:
    k: 2.59368
    Psi: 0.0202631
    k_o: 0.64842
    alpha1: 0.002
    alpha2: 13.0861
    alpha3: 0.004
    k_s: 142.705
    k_n7: 1.07635e-07
    k_n8: 5e-11
    Gamma: 1e-4
    Phi_v_hat0: nominal
trajectory:
  type: fourier
  omega_f: 0.6283185307179586
  c: 0.05
  joints:
    - {offset: 0.0, a: [0.3, 0.1], b: [0, 0]}
    - {offset: -1.2, a: [0.2, -0.1], b: [0, 0]}
    - {offset: 1.3, a: [-0.25, 0.1], b: [0, 0]}
    - {offset: -1.6, a: [0.3, 0.1], b: [0, 0]}
    - {offset: -1.57, a: [0.2, -0.1], b: [0, 0]}
    - {offset: 0.0, a: [0.3, 0.1], b: [0, 0]}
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
  theta: {m6: 1.365, mx6: 0.05, yy6: 0.006297903042232, zz6: 0.0028695625}
outputs:
  log_rate: 100
  steady_state_window: 5
