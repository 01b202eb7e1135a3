#ifndef RLFJ_IDENTIFY_REFERENCE_VALUES_H_
#define RLFJ_IDENTIFY_REFERENCE_VALUES_H_

#include <Eigen/Core>
#include <optional>
#include <string>

#include "runtime/robot_model.h"

namespace rlfj::identify {

// Values to compare identified parameters with, in the order of
// ParameterLayout: θ_b, J, B, K_m.
struct ReferenceValues {
  std::string source;  // where they come from, for the report
  Eigen::VectorXd x;
};

// The robot description's values (robots/<robot>.yaml through the generated
// model): the truth of a simulation that did not override the plant, and
// only nominal values for a log from hardware.
ReferenceValues DescriptionReference(const RobotModel& robot);

// The plant that produced the log when it was written by `rlfj simulate`:
// the "plant" block of meta.json in the log's folder (θ by parameter name, J,
// B, K_m; the scenario's overrides included). nullopt when there is no
// meta.json. Throws rlfj::InputError naming meta.json when it is not JSON,
// names another robot or its plant block is incomplete.
std::optional<ReferenceValues> RunFolderReference(const RobotModel& robot, const std::string& log_path);

}  // namespace rlfj::identify

#endif  // RLFJ_IDENTIFY_REFERENCE_VALUES_H_
