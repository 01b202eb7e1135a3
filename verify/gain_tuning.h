#ifndef RLFJ_VERIFY_GAIN_TUNING_H_
#define RLFJ_VERIFY_GAIN_TUNING_H_

#include <string>
#include <vector>

#include "core/block_names.h"
#include "runtime/psfb_gains.h"
#include "runtime/robot_model.h"
#include "verify/gain_analysis.h"

namespace rlfj::verify {

// A reproducible local search for PSFB gains that make the *sampled-data*
// loop stable, starting from a given set (Table II):
//   objective   the spectral radius of the sampled-data loop linearised at rest
//               (LineariseSampledData at `sample_rate` with `scheme`, neutral
//               adaptation modes excluded) and, with `continuous_too`, the
//               continuous loop's rightmost mode as the radius it would have
//               at that rate, exp(T Re λ): the larger of the two, so that a set
//               below 1 is stable both sampled and in continuous time;
//   constraints each tuned gain stays within [g0 / max_factor, g0 · max_factor]
//               of its starting value; the adaptation gains and initial
//               estimates are not touched;
//   method      deterministic compass search on log(g / g0): coordinates in a
//               fixed order, steps of ×2 halved down to ×1.01 when a sweep finds
//               no improvement.
// The search stops early once the radius is below `target_radius`.
struct TuningOptions {
  std::string kind = "psfb";  // the generated controller: psfb or ofb (then use kOfbTunedBlocks)
  double sample_rate = 2500;
  Discretisation scheme = Discretisation::kForwardEuler;
  std::vector<std::string> blocks = {block::k,    block::Psi,  block::k_L,  block::k_m,  block::alpha1,
                                     block::alpha2, block::alpha3, block::k_f1, block::k_f2, block::k_n2,
                                     block::k_n3, block::k_n4, block::k_n5, block::k_n6};
  double max_factor = 10;
  bool continuous_too = true;
  double target_radius = 0;  // 0: run until the step is below ×1.01
  int max_evaluations = 4000;
};

// The non-adaptive gains of the output-feedback controller (J, B, K_m are
// the plant's known parameters, not gains to tune).
inline const std::vector<std::string> kOfbTunedBlocks = {block::k,      block::Psi, block::alpha1, block::alpha2,
                                                         block::alpha3, block::k_s, block::k_n7,   block::k_n8, block::k_o};

struct TuningResult {
  PsfbGainMap gains;
  double start_radius = 0, radius = 0;  // the objective (above) at the start and at the result
  Linearisation continuous;      // of the tuned set, at rest
  SampledLinearisation sampled;  // of the tuned set
  int evaluations = 0;
  std::vector<std::string> changes;  // "k[1]: 1.625 -> 0.40625", for the record
};

TuningResult TuneGains(const RobotModel& robot, const PsfbGainMap& start, const std::vector<double>& q_d0,
                       const TuningOptions& options = {});

// The same search with an objective along the scenario's own run (its mode,
// rate, quantisation and trajectory) over [t0, t0 + horizon]:
//   objective   a run that fails at t_f scores 1000 + (t0 + horizon − t_f);
//               a run that survives scores its maximum |e| (rad) over the last
//               quarter of the horizon; sets whose sampled loop is unstable at
//               rest (spectral radius >= 1 at the scenario's rate) are rejected;
//   constraints and method as for TuneGains, at most `max_evaluations` runs.
struct AlongResult {
  PsfbGainMap gains;
  double start_score = 0, score = 0;
  bool survived = false;
  int evaluations = 0;
  std::vector<std::string> changes;
};
// The sampled-loop check that rejects a candidate is made at rest at `q_d0`.
AlongResult TuneGainsAlong(const std::string& scenario_path, const PsfbGainMap& start, double horizon,
                           const std::vector<double>& q_d0, const TuningOptions& options);

}  // namespace rlfj::verify

#endif  // RLFJ_VERIFY_GAIN_TUNING_H_
