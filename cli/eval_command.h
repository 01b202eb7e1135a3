#ifndef RLFJ_CLI_EVAL_COMMAND_H_
#define RLFJ_CLI_EVAL_COMMAND_H_

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>

#include "runtime/robot_model.h"

namespace rlfj::cli {

// Adds `eval ROBOT POINT.json [--controller psfb|ofb] [--name NAME]...`:
// evaluates a generated controller's named intermediates, u and ẋ at a point
// and prints JSON.
std::function<int()> AddEvalCommand(CLI::App& app);

// The evaluation itself (also used by tests). `point` holds "q", "q_m",
// "qd_jet" (five rows: q_d and its four derivatives), "gains" (by block name,
// see psfb_gains.h) and optionally "state" (by block name; default the
// initial state) and "t" (echoed); "q_m" may be left out for ofb. `names`
// selects outputs (empty: all). Throws InputError naming `file` and the key
// for malformed points or a robot without controller `kind`.
nlohmann::ordered_json EvaluateAt(const RobotModel& robot, const nlohmann::json& point,
                                  const std::vector<std::string>& names, const std::string& file,
                                  const std::string& kind = "psfb");

}  // namespace rlfj::cli

#endif  // RLFJ_CLI_EVAL_COMMAND_H_
