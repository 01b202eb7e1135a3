// rlfj: command-line front end over the rlfj libraries.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/codegen_command.h"
#include "cli/run_guarded.h"
#include "runtime/robot_model.h"
#include "verify/model_checks.h"

int main(int argc, char** argv) {
  CLI::App app{"rlfj: symbolic code generation, simulation, identification and verification for rigid-link "
               "flexible-joint robots"};
  app.require_subcommand(1);
  auto codegen = rlfj::cli::AddCodegenCommand(app);

  auto* verify = app.add_subcommand("verify", "check generated code against identities and derivatives");
  verify->require_subcommand(1);
  auto* verify_model =
      verify->add_subcommand("model", "check a generated model's properties (Properties 1-5, regressor)");
  std::string robot;
  rlfj::ModelCheckOptions model_opts;
  verify_model->add_option("robot", robot, "generated robot name (generated/<robot>)")->required();
  verify_model->add_option("--points", model_opts.points, "random states per check")->check(CLI::PositiveNumber);
  verify_model->add_option("--seed", model_opts.seed, "random seed");

  CLI11_PARSE(app, argc, argv);
  return rlfj::cli::RunGuarded([&]() -> int {
    if (const int rc = codegen(); rc >= 0) return rc;
    if (*verify_model) {
      const rlfj::VerifyReport report = rlfj::VerifyModel(rlfj::FindRobot(robot), model_opts);
      std::cout << rlfj::FormatReport(report);
      return report.passed() ? 0 : 1;
    }
    return 0;
  });
}
