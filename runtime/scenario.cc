#include "runtime/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/input_error.h"
#include "runtime/controller_registry.h"
#include "core/yaml_field.h"

namespace rlfj {
namespace {

std::shared_ptr<const Trajectory> ReadTrajectory(const YamlField& f, size_t n, std::string* type) {
  *type = f.Require("type").AsChoice({"smooth_start_chirp", "smooth_start_envelope", "fourier", "expression"});
  if (*type == "smooth_start_chirp" || *type == "smooth_start_envelope") {
    f.CheckKeys({"type", "amplitude", "omega", "c"});
    SmoothStartParameters p;
    p.amplitude = f["amplitude"].present() ? f["amplitude"].AsVector(n) : std::vector<double>(n, 1.0);
    p.omega = f["omega"].present() ? f["omega"].AsVector(n) : std::vector<double>(n, 2.5);
    p.c = f["c"].present() ? f["c"].AsPositiveVector(n) : std::vector<double>(n, 0.01);
    if (*type == "smooth_start_chirp") return std::make_shared<SmoothStartChirp>(p);
    return std::make_shared<SmoothStartEnvelope>(p);
  }
  if (*type == "fourier") {
    f.CheckKeys({"type", "omega_f", "joints"});
    const double omega_f = f.Require("omega_f").AsPositive();
    const YamlField joints = f.Require("joints");
    if (!joints.node().IsSequence() || joints.node().size() != n)
      joints.Fail("expected a list of " + std::to_string(n) + " joints ({offset, a, b} each)");
    std::vector<FourierJoint> js;
    for (size_t i = 0; i < n; ++i) {
      const YamlField j = joints[i];
      j.CheckKeys({"offset", "a", "b"});
      FourierJoint fj;
      fj.offset = j["offset"].present() ? j["offset"].AsDouble() : 0.0;
      const YamlField a = j.Require("a"), b = j.Require("b");
      if (!a.node().IsSequence()) a.Fail("expected a list of sine coefficients");
      if (!b.node().IsSequence() || b.node().size() != a.node().size())
        b.Fail("expected a list of cosine coefficients as long as 'a'");
      fj.a = a.AsVector(a.node().size());
      fj.b = b.AsVector(b.node().size());
      js.push_back(fj);
    }
    return std::make_shared<FourierTrajectory>(omega_f, js);
  }
  f.CheckKeys({"type", "q_d"});
  const YamlField q_d = f.Require("q_d");
  if (!q_d.node().IsSequence() || q_d.node().size() != n)
    q_d.Fail("expected a list of " + std::to_string(n) + " expressions in t (one per joint)");
  std::vector<ExpressionSource> src;
  for (size_t i = 0; i < n; ++i) {
    const YamlField e = q_d[i];
    src.push_back({e.AsString(), e.file(), e.line(), e.key()});
  }
  return std::make_shared<ExpressionTrajectory>(src);
}

void ReadPlantOverrides(const YamlField& f, const RobotModel& robot, Scenario* s) {
  f.CheckKeys({"theta", "J", "B", "K_m"});
  const size_t n = static_cast<size_t>(robot.dof);
  if (const YamlField th = f["theta"]; th.present()) {
    th.CheckKeys(std::set<std::string>(robot.param_names.begin(), robot.param_names.end()));
    for (const std::string& k : th.Keys()) {
      const auto it = std::find(robot.param_names.begin(), robot.param_names.end(), k);
      s->plant.theta[static_cast<size_t>(it - robot.param_names.begin())] = th[k].AsDouble();
      s->overridden.push_back("theta." + k);
    }
  }
  const std::pair<const char*, std::vector<double>*> blocks[] = {
      {"J", &s->plant.J}, {"B", &s->plant.B}, {"K_m", &s->plant.K_m}};
  for (const auto& [key, v] : blocks) {
    if (!f[key].present()) continue;
    *v = std::string(key) == "B" ? f[key].AsNonNegativeVector(n) : f[key].AsPositiveVector(n);
    s->overridden.push_back(key);
  }
}

void ReadInitialState(const YamlField& f, size_t n, InitialState* init) {
  f.CheckKeys({"q", "qdot", "q_m", "q_mdot"});
  const std::pair<const char*, std::vector<double>*> blocks[] = {
      {"q", &init->q}, {"qdot", &init->qdot}, {"q_m", &init->q_m}, {"q_mdot", &init->q_mdot}};
  for (const auto& [key, v] : blocks)
    if (f[key].present()) *v = f[key].AsVector(n);
}

void ReadSampledData(const YamlField& root, size_t n, SimulationOptions* o) {
  if (root["sample_rate"].present()) o->sample_rate = root["sample_rate"].AsPositive();
  if (root["controller_discretisation"].present())
    o->discretisation = root["controller_discretisation"].AsChoice({"euler", "exact"}) == "euler"
                            ? ControllerDiscretisation::kForwardEuler
                            : ControllerDiscretisation::kExact;
  if (root["inter_sample_method"].present())
    o->inter_sample_method = root["inter_sample_method"].AsChoice({"adams", "bdf"}) == "adams"
                                 ? InterSampleMethod::kAdamsFixedPoint
                                 : InterSampleMethod::kBdfNewton;
  if (const YamlField m = root["measurement"]; m.present()) {
    m.CheckKeys({"link_counts_per_rev", "motor_counts_per_rev", "link_noise_std", "motor_noise_std", "seed"});
    MeasurementModel& mm = o->measurement;
    if (m["link_counts_per_rev"].present()) mm.link_counts_per_rev = m["link_counts_per_rev"].AsNonNegative();
    if (m["motor_counts_per_rev"].present()) mm.motor_counts_per_rev = m["motor_counts_per_rev"].AsNonNegative();
    if (m["link_noise_std"].present()) mm.link_noise_std = m["link_noise_std"].AsNonNegative();
    if (m["motor_noise_std"].present()) mm.motor_noise_std = m["motor_noise_std"].AsNonNegative();
    if (m["seed"].present()) {
      const long seed = m["seed"].AsInteger();
      if (seed < 0) m["seed"].Fail("must be non-negative");
      mm.noise_seed = static_cast<std::uint64_t>(seed);
    }
  }
  if (root["torque_limit"].present()) o->torque_limit = root["torque_limit"].AsPositiveVector(n);
}

void ReadTolerances(const YamlField& f, SimulationOptions* o) {
  f.CheckKeys({"rtol", "atol", "max_steps"});
  if (f["rtol"].present()) o->rtol = f["rtol"].AsPositive();
  if (const YamlField a = f["atol"]; a.present()) {
    if (a.node().IsSequence()) {
      o->atol = a.AsPositiveVector(a.node().size());
    } else {
      o->atol = {a.AsPositive()};
    }
  }
  if (f["max_steps"].present()) {
    o->max_steps = f["max_steps"].AsInteger();
    if (o->max_steps < 1) f["max_steps"].Fail("must be at least 1");
  }
}

Scenario Parse(const YamlField& root, const std::string& text) {
  if (!root.node().IsMap()) root.Fail("expected a mapping at the top level");
  root.CheckKeys({"name", "description", "robot", "controller", "trajectory", "duration", "t0", "mode", "sample_rate",
                  "controller_discretisation", "inter_sample_method", "measurement", "torque_limit", "initial_state",
                  "tolerances", "plant", "outputs", "accuracy"});
  Scenario s;
  s.file = root.file();
  s.source_text = text;
  s.name = root["name"].present() ? root["name"].AsString() : std::filesystem::path(s.file).stem().string();
  if (root["description"].present()) s.description = root["description"].AsString();

  const YamlField robot = root.Require("robot");
  try {
    s.robot = &FindRobot(robot.AsString());
  } catch (const std::invalid_argument& e) {
    robot.Fail(e.what());
  }
  const size_t n = static_cast<size_t>(s.robot->dof);
  s.plant = TrueParameters(*s.robot);
  if (root["plant"].present()) ReadPlantOverrides(root["plant"], *s.robot, &s);
  try {
    CheckPlantParameters(*s.robot, s.plant);
  } catch (const std::invalid_argument& e) {
    root["plant"].Fail(e.what());
  }

  const YamlField controller = root.Require("controller");
  controller.CheckKeys({"name", "gains"});
  const YamlField name = controller.Require("name");
  s.controller_name = name.AsString();
  const std::vector<std::string> known = ControllerNames();
  if (std::find(known.begin(), known.end(), s.controller_name) == known.end()) {
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    name.Fail("unknown controller '" + s.controller_name + "' (known: " + list + ")");
  }
  const YamlField gains = controller["gains"];
  try {
    s.controller = MakeController(s.controller_name, *s.robot, gains);
  } catch (const std::invalid_argument& e) {
    // A factory's own checks failed in a controller's constructor.
    gains.Fail(e.what());
  }

  const YamlField trajectory = root.Require("trajectory");
  try {
    s.trajectory = ReadTrajectory(trajectory, n, &s.trajectory_type);
  } catch (const std::invalid_argument& e) {
    trajectory.Fail(e.what());
  }

  SimulationOptions& o = s.options;
  if (root["t0"].present()) o.t0 = root["t0"].AsDouble();
  o.t_final = o.t0 + root.Require("duration").AsPositive();
  const std::string mode =
      root["mode"].present() ? root["mode"].AsChoice({"continuous", "sampled"}) : std::string("continuous");
  o.mode = mode == "sampled" ? SimulationMode::kSampledData : SimulationMode::kContinuous;
  if (o.mode == SimulationMode::kContinuous) {
    for (const char* k :
         {"sample_rate", "controller_discretisation", "inter_sample_method", "measurement", "torque_limit"})
      if (root[k].present()) root[k].Fail("only allowed with 'mode: sampled' (continuous mode has exact measurements)");
  } else {
    ReadSampledData(root, n, &o);
  }
  if (root["initial_state"].present()) ReadInitialState(root["initial_state"], n, &s.initial);
  if (root["tolerances"].present()) ReadTolerances(root["tolerances"], &o);
  const int states = 4 * s.robot->dof + ((o.mode == SimulationMode::kContinuous ||
                                          o.discretisation == ControllerDiscretisation::kExact)
                                             ? s.controller->num_states()
                                             : 0);
  if (o.atol.size() != 1 && static_cast<int>(o.atol.size()) != states)
    root["tolerances"]["atol"].Fail("expected one value or " + std::to_string(states) +
                                    " (one per integrated state: plant, then controller)");

  if (const YamlField out = root["outputs"]; out.present()) {
    out.CheckKeys({"log_rate", "steady_state_window", "plots"});
    if (out["log_rate"].present()) o.output_interval = 1.0 / out["log_rate"].AsPositive();
    if (out["steady_state_window"].present()) s.steady_state_window = out["steady_state_window"].AsPositive();
    if (out["plots"].present()) s.plots = out["plots"].AsBool();
  }
  if (root["accuracy"].present()) {
    s.accuracy = ReadAccuracyOptions(root["accuracy"], o.t0, o.t_final);
    o.output_at_steps = s.accuracy.output_at_steps;
  }
  return s;
}

}  // namespace

Scenario ParseScenario(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "malformed YAML: " + e.msg);
  }
  return Parse(YamlField::Root(root, file), text);
}

Scenario LoadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseScenario(ss.str(), path);
}

}  // namespace rlfj
