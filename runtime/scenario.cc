#include "runtime/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <stdexcept>

#include "core/input_error.h"
#include "core/number.h"
#include <fmt/core.h>
#include "runtime/controller_registry.h"
#include "core/yaml_field.h"
#include "core/yaml_load.h"
#include "runtime/feedforward.h"
#include "runtime/held_equilibrium.h"

namespace rlfj {
namespace {

using L = ScenarioLimits;

// A vector (one value or one per entry, see YamlField::AsVector) with every
// entry in [lo, hi], the failing entry named.
std::vector<double> Bounded(const YamlField& f, size_t n, double lo, double hi) {
  std::vector<double> v = f.AsVector(n);
  for (size_t i = 0; i < n; ++i)
    if (!(v[i] >= lo && v[i] <= hi))
      (f.node().IsSequence() ? f[i] : f).Fail("must be in " + RangeText(lo, hi) + ", got " + std::to_string(v[i]));
  return v;
}

// Rejects, before anything runs, a run too long to finish or a log too large
// to write: the number of samples (sampled mode), and the log's size as rows
// times columns times the widest field (a %.17g double and its comma).
void CheckRunSize(const YamlField& root, const Scenario& s) {
  const SimulationOptions& o = s.options;
  const double length = o.t_final - o.t0;
  if (o.mode == SimulationMode::kSampledData) {
    const double samples = length * o.sample_rate;
    if (samples < 1)
      root["duration"].Fail("is shorter than one sample period 1/sample_rate (the run would simulate nothing)");
    if (samples > L::kMaxSamples)
      (root["sample_rate"].present() ? root["sample_rate"] : root["duration"])
          .Fail(fmt::format("duration x sample_rate is {:.3g} samples, more than {:.3g}", samples, L::kMaxSamples));
  }
  double rows = length / o.output_interval + 2;
  if (o.mode == SimulationMode::kSampledData) rows = std::min(rows, length * o.sample_rate + 2);
  const double columns = static_cast<double>(
      LogColumns(s.robot->dof, o.mode, s.controller->state_names(), s.controller->output_names()).size());
  const double bytes = rows * columns * L::kLogBytesPerField;
  if (bytes > s.max_log_bytes) {
    const YamlField rate = root["outputs"]["log_rate"];
    (rate.present() ? rate : root["duration"])
        .Fail(fmt::format("the log would be about {:.3g} bytes ({:.3g} rows x {:g} columns), above "
                          "outputs.max_log_bytes = {:.3g}: lower outputs.log_rate or the duration, or raise "
                          "outputs.max_log_bytes",
                          bytes, rows, columns, s.max_log_bytes));
  }
}

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// Evaluates the desired motion and the controller once at t0, so that a
// value that only fails when used (q_d = 1/t at t0 = 0, a gain that makes u
// overflow) is an input error naming its key instead of a run that dies at
// its first step.
void CheckFirstEvaluation(const YamlField& root, const Scenario& s) {
  const double t0 = s.options.t0;
  const size_t n = static_cast<size_t>(s.robot->dof);
  const YamlField trajectory = root["trajectory"];
  TrajectoryJet<double> jet;
  s.trajectory->Evaluate(t0, &jet);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 5; ++k)
      if (!std::isfinite(jet[k][i])) {
        const YamlField where = s.trajectory_type == "expression" ? trajectory["q_d"][i] : trajectory;
        where.Fail(fmt::format("the desired motion is not finite at t0 = {:g} s (derivative {} of joint {} is {})",
                               t0, k, i + 1, jet[k][i]));
      }
  MotorFeedforward<double> ff;
  FlexibleJointFeedforward(*s.robot, s.plant).Evaluate(jet, &ff);
  if (!AllFinite(ff.q_md) || !AllFinite(ff.qdot_md))
    trajectory.Fail(fmt::format("the motor motion q_md this trajectory needs is not finite at t0 = {:g} s", t0));
  const InitialState& init = s.initial;
  const std::vector<double> held_q_m =
      init.held_equilibrium ? HeldMotorPosition(*s.robot, s.plant.theta, s.plant.K_m, jet[0].data())
                            : std::vector<double>();
  const std::vector<double>& q = init.q.empty() ? jet[0] : init.q;
  const std::vector<double>& q_m = init.held_equilibrium ? held_q_m : init.q_m.empty() ? ff.q_md : init.q_m;
  std::vector<double> x(static_cast<size_t>(s.controller->num_states())), u(n), x_dot(x.size());
  s.controller->InitialState(t0, jet, q.data(), q_m.data(), x.data());
  const YamlField gains = root["controller"]["gains"].present() ? root["controller"]["gains"] : root["controller"];
  if (!AllFinite(x)) gains.Fail(fmt::format("the controller's initial state is not finite at t0 = {:g} s", t0));

  const ControllerStatus status = s.controller->Evaluate(t0, jet, q.data(), q_m.data(), x.data(), u.data(), x_dot.data());
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(u[i]))
      gains.Fail(fmt::format("the control u{} is not finite at t0 = {:g} s ({})", i + 1, t0, u[i]));
  if (!AllFinite(x_dot)) gains.Fail(fmt::format("the controller's state derivative is not finite at t0 = {:g} s", t0));
  if (!status.ok) gains.Fail(fmt::format("the controller fails at t0 = {:g} s: {}", t0, status.message));
}

std::shared_ptr<const Trajectory> ReadTrajectory(const YamlField& f, size_t n, std::string* type) {
  *type = f.Require("type").AsChoice({"smooth_start_chirp", "smooth_start_envelope", "fourier", "expression"});
  if (*type == "smooth_start_chirp" || *type == "smooth_start_envelope") {
    f.CheckKeys({"type", "amplitude", "omega", "c"});
    SmoothStartParameters p;
    p.amplitude = f["amplitude"].present() ? Bounded(f["amplitude"], n, -L::kMaxAngle, L::kMaxAngle)
                                           : std::vector<double>(n, 1.0);
    p.omega = f["omega"].present() ? Bounded(f["omega"], n, -L::kMaxFrequency, L::kMaxFrequency)
                                   : std::vector<double>(n, 2.5);
    p.c = f["c"].present() ? Bounded(f["c"], n, 0, L::kMaxStartRate) : std::vector<double>(n, 0.01);
    for (size_t i = 0; i < n; ++i)
      if (!(p.c[i] > 0)) (f["c"].node().IsSequence() ? f["c"][i] : f["c"]).Fail("must be positive");
    if (*type == "smooth_start_chirp") return std::make_shared<SmoothStartChirp>(p);
    return std::make_shared<SmoothStartEnvelope>(p);
  }
  if (*type == "fourier") {
    f.CheckKeys({"type", "omega_f", "joints", "c"});
    const double omega_f = f.Require("omega_f").AsDoubleIn(0, L::kMaxFrequency);
    if (!(omega_f > 0)) f["omega_f"].Fail("must be positive");
    const YamlField joints = f.Require("joints");
    if (!joints.node().IsSequence() || joints.node().size() != n)
      joints.Fail("expected a list of " + std::to_string(n) + " joints ({offset, a, b} each)");
    std::vector<FourierJoint> js;
    for (size_t i = 0; i < n; ++i) {
      const YamlField j = joints[i];
      j.CheckKeys({"offset", "a", "b"});
      FourierJoint fj;
      fj.offset = j["offset"].present() ? j["offset"].AsDoubleIn(-L::kMaxAngle, L::kMaxAngle) : 0.0;
      const YamlField a = j.Require("a"), b = j.Require("b");
      if (!a.node().IsSequence()) a.Fail("expected a list of sine coefficients");
      if (!b.node().IsSequence() || b.node().size() != a.node().size())
        b.Fail("expected a list of cosine coefficients as long as 'a'");
      if (a.node().size() > L::kMaxHarmonics)
        a.Fail("at most " + std::to_string(L::kMaxHarmonics) + " harmonics");
      fj.a = Bounded(a, a.node().size(), -L::kMaxAngle, L::kMaxAngle);
      fj.b = Bounded(b, b.node().size(), -L::kMaxAngle, L::kMaxAngle);
      js.push_back(fj);
    }
    if (const YamlField c = f["c"]; c.present()) {
      const double rate = c.AsDoubleIn(0, L::kMaxStartRate);
      if (!(rate > 0)) c.Fail("must be positive (the start envelope's rate, 1/s^4)");
      return std::make_shared<SmoothStartFourier>(omega_f, js, rate);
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
      s->plant.theta[static_cast<size_t>(it - robot.param_names.begin())] =
          th[k].AsDoubleIn(-L::kMaxPlantValue, L::kMaxPlantValue);
      s->overridden.push_back("theta." + k);
    }
  }
  const std::pair<const char*, std::vector<double>*> blocks[] = {
      {"J", &s->plant.J}, {"B", &s->plant.B}, {"K_m", &s->plant.K_m}};
  for (const auto& [key, v] : blocks) {
    if (!f[key].present()) continue;
    *v = std::string(key) == "B" ? f[key].AsNonNegativeVector(n) : f[key].AsPositiveVector(n);
    Bounded(f[key], n, 0, L::kMaxPlantValue);
    s->overridden.push_back(key);
  }
}

// A mapping (any subset of q, qdot, q_m, q_mdot) or the word held_equilibrium.
void ReadInitialState(const YamlField& f, size_t n, InitialState* init) {
  if (f.node().IsScalar()) {
    if (f.AsString() != "held_equilibrium")
      f.Fail("expected 'held_equilibrium' or a mapping with any of q, qdot, q_m, q_mdot, got '" + f.AsString() + "'");
    init->held_equilibrium = true;
    return;
  }
  f.CheckKeys({"q", "qdot", "q_m", "q_mdot"});
  const std::pair<const char*, std::vector<double>*> blocks[] = {
      {"q", &init->q}, {"qdot", &init->qdot}, {"q_m", &init->q_m}, {"q_mdot", &init->q_mdot}};
  for (const auto& [key, v] : blocks)
    if (f[key].present()) *v = Bounded(f[key], n, -L::kMaxInitialState, L::kMaxInitialState);
}

void ReadSampledData(const YamlField& root, size_t n, SimulationOptions* o) {
  if (root["sample_rate"].present()) {
    o->sample_rate = root["sample_rate"].AsDoubleIn(0, L::kMaxSampleRate);
    if (!(o->sample_rate > 0)) root["sample_rate"].Fail("must be positive");
  }
  if (root["controller_discretisation"].present())
    o->discretisation = root["controller_discretisation"].AsChoice({"euler", "exact"}) == "euler"
                            ? ControllerDiscretisation::kForwardEuler
                            : ControllerDiscretisation::kExact;
  if (root["inter_sample_method"].present()) {
    const std::string m = root["inter_sample_method"].AsChoice({"adams", "bdf", "erk", "auto"});
    o->inter_sample_method = m == "adams" ? InterSampleMethod::kAdamsFixedPoint
                             : m == "bdf" ? InterSampleMethod::kBdfNewton
                             : m == "erk" ? InterSampleMethod::kExplicitRungeKutta
                                          : InterSampleMethod::kAuto;
  }
  if (const YamlField m = root["measurement"]; m.present()) {
    m.CheckKeys({"link_counts_per_rev", "motor_counts_per_rev", "link_noise_std", "motor_noise_std", "seed"});
    MeasurementModel& mm = o->measurement;
    if (m["link_counts_per_rev"].present())
      mm.link_counts_per_rev = m["link_counts_per_rev"].AsDoubleIn(0, L::kMaxCountsPerRev);
    if (m["motor_counts_per_rev"].present())
      mm.motor_counts_per_rev = m["motor_counts_per_rev"].AsDoubleIn(0, L::kMaxCountsPerRev);
    if (m["link_noise_std"].present()) mm.link_noise_std = m["link_noise_std"].AsDoubleIn(0, L::kMaxAngle);
    if (m["motor_noise_std"].present()) mm.motor_noise_std = m["motor_noise_std"].AsDoubleIn(0, L::kMaxAngle);
    if (m["seed"].present()) {
      const long seed = m["seed"].AsInteger();
      if (seed < 0) m["seed"].Fail("must be non-negative");
      mm.noise_seed = static_cast<std::uint64_t>(seed);
    }
  }
  if (root["torque_limit"].present()) {
    o->torque_limit = root["torque_limit"].AsPositiveVector(n);
    Bounded(root["torque_limit"], n, 0, L::kMaxTorque);
  }
}

void ReadTolerances(const YamlField& f, SimulationOptions* o) {
  f.CheckKeys({"rtol", "atol", "max_steps", "stability_limit_detection"});
  if (f["stability_limit_detection"].present())
    o->stability_limit_detection = f["stability_limit_detection"].AsBool();
  if (f["rtol"].present()) o->rtol = f["rtol"].AsDoubleIn(L::kMinRtol, L::kMaxRtol);
  if (const YamlField a = f["atol"]; a.present()) {
    if (a.node().IsSequence()) {
      if (a.node().size() > 10000) a.Fail("too many entries");
      o->atol = Bounded(a, a.node().size(), L::kMinAtol, L::kMaxAtol);
    } else {
      o->atol = {a.AsDoubleIn(L::kMinAtol, L::kMaxAtol)};
    }
  }
  if (f["max_steps"].present()) {
    o->max_steps = f["max_steps"].AsInteger();
    if (o->max_steps < 1 || o->max_steps > L::kMaxStepsPerInterval)
      f["max_steps"].Fail("must be in [1, " + std::to_string(L::kMaxStepsPerInterval) + "]");
  }
}

// stop_when: {max_abs_u, max_abs_error, max_wall_seconds} (StopWhen), each positive and finite.
void ReadStopWhen(const YamlField& f, StopWhen* w) {
  f.CheckKeys({"max_abs_u", "max_abs_error", "max_wall_seconds"});
  const std::pair<const char*, double*> keys[] = {
      {"max_abs_u", &w->max_abs_u}, {"max_abs_error", &w->max_abs_error}, {"max_wall_seconds", &w->max_wall_seconds}};
  for (const auto& [key, value] : keys) {
    const YamlField v = f[key];
    if (!v.present()) continue;
    *value = v.AsPositive();
    if (!std::isfinite(*value)) v.Fail("must be finite");
  }
}

Scenario Parse(const YamlField& root, const std::string& text) {
  if (!root.node().IsMap()) root.Fail("expected a mapping at the top level");
  root.CheckKeys({"name", "description", "robot", "controller", "trajectory", "duration", "t0", "mode", "sample_rate",
                  "controller_discretisation", "inter_sample_method", "measurement", "torque_limit", "initial_state",
                  "tolerances", "plant", "outputs", "stop_when", "accuracy"});
  Scenario s;
  s.file = root.file();
  s.source_text = text;
  // The name reaches plot titles, summary.md and meta.json: one line of text.
  s.name = root["name"].present() ? root["name"].AsLabel() : std::filesystem::path(s.file).stem().string();
  if (root["description"].present()) s.description = root["description"].AsLabel(4000, /*multiline=*/true);

  s.robot = &ReadScenarioRobot(root);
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
  if (root["t0"].present()) o.t0 = root["t0"].AsDoubleIn(-L::kMaxDuration, L::kMaxDuration);
  const YamlField duration = root.Require("duration");
  const double length = duration.AsDoubleIn(-L::kMaxDuration, L::kMaxDuration);
  if (!(length > 0)) duration.Fail("must be positive (a run that simulates nothing is an error)");
  o.t_final = o.t0 + length;
  if (!(o.t_final > o.t0)) duration.Fail("is lost in rounding next to t0 (the run would simulate nothing)");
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
  if (root["stop_when"].present()) ReadStopWhen(root["stop_when"], &o.stop_when);
  const int states = 4 * s.robot->dof + ((o.mode == SimulationMode::kContinuous ||
                                          o.discretisation == ControllerDiscretisation::kExact)
                                             ? s.controller->num_states()
                                             : 0);
  if (o.atol.size() != 1 && static_cast<int>(o.atol.size()) != states)
    root["tolerances"]["atol"].Fail("expected one value or " + std::to_string(states) +
                                    " (one per integrated state: plant, then controller)");

  if (const YamlField out = root["outputs"]; out.present()) {
    out.CheckKeys({"log_rate", "steady_state_window", "plots", "max_log_bytes"});
    if (out["log_rate"].present()) {
      const double rate = out["log_rate"].AsDoubleIn(0, L::kMaxLogRate);
      if (!(rate > 0)) out["log_rate"].Fail("must be positive");
      o.output_interval = 1.0 / rate;
    }
    if (out["steady_state_window"].present())
      s.steady_state_window = out["steady_state_window"].AsDoubleIn(0, L::kMaxDuration);
    if (out["plots"].present()) s.plots = out["plots"].AsBool();
    if (out["max_log_bytes"].present())
      s.max_log_bytes = out["max_log_bytes"].AsDoubleIn(L::kMinLogBytesCap, L::kMaxLogBytesCap);
  }
  if (root["accuracy"].present()) {
    s.accuracy = ReadAccuracyOptions(root["accuracy"], o.t0, o.t_final);
    o.output_at_steps = s.accuracy.output_at_steps;
  }
  CheckRunSize(root, s);
  CheckFirstEvaluation(root, s);
  return s;
}

}  // namespace

const RobotModel& ReadScenarioRobot(const YamlField& root) {
  const YamlField robot = root.Require("robot");
  try {
    return FindRobot(robot.AsString());
  } catch (const std::invalid_argument& e) {
    robot.Fail(e.what());
  }
}

Scenario ParseScenario(const std::string& text, const std::string& file) {
  const YAML::Node root = LoadYamlStrict(text, file);
  return Parse(YamlField::Root(root, file), text);
}

Scenario ParseScenarioNode(const YAML::Node& root, const std::string& file, const std::string& text) {
  return Parse(YamlField::Root(root, file), text);
}

Scenario LoadScenario(const std::string& path) {
  std::string text;
  const YAML::Node root = LoadYamlFileStrict(path, &text);
  return Parse(YamlField::Root(root, path), text);
}

}  // namespace rlfj
