#ifndef RLFJ_RUNTIME_SCENARIO_GAINS_H_
#define RLFJ_RUNTIME_SCENARIO_GAINS_H_

#include <string>
#include <vector>

#include "runtime/psfb_gains.h"
#include "runtime/robot_model.h"

namespace rlfj {

// The robot and generated-controller gains of a scenario (keys robot,
// controller.name, controller.gains; other keys are ignored), for the gain
// analysis and tuning, which need no trajectory or simulation settings.
struct ScenarioGains {
  const RobotModel* robot = nullptr;
  std::string controller;      // psfb, emk or ofb
  std::string kind;            // the generated controller: psfb (also for emk) or ofb
  PsfbGainMap gains;           // as written
  std::vector<double> packed;  // packed; for emk with the estimates at the truth
};

// Read with the scenario parser's rules (strict YAML, its robot lookup, the
// controller registry's gain blocks). Throws InputError naming the file,
// line and key for a missing robot or gains, an unknown robot, a controller
// other than psfb/emk/ofb, or bad gains.
ScenarioGains ReadScenarioGains(const std::string& path);

// The scenario at `path` (read by ReadScenarioGains first) as YAML with its
// controller.gains blocks set to `gains` (6 significant digits), "_tuned"
// appended to its name and the tuning noted in its description: the body of
// the scenario `rlfj tune` writes.
std::string TunedScenarioYaml(const std::string& path, const PsfbGainMap& gains, double rate);

// q_d(t0) of the scenario at `path` (read in full by LoadScenario): the
// configuration whose held equilibrium the gain analysis and tuning linearise
// about by default. Under gravity the arm rests there deflected, not at zero.
std::vector<double> ScenarioRestConfiguration(const std::string& path);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_SCENARIO_GAINS_H_
