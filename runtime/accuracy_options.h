#ifndef RLFJ_RUNTIME_ACCURACY_OPTIONS_H_
#define RLFJ_RUNTIME_ACCURACY_OPTIONS_H_

#include "core/yaml_field.h"

namespace rlfj {

// Whether and how a run checks its own accuracy (runtime/accuracy.h): the
// scenario key
//   accuracy: {check: auto, window: [t0, t1], tighten: 100, output_at_steps: false}
// check: true | false | auto (the default: checked when the run is at most
// kAutoCheckMaxDuration long, so short runs carry their error estimate
// without being asked); window: absolute times within the run (default: the
// whole run); tighten: the factor by which the reference run's rtol and atol
// are smaller; output_at_steps: SimulationOptions::output_at_steps (logged rows
// at CVODE step points in continuous mode).
// The largest tightening factor: rtol 1e-10 / 1e4 is already near double's rounding.
inline constexpr double kMaxTighten = 1e4;

struct AccuracyOptions {
  enum class Check { kAuto, kOn, kOff };
  Check check = Check::kAuto;
  bool has_window = false;
  double window_t0 = 0, window_t1 = 0;
  double tighten = 100;  // in (1, kMaxTighten]
  bool output_at_steps = false;

  bool Enabled(double duration) const;
};

// Runs at most this long (simulated seconds) are checked under check: auto.
// The check costs a second run at tighter tolerances over [t0, window end]
// (docs/accuracy.md gives measured ratios).
inline constexpr double kAutoCheckMaxDuration = 2.0;

// Reads the `accuracy` block of a scenario whose run spans [t0, t_final];
// errors (unknown keys, a window outside the run or empty, tighten <= 1 or > kMaxTighten)
// name file, line and key.
AccuracyOptions ReadAccuracyOptions(const YamlField& f, double t0, double t_final);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_ACCURACY_OPTIONS_H_
