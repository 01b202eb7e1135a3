#ifndef RLFJ_CLI_SCENARIO_GAINS_H_
#define RLFJ_CLI_SCENARIO_GAINS_H_

#include <string>
#include <vector>

#include "runtime/psfb_gains.h"
#include "runtime/robot_model.h"

namespace rlfj::cli {

// The robot and PSFB gains of a scenario (keys robot, controller.name,
// controller.gains; other keys are ignored).
struct ScenarioGains {
  const RobotModel* robot = nullptr;
  std::string controller;  // psfb, emk or ofb
  std::string kind;        // the generated controller: psfb (also for emk) or ofb
  PsfbGainMap gains;       // as written
  std::vector<double> packed;  // packed; for emk with the estimates at the truth
};

// Throws InputError naming the file, line and key for a missing robot or
// gains, an unknown robot, a controller other than psfb/emk, or bad gains.
ScenarioGains ReadScenarioGains(const std::string& path);

}  // namespace rlfj::cli

#endif  // RLFJ_CLI_SCENARIO_GAINS_H_
