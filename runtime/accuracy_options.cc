#include "runtime/accuracy_options.h"

#include <fmt/core.h>

namespace rlfj {

bool AccuracyOptions::Enabled(double duration) const {
  switch (check) {
    case Check::kOn:
      return true;
    case Check::kOff:
      return false;
    case Check::kAuto:
      return duration <= kAutoCheckMaxDuration;
  }
  return false;
}

AccuracyOptions ReadAccuracyOptions(const YamlField& f, double t0, double t_final) {
  f.CheckKeys({"check", "window", "tighten", "output_at_steps"});
  AccuracyOptions o;
  if (const YamlField c = f["check"]; c.present()) {
    const std::string v = c.AsChoice({"true", "false", "auto"});
    o.check = v == "auto"   ? AccuracyOptions::Check::kAuto
              : v == "true" ? AccuracyOptions::Check::kOn
                            : AccuracyOptions::Check::kOff;
  }
  if (const YamlField w = f["window"]; w.present()) {
    if (!w.node().IsSequence() || w.node().size() != 2) w.Fail("expected [t0, t1] (two times in seconds)");
    const std::vector<double> v = w.AsVector(2);
    if (!(v[0] < v[1])) w.Fail("the window's start must be before its end");
    if (v[0] < t0 || v[1] > t_final)
      w.Fail(fmt::format("the window must lie within the run, [{:g}, {:g}] s", t0, t_final));
    o.has_window = true;
    o.window_t0 = v[0];
    o.window_t1 = v[1];
  }
  if (const YamlField t = f["tighten"]; t.present()) {
    o.tighten = t.AsDouble();
    if (!(o.tighten > 1)) t.Fail("must be greater than 1 (the reference run's tolerances are divided by it)");
    if (o.tighten > kMaxTighten)
      t.Fail(fmt::format("must be at most {:g} (beyond it the reference tolerances pass double's rounding)", kMaxTighten));
  }
  if (f["output_at_steps"].present()) o.output_at_steps = f["output_at_steps"].AsBool();
  return o;
}

}  // namespace rlfj
