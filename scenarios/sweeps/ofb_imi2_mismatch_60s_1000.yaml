# Study (b) of issue 15 (docs/gain_search.md) at full size: the
# output-feedback controller (scenarios/ofb_imi2.yaml, 2.5 kHz, 20000-count
# link encoders) over the full 60 s of the eq. (98) chirp with every J, B, K_m
# and link parameter theta of the true plant drawn independently, uniform in
# [0.8, 1.2] x its value (the controller keeps the nominal model); 1000
# samples, made affordable by the inter-sample Runge-Kutta integrator
# (inter_sample_method: erk, docs/simulation.md), which is closer to a tight
# reference than the default Adams path. Same seed as the 40-sample study.
# Run: rlfj sweep scenarios/sweeps/ofb_imi2_mismatch_60s_1000.yaml -o OUT --threads 2
name: ofb_imi2_mismatch_60s_1000
base: ../ofb_imi2.yaml
set:
  stop_when.max_abs_u: 1.0e8
  inter_sample_method: erk
random:
  - {key: plant.J, distribution: uniform, low: 0.8, high: 1.2, relative: true}
  - {key: plant.B, distribution: uniform, low: 0.8, high: 1.2, relative: true}
  - {key: plant.K_m, distribution: uniform, low: 0.8, high: 1.2, relative: true}
  - {key: plant.theta, distribution: uniform, low: 0.8, high: 1.2, relative: true}
samples: 1000
seed: 2026
