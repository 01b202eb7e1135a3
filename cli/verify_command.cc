#include "cli/verify_command.h"

#include <iostream>
#include <memory>

#include <yaml-cpp/yaml.h>

#include "codegen/input_error.h"
#include "runtime/psfb_gains.h"
#include "runtime/robot_model.h"
#include "verify/controller_checks.h"
#include "verify/gain_analysis.h"
#include "verify/model_checks.h"

namespace rlfj::cli {
namespace {

// Robot and PSFB gains from a scenario (robot, controller.name, controller.gains).
std::pair<const RobotModel*, std::vector<double>> ReadGains(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path, 0, "", "cannot open file");
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "", "malformed YAML: " + e.msg);
  }
  auto line = [](const YAML::Node& n) { return n.Mark().line + 1; };
  if (!root["robot"]) throw InputError(path, 0, "robot", "missing required key");
  const RobotModel* robot = nullptr;
  try {
    robot = &FindRobot(root["robot"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw InputError(path, line(root["robot"]), "robot", e.what());
  }
  const YAML::Node c = root["controller"];
  if (!c || !c["gains"]) throw InputError(path, 0, "controller.gains", "missing required key");
  const std::string name = c["name"] ? c["name"].as<std::string>() : "psfb";
  if (name != "psfb" && name != "emk")
    throw InputError(path, line(c["name"]), "controller.name", "gains can be analysed for psfb and emk, not '" + name + "'");
  PsfbGainMap gains;
  for (const auto& kv : c["gains"]) {
    const std::string key = kv.first.as<std::string>();
    try {
      gains[key] = kv.second.IsSequence() ? kv.second.as<std::vector<double>>() : std::vector<double>{kv.second.as<double>()};
    } catch (const YAML::Exception&) {
      throw InputError(path, line(kv.second), "controller.gains." + key, "expected a number or a list of numbers");
    }
  }
  std::vector<double> packed;
  try {
    packed = PackPsfbGains(*robot, gains);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, line(c["gains"]), "controller.gains", e.what());
  }
  return {robot, name == "emk" ? EmkGains(*robot, packed) : packed};
}

}  // namespace

std::function<int()> AddVerifyCommand(CLI::App& app) {
  struct Options {
    std::string robot;
    ModelCheckOptions model;
    ControllerCheckOptions controller;
    std::string gains_file;
    std::vector<double> q_d0, rates;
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

  auto* gains = verify->add_subcommand(
      "gains", "the sufficient gain condition (79) and the eigenvalues of the linearised closed loop at rest");
  gains->add_option("scenario", o->gains_file, "scenario (or any YAML with robot and controller.gains)")->required();
  gains->add_option("--at", o->q_d0, "desired position to rest at (default: zeros)");
  gains->add_option("--rate", o->rates, "sample rates for the sampled-data check, Hz (default 2500)");

  return [o, verify, model, controller, gains]() -> int {
    if (!*verify) return -1;
    if (*gains) {
      const auto [robot, packed] = ReadGains(o->gains_file);
      std::vector<double> q_d0 = o->q_d0;
      if (q_d0.empty()) q_d0.assign(robot->dof, 0.0);
      if (static_cast<int>(q_d0.size()) != robot->dof)
        throw InputError("--at", 0, "", "expected " + std::to_string(robot->dof) + " values");
      const GainCondition c = EvaluateCondition79(*robot, packed);
      const ClosedLoopPoint rest = RestPoint(*robot, packed, q_d0);
      const Linearisation lin = LineariseClosedLoop(*robot, rest);
      std::vector<SampledLinearisation> sampled;
      for (double rate : o->rates.empty() ? std::vector<double>{2500} : o->rates)
        for (Discretisation d : {Discretisation::kForwardEuler, Discretisation::kExact, Discretisation::kBackwardEuler})
          sampled.push_back(LineariseSampledData(*robot, rest, rate, d));
      std::cout << FormatGainReport(*robot, c, lin, sampled);
      bool unstable = sampled.front().spectral_radius >= 1;
      for (const auto& l : lin.eigenvalues) unstable |= l.real() > 1e-9 * std::max(1.0, std::abs(l));
      return c.violated || unstable ? 1 : 0;
    }
    VerifyReport report;
    if (*model) report = VerifyModel(FindRobot(o->robot), o->model);
    if (*controller) report = VerifyController(FindRobot(o->robot), o->controller);
    std::cout << FormatReport(report);
    return report.passed() ? 0 : 1;
  };
}

}  // namespace rlfj::cli
