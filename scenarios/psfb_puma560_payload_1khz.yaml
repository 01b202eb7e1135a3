# PUMA 560 with a 1 kg payload that the controller does not know, under the
# adaptive PSFB controller at 1 kHz with a 19-bit link encoder, logged at
# 1 kHz for identification (docs/identification.md, "Adaptive estimates on
# an arm"). Gains, trajectory and held start as in
# scenarios/psfb_puma560_gravity_1khz.yaml (see its header), but for the
# adaptation gain Gamma = 1e-4 on every entry of Phi_v (Gamma_L, Gamma_f
# stay 0: the actuator estimates at the truth); Phi_v_hat(0) is the nominal
# model, without the payload. Gamma = 1e-3 drifts to 90 deg of error (link 3,
# torques up to 6 000 N m). Payload: a 1 kg point mass 5 cm along x of link 6 (m6 0.09 ->
# 1.09, mx6 0 -> 0.05, yy6 and zz6 + 0.0025; plant.theta below).
# Max steady-state |e| (last 5 s): 0.0065 deg (link 3) with Gamma = 0,
# 0.0037 deg with Gamma = 1e-4.
name: psfb_puma560_payload_1khz
description: PUMA 560 with an unknown 1 kg payload, adaptive PSFB at 1 kHz with a 19-bit link encoder, Gamma = 1e-4, logged at 1 kHz for identification (see header)
robot: puma560
controller:
  name: psfb
  gains:
    k: [0.0594605, 0.0297302, 0.475684, 0.00185814, 0.237842, 0.00743256]
    Psi: [0.957603, 0.957603, 0.239401, 0.478801, 0.0299251, 0.0149625]
    k_L: [8, 1, 400, 8, 0.08, 0.5]
    k_m: [32, 8, 64, 8, 0.02, 0.25]
    alpha1: 1.5026
    alpha2: 48
    alpha3: 12
    k_f1: 0.878126
    k_f2: 4
    k_n2: 3.2e-06
    k_n3: 6.4e-08
    k_n4: 8e-08
    k_n5: 3.2e-07
    k_n6: 1.6e-07
    Gamma: 1e-4
    Gamma_L: 0
    Gamma_f: 0
    Phi_v_hat0: nominal
    theta_L_hat0: nominal
    theta_f_hat0: nominal
trajectory:
  type: fourier
  omega_f: 0.6283185307179586
  c: 0.05
  joints:
    - {offset: 0.0, a: [0.3, 0.1], b: [0, 0]}
    - {offset: -0.6, a: [0.2, -0.1], b: [0, 0]}
    - {offset: 0.9, a: [-0.25, 0.1], b: [0, 0]}
    - {offset: 0.0, a: [0.3, 0.1], b: [0, 0]}
    - {offset: 0.6, a: [0.2, -0.1], b: [0, 0]}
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
  theta: {m6: 1.09, mx6: 0.05, yy6: 0.00274, zz6: 0.00254}
outputs:
  log_rate: 1000
  steady_state_window: 5
