# Study (b) of issue 15 (docs/gain_search.md): the output-feedback controller
# (scenarios/ofb_imi2.yaml, gains tuned for 2.5 kHz) over the full 60 s of the
# eq. (98) chirp (steady-state window [50, 60] s, Table I's setting) against
# its sample rate and its link encoder's resolution (0 = exact measurements):
# a 9 x 8 grid. The divergence guard is raised to |u| > 1e8 N m so that the
# quantisation chatter of ~1e6 N m seen in the 4 s study (docs/sweep.md) is
# told apart from a divergence.
# Run: rlfj sweep scenarios/sweeps/ofb_imi2_rate_encoder_60s.yaml -o OUT --threads 2
name: ofb_imi2_rate_encoder_60s
base: ../ofb_imi2.yaml
set:
  stop_when.max_abs_u: 1.0e8
grid:
  - {key: sample_rate, values: [1000, 1250, 1500, 1750, 2000, 2500, 3000, 4000, 5000]}
  - {key: measurement.link_counts_per_rev, values: [4096, 8192, 16384, 20000, 32768, 65536, 262144, 0]}
seed: 2026
