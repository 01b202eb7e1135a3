#include "cli/export_command.h"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <memory>

#include "core/input_error.h"
#include "deploy/controller_export.h"
#include "deploy/export_folder.h"
#include "runtime/generated_controller.h"
#include "runtime/scenario.h"

namespace rlfj::cli {
namespace {

// Line of `key` (dotted) in a scenario file, 0 when it cannot be found.
int KeyLine(const std::string& path, const std::string& key) {
  try {
    YAML::Node n = YAML::LoadFile(path);
    size_t start = 0;
    for (size_t dot = key.find('.'); ; dot = key.find('.', start)) {
      n = n[key.substr(start, dot - start)];
      if (!n) return 0;
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    return n.Mark().line + 1;
  } catch (const YAML::Exception&) {
    return 0;
  }
}

std::optional<deploy::ExportTrajectory> ExportedTrajectory(const Scenario& s) {
  deploy::ExportTrajectory t;
  t.type = s.trajectory_type;
  if (const auto* chirp = dynamic_cast<const SmoothStartChirp*>(s.trajectory.get())) {
    t.smooth = chirp->parameters();
  } else if (const auto* env = dynamic_cast<const SmoothStartEnvelope*>(s.trajectory.get())) {
    t.smooth = env->parameters();
  } else if (const auto* f = dynamic_cast<const FourierTrajectory*>(s.trajectory.get())) {
    t.omega_f = f->omega_f();
    t.joints = f->joints();
  } else {
    return std::nullopt;
  }
  return t;
}

}  // namespace

std::map<std::string, std::string> RenderExport(const std::string& robot_name, const std::string& controller,
                                                const std::string& scenario_path) {
  deploy::ControllerExport e;
  if (scenario_path.empty()) {
    if (controller.empty())
      throw InputError("command line", 0, "--controller", "name the controller (psfb, emk, ofb) or give --scenario");
    try {
      e.robot = &FindRobot(robot_name);
      e.gains = deploy::DescriptionGains(*e.robot, controller);
    } catch (const std::invalid_argument& err) {
      throw InputError("command line", 0, "robot", err.what());
    }
    e.controller = controller;
    e.gains_from = "defaults: the description's bounds and actuator values, all other gains 0 (set them before init)";
    return deploy::RenderControllerExport(e);
  }
  const Scenario s = LoadScenario(scenario_path);
  if (s.robot->name != robot_name)
    throw InputError(scenario_path, KeyLine(scenario_path, "robot"), "robot",
                     "the scenario is for robot '" + s.robot->name + "', not '" + robot_name + "'");
  if (!controller.empty() && s.controller_name != controller)
    throw InputError(scenario_path, KeyLine(scenario_path, "controller.name"), "controller.name",
                     "the scenario's controller is '" + s.controller_name + "', not '" + controller + "'");
  const auto* generated = dynamic_cast<const GeneratedController*>(s.controller.get());
  if (!generated)
    throw InputError(scenario_path, KeyLine(scenario_path, "controller.name"), "controller.name",
                     "controller '" + s.controller_name + "' is not exportable (exportable: psfb, emk, ofb)");
  if (s.options.mode != SimulationMode::kSampledData ||
      s.options.discretisation != ControllerDiscretisation::kForwardEuler)
    fmt::print(stderr,
               "rlfj export: note: {} is not a sampled-data run with the Euler step; the export is the sampled "
               "controller (forward Euler), which that scenario does not simulate\n",
               scenario_path);
  e.robot = s.robot;
  e.controller = s.controller_name;
  e.gains = generated->gains();
  e.gains_from = scenario_path;
  e.trajectory = ExportedTrajectory(s);
  return deploy::RenderControllerExport(e);
}

std::function<int()> AddExportCommand(CLI::App& app) {
  struct Options {
    std::string robot, controller, out, scenario;
    bool force = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("export", "export generated code for use outside rlfj");
  auto* ctl = cmd->add_subcommand("controller", "a dependency-free C/C++17 controller for a real-time loop");
  cmd->require_subcommand(1);
  ctl->add_option("robot", o->robot, "generated robot name")->required();
  ctl->add_option("--controller", o->controller, "psfb, emk or ofb (default: the scenario's)")
      ->check(CLI::IsMember({"psfb", "emk", "ofb"}));
  ctl->add_option("-o,--output", o->out, "output folder")->required();
  ctl->add_option("--scenario", o->scenario, "scenario whose gains (and trajectory) are compiled in")
      ->check(CLI::ExistingFile);
  ctl->add_flag("--force", o->force, "replace an output folder that was not written by rlfj export");
  return [o, ctl]() -> int {
    if (!*ctl) return -1;
    const auto files = RenderExport(o->robot, o->controller, o->scenario);
    deploy::WriteExportFolder(files, o->out, o->force);
    std::string names;
    for (const auto& [name, text] : files) names += (names.empty() ? "" : ", ") + name;
    fmt::print("rlfj export: {} -> {} ({})\n", o->robot, o->out, names);
    return 0;
  };
}

}  // namespace rlfj::cli
