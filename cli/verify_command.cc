#include "cli/verify_command.h"

#include <iostream>
#include <memory>

#include "runtime/scenario_gains.h"
#include "core/input_error.h"
#include "runtime/robot_model.h"
#include "verify/controller_checks.h"
#include "verify/gain_analysis.h"
#include "verify/model_checks.h"
#include "verify/ofb_lyapunov.h"
#include "verify/trajectory_points.h"

namespace rlfj::cli {
using namespace rlfj::verify;  // verify/
std::function<int()> AddVerifyCommand(CLI::App& app) {
  struct Options {
    std::string robot;
    ModelCheckOptions model;
    ControllerCheckOptions controller;
    std::string gains_file, along, lyapunov_file;
    int lyapunov_points = 200;
    bool json = false;
    std::vector<double> q_d0, rates;
  };
  auto o = std::make_shared<Options>();
  auto* verify = app.add_subcommand("verify", "check generated code against identities and derivatives");
  verify->require_subcommand(1);

  auto* model = verify->add_subcommand("model", "check a generated model's properties (Properties 1-5, regressor)");
  model->add_option("robot", o->robot, "generated robot name (generated/<robot>)")->required();
  model->add_option("--points", o->model.points, "random states per check")->check(CLI::PositiveNumber);
  model->add_option("--seed", o->model.seed, "random seed");
  model->add_flag("--json", o->json, "print the table as JSON (every number to round-trip precision)");

  auto* controller = verify->add_subcommand(
      "controller", "check every derived time derivative of a generated controller against complex-step and FD");
  controller->add_option("robot", o->robot, "generated robot name (generated/<robot>)")->required();
  controller->add_option("--points", o->controller.points, "random closed-loop points")->check(CLI::PositiveNumber);
  controller->add_option("--seed", o->controller.seed, "random seed");
  controller->add_option("--controller", o->controller.kind, "generated controller: psfb (Sections 3-4) or ofb (Section 5)")
      ->check(CLI::IsMember({"psfb", "ofb"}));
  controller->add_flag("--json", o->json, "print the table as JSON (every number to round-trip precision)");
  controller->add_option("--along", o->along,
                         "check at states along this scenario's simulated run (psfb/emk/ofb) instead of random points");

  auto* gains = verify->add_subcommand(
      "gains", "the sufficient gain condition (79) and the eigenvalues of the linearised closed loop at rest");
  gains->add_option("scenario", o->gains_file, "scenario (or any YAML with robot and controller.gains)")->required();
  gains->add_option("--at", o->q_d0, "configuration held at rest (default: the scenario's q_d at t0)");
  gains->add_option("--rate", o->rates, "sample rates for the sampled-data check, Hz (default 2500)");

  auto* lyapunov = verify->add_subcommand(
      "lyapunov", "the OFB's Lyapunov function V5 (94) along a scenario's run: identity, condition (97), decrease");
  lyapunov->add_option("scenario", o->lyapunov_file, "scenario with an ofb controller")->required();
  lyapunov->add_option("--points", o->lyapunov_points, "states along the run")->check(CLI::PositiveNumber);

  return [o, verify, model, controller, gains, lyapunov]() -> int {
    if (!*verify) return -1;
    if (*lyapunov) {
      std::string kind;
      const std::vector<ClosedLoopPoint> pts = PointsAlongScenario(o->lyapunov_file, o->lyapunov_points, &kind);
      if (kind != "ofb") throw std::runtime_error(o->lyapunov_file + ": verify lyapunov needs an ofb controller");
      const LyapunovCheck check = CheckOfbLyapunov(*ReadScenarioGains(o->lyapunov_file).robot, pts, true);
      std::cout << FormatLyapunovCheck(check);
      return check.report.passed() ? 0 : 1;
    }
    if (*gains) {
      const ScenarioGains sg = ReadScenarioGains(o->gains_file);
      const RobotModel* robot = sg.robot;
      const std::vector<double>& packed = sg.packed;
      std::vector<double> q_d0 = o->q_d0;
      if (q_d0.empty()) q_d0 = ScenarioRestConfiguration(o->gains_file);
      if (static_cast<int>(q_d0.size()) != robot->dof)
        throw InputError("--at", 0, "", "expected " + std::to_string(robot->dof) + " values");
      const GainAnalysis a =
          AnalyseGains(*robot, sg.kind, packed, q_d0, o->rates.empty() ? std::vector<double>{2500} : o->rates);
      std::cout << FormatGainReport(*robot, a.has_condition ? &a.condition : nullptr, a.continuous, a.sampled);
      return a.passed() ? 0 : 1;
    }
    VerifyReport report;
    if (*model) report = VerifyModel(FindRobot(o->robot), o->model);
    if (*controller) {
      ControllerCheckOptions opt = o->controller;
      if (!o->along.empty()) opt.at = PointsAlongScenario(o->along, opt.points, &opt.kind);
      report = VerifyController(FindRobot(o->robot), opt);
      if (!o->along.empty()) report.subject += " along " + o->along;
    }
    std::cout << (o->json ? ReportJson(report).dump(2) + "\n" : FormatReport(report));
    return report.passed() ? 0 : 1;
  };
}

}  // namespace rlfj::cli
