# The stiff, high-gain but bounded variant of Table II of issue 16: the gains
# of scenarios/paper_imi2.yaml with k_n2 = 0.15 (100x), k_f1 = 2,
# Psi = [1.3, 3.7], k = [3.05, 3.25], in continuous time over the first
# second of the chirp. Its closed-loop Jacobian at rest has entries up to
# ~6e12 and eigenvalues up to ~5e6 1/s; the rest mode near
# -0.714358568 +- 18.1786944j (independent 50-digit computation) is what an
# unbalanced eigenvalue solver gets wrong in the fourth digit (docs/accuracy.md).
# u is ~1e12 times more sensitive to the state than the state is to the
# tolerance here: the run's accuracy check (on by default for a run this
# short) reports how well the logged u is known. Slow: about 4 minutes at
# rtol 1e-10 (1.6 M CVODE steps), its check at 1e-12 another 15 s.
name: paper_imi2_stiff
description: Table II with k_n2 = 0.15, k_f1 = 2, Psi = [1.3, 3.7], k = [3.05, 3.25]; eq. (98) chirp, continuous, 1 s
robot: imi2
controller:
  name: psfb
  gains:
    k: [3.05, 3.25]
    Psi: [1.3, 3.7]
    k_L: [40, 7]
    k_m: [67, 40]
    alpha1: 1.7
    alpha2: 0.6
    alpha3: 1.25
    k_f1: 2
    k_f2: 5
    k_n2: 0.15
    k_n3: 1.0e-6
    k_n4: 5.0e-6
    k_n5: 7.5e-5
    k_n6: 1.0e-4
    J_bar: 3
    K_m_bar: 200
    Gamma: [0.19, 0.04, 0.001, 0.31, 0, 0.10, 0, 0, 0, 0]
    Gamma_L: [3.1, 6.4, 6.4, 0, 55, 25]
    Gamma_f: [0.0005, 1.0e-5, 0.06, 1.0e-6, 5.0e-5, 1.0e-6]
trajectory:
  type: smooth_start_chirp
  amplitude: 1.0
  omega: 2.5
  c: 0.01
duration: 1
mode: continuous
tolerances:
  rtol: 1e-10
  atol: 1e-10
  max_steps: 5000000
outputs:
  log_rate: 100
  steady_state_window: 0.5
