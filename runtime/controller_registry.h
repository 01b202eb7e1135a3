#ifndef RLFJ_RUNTIME_CONTROLLER_REGISTRY_H_
#define RLFJ_RUNTIME_CONTROLLER_REGISTRY_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "runtime/controller.h"
#include "runtime/robot_model.h"
#include "core/yaml_field.h"
#include "runtime/psfb_gains.h"

namespace rlfj {

// Builds a controller for `robot` from the `gains` block of a scenario
// (controller.gains). A factory checks the block's keys and values and throws
// rlfj::InputError through YamlField for bad input.
using ControllerFactory =
    std::function<std::unique_ptr<Controller>(const RobotModel& robot, const YamlField& gains)>;

// Adds (or replaces) the controller called `name`. The built-in controllers
// are registered in controller_registry.cc; a new controller (psfb, emk, ...)
// adds one line there, and tests may register their own at run time.
void RegisterController(const std::string& name, ControllerFactory factory);

// The registered names, sorted.
std::vector<std::string> ControllerNames();

// Throws InputError (at `gains`'s file and line, key "controller.name") when
// no controller is called `name`, listing the known ones.
std::unique_ptr<Controller> MakeController(const std::string& name, const RobotModel& robot, const YamlField& gains);

// The factory of "rigid_pd": gains K_p, K_d (per joint or one value), tau
// (dirty-derivative time constant, default 0.002 s) and feedforward (none |
// gravity | rigid | flexible, default none).
std::unique_ptr<Controller> MakeRigidPd(const RobotModel& robot, const YamlField& gains);

// The gain blocks of a generated controller's `gains` mapping, by block name
// (runtime/psfb_gains.h), each value through YamlField's number rules. With
// `robot`, an initial estimate (Phi_v_hat0, theta_L_hat0, theta_f_hat0)
// written as `nominal` takes the description's values (TruePsfbParameters):
// the adaptation starts from the model the arm was generated from.
PsfbGainMap ReadGainBlocks(const YamlField& gains, const RobotModel* robot = nullptr);
// Those blocks packed for the generated controller `kind` (psfb or ofb) of
// `robot`; InputError at `gains` when the robot has no such controller or a
// block is missing, unknown or of the wrong size. `blocks`, when given,
// receives the blocks as written.
std::vector<double> PackedGains(const RobotModel& robot, const char* kind, const YamlField& gains,
                                PsfbGainMap* blocks = nullptr);

// The generated adaptive PSFB controller (runtime/generated_controller.h) with its
// gains by block name (runtime/psfb_gains.h), and the same controller with the
// estimates fixed at the truth and no adaptation ("emk").
std::unique_ptr<Controller> MakePsfb(const RobotModel& robot, const YamlField& gains);
std::unique_ptr<Controller> MakeEmk(const RobotModel& robot, const YamlField& gains);

// The generated adaptive output-feedback controller of Section 5 (docs/ofb.md),
// gains by block name; J, B, K_m default to the description's values.
std::unique_ptr<Controller> MakeOfb(const RobotModel& robot, const YamlField& gains);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_CONTROLLER_REGISTRY_H_
