#ifndef RLFJ_SWEEP_GAIN_SEARCH_SPEC_H_
#define RLFJ_SWEEP_GAIN_SEARCH_SPEC_H_

#include <string>
#include <utility>
#include <vector>

#include "sweep/sweep_spec.h"

namespace rlfj {

// A global gain search (docs/gain_search.md): a sweep spec without axes and
// with a search: block. Candidates are scored by simulating the base
// scenario (sampled-data, quantised, as it is written) and are run as the
// tasks of one sweep per stage:
//
//   name: psfb_search
//   base: ../paper_imi2.yaml
//   set: {duration: 6, outputs.steady_state_window: 1.5}
//   seed: 2026
//   search:
//     gains:                                   # the box searched
//       - {key: controller.gains.k[0], low: 0.3, high: 30}          # log scale (default)
//       - {key: controller.gains.alpha1, low: 0.5, high: 5, scale: linear}
//     candidates: 10000                        # stage 0: a Latin hypercube of the box
//     refine: {rounds: 2, parents: 10, children: 20, step: 0.1, shrink: 0.5}
//     objective: max_ss_error_deg              # or rms_ss_error_deg; the max over the links
//     limits: {max_abs_u: 200, max_abs_deflection_deg: 20}   # per link, over the whole run
//     confirm: {best: 20, set: {duration: 60, outputs.steady_state_window: 10}}
struct SearchGain {
  std::string key;
  double low = 0, high = 0;
  bool log_scale = true;
  int line = 0;
  // The gain at unit coordinate u in [0, 1] (log or linear between low and high).
  double At(double u) const;
};

struct GainSearchSpec {
  SweepSpec base;  // name, base scenario, set, seed (no axes)
  std::vector<SearchGain> gains;
  long candidates = 0;
  int refine_rounds = 0;
  long parents = 0, children = 0;
  double step = 0.1, shrink = 0.5;
  std::string objective = "max_ss_error_deg";
  double limit_u = 0, limit_u_ss = 0, limit_deflection_deg = 0;  // 0 = no limit
  long confirm_best = 0;
  std::vector<std::pair<std::string, std::string>> confirm_set;  // key path, value as YAML text
};

// Whether the YAML file at `path` has a top-level search: key (an unreadable
// or malformed file says no: LoadSweepSpec then reports it).
bool IsGainSearchSpec(const std::string& path);

// Reads and checks a search spec: InputError naming the file, line and key.
// Both corners of the box (all lows, all highs) are checked by the scenario
// parser, so is the confirm: stage's set.
GainSearchSpec LoadGainSearchSpec(const std::string& path);
GainSearchSpec ParseGainSearchSpec(const std::string& text, const std::string& file);

}  // namespace rlfj

#endif  // RLFJ_SWEEP_GAIN_SEARCH_SPEC_H_
