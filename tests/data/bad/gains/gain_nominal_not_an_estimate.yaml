robot: imi2
controller:
  name: psfb
  gains:
    k: [3.05, 1.625]
    Psi: [1.3, 1.85]
    k_L: [40, 7]
    k_m: [67, 40]
    alpha1: nominal
    alpha2: 0.6
    alpha3: 1.25
    k_f1: 1
    k_f2: 5
    k_n2: 0.0015
    k_n3: 1.0e-6
    k_n4: 5.0e-6
    k_n5: 7.5e-5
    k_n6: 1.0e-4
    Gamma: 0.1
    Gamma_L: 1
    Gamma_f: 0
