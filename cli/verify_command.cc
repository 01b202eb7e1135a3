#include "cli/verify_command.h"

#include <iostream>
#include <memory>

#include "runtime/robot_model.h"
#include "verify/controller_checks.h"
#include "verify/model_checks.h"

namespace rlfj::cli {

std::function<int()> AddVerifyCommand(CLI::App& app) {
  struct Options {
    std::string robot;
    ModelCheckOptions model;
    ControllerCheckOptions controller;
  };
  auto o = std::make_shared<Options>();
  auto* verify = app.add_subcommand("verify", "check generated code against identities and derivatives");
  verify->require_subcommand(1);

  auto* model = verify->add_subcommand("model", "check a generated model's properties (Properties 1-5, regressor)");
  model->add_option("robot", o->robot, "generated robot name (generated/<robot>)")->required();
  model->add_option("--points", o->model.points, "random states per check")->check(CLI::PositiveNumber);
  model->add_option("--seed", o->model.seed, "random seed");

  auto* controller = verify->add_subcommand(
      "controller", "check every derived time derivative of the PSFB controller against complex-step and FD");
  controller->add_option("robot", o->robot, "generated robot name (generated/<robot>)")->required();
  controller->add_option("--points", o->controller.points, "random closed-loop points")->check(CLI::PositiveNumber);
  controller->add_option("--seed", o->controller.seed, "random seed");

  return [o, verify, model, controller]() -> int {
    if (!*verify) return -1;
    VerifyReport report;
    if (*model) report = VerifyModel(FindRobot(o->robot), o->model);
    if (*controller) report = VerifyController(FindRobot(o->robot), o->controller);
    std::cout << FormatReport(report);
    return report.passed() ? 0 : 1;
  };
}

}  // namespace rlfj::cli
