# Study (b) of issue 15 (docs/gain_search.md): the output-feedback controller
# (scenarios/ofb_imi2.yaml, 2.5 kHz, 20000-count link encoders) over the full
# 60 s of the eq. (98) chirp (steady-state window [50, 60] s, Table I's
# setting) with every J, B, K_m and link parameter theta of the true plant
# drawn independently, uniform in [0.8, 1.2] x its value (the controller keeps
# the nominal model). The 1000-task study of docs/sweep.md covers the first
# 4 s; this one the whole run, with fewer samples (a 60 s task costs ~3 s CPU, ~1 min wall on this loaded machine).
# Run: rlfj sweep scenarios/sweeps/ofb_imi2_mismatch_60s.yaml -o OUT --threads 2
name: ofb_imi2_mismatch_60s
base: ../ofb_imi2.yaml
set:
  stop_when.max_abs_u: 1.0e8
random:
  - {key: plant.J, distribution: uniform, low: 0.8, high: 1.2, relative: true}
  - {key: plant.B, distribution: uniform, low: 0.8, high: 1.2, relative: true}
  - {key: plant.K_m, distribution: uniform, low: 0.8, high: 1.2, relative: true}
  - {key: plant.theta, distribution: uniform, low: 0.8, high: 1.2, relative: true}
samples: 40
seed: 2026
