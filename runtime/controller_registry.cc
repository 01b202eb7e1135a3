#include "runtime/controller_registry.h"

#include <map>
#include <mutex>

#include "core/block_names.h"
#include "core/input_error.h"
#include "runtime/generated_controller.h"
#include "runtime/psfb_gains.h"
#include "runtime/rigid_pd.h"

namespace rlfj {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, ControllerFactory> factories;
};

Registry& TheRegistry() {
  static Registry* registry = [] {
    auto* r = new Registry;
    r->factories["rigid_pd"] = MakeRigidPd;
    r->factories["psfb"] = MakePsfb;
    r->factories["emk"] = MakeEmk;
    r->factories["ofb"] = MakeOfb;
    return r;
  }();
  return *registry;
}

}  // namespace

void RegisterController(const std::string& name, ControllerFactory factory) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.factories[name] = std::move(factory);
}

std::vector<std::string> ControllerNames() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, f] : r.factories) names.push_back(name);
  return names;
}

std::unique_ptr<Controller> MakeController(const std::string& name, const RobotModel& robot,
                                           const YamlField& gains) {
  ControllerFactory factory;
  {
    Registry& r = TheRegistry();
    std::lock_guard<std::mutex> lock(r.mutex);
    if (const auto it = r.factories.find(name); it != r.factories.end()) factory = it->second;
  }
  if (!factory) {
    std::string known;
    for (const auto& n : ControllerNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError(gains.file(), gains.line(), "controller.name",
                     "unknown controller '" + name + "' (known: " + known + ")");
  }
  return factory(robot, gains);
}

std::unique_ptr<Controller> MakeRigidPd(const RobotModel& robot, const YamlField& gains) {
  gains.CheckKeys({"K_p", "K_d", "tau", "feedforward"});
  const size_t n = static_cast<size_t>(robot.dof);
  RigidPdGains g;
  g.K_p = gains.Require("K_p").AsPositiveVector(n);
  g.K_d = gains.Require("K_d").AsPositiveVector(n);
  g.tau = gains["tau"].present() ? gains["tau"].AsPositiveVector(n) : std::vector<double>(n, 0.002);
  if (gains["feedforward"].present()) {
    static const std::map<std::string, RigidPdFeedforward> kModes = {{"none", RigidPdFeedforward::kNone},
                                                                    {"gravity", RigidPdFeedforward::kGravity},
                                                                    {"rigid", RigidPdFeedforward::kRigid},
                                                                    {"flexible", RigidPdFeedforward::kFlexible}};
    g.feedforward = kModes.at(gains["feedforward"].AsChoice({"none", "gravity", "rigid", "flexible"}));
  }
  return std::make_unique<RigidPdController>(robot, std::move(g));
}

PsfbGainMap ReadGainBlocks(const YamlField& gains, const RobotModel* robot) {
  const PsfbTruth nominal = robot ? TruePsfbParameters(*robot) : PsfbTruth{};
  const std::map<std::string, const std::vector<double>*> estimates = {
      {block::Phi_v_hat0, &nominal.Phi_v}, {block::theta_L_hat0, &nominal.theta_L},
      {block::theta_f_hat0, &nominal.theta_f}};
  PsfbGainMap map;
  for (const std::string& key : gains.Keys()) {
    const YamlField v = gains[key];
    if (robot && estimates.count(key) && v.node().IsScalar() && v.node().Scalar() == "nominal") {
      map[key] = *estimates.at(key);
      continue;
    }
    // Through YamlField's number rules (finite, bounded, decimal), like every
    // other number of a scenario.
    map[key] = v.node().IsSequence() ? v.AsVector(v.node().size()) : std::vector<double>{v.AsDouble()};
  }
  return map;
}

std::vector<double> PackedGains(const RobotModel& robot, const char* kind, const YamlField& gains,
                                PsfbGainMap* blocks) {
  try {
    robot.Controller(kind);
  } catch (const std::invalid_argument& e) {
    gains.Fail(e.what());
  }
  PsfbGainMap map = ReadGainBlocks(gains, &robot);
  try {
    std::vector<double> packed = PackGains(robot, kind, map);
    if (blocks) *blocks = std::move(map);
    return packed;
  } catch (const std::invalid_argument& e) {
    gains.Fail(e.what());
  }
}

std::unique_ptr<Controller> MakePsfb(const RobotModel& robot, const YamlField& gains) {
  return std::make_unique<GeneratedController>(robot, "psfb", PackedGains(robot, "psfb", gains));
}

std::unique_ptr<Controller> MakeEmk(const RobotModel& robot, const YamlField& gains) {
  return std::make_unique<GeneratedController>(robot, "psfb", EmkGains(robot, PackedGains(robot, "psfb", gains)),
                                               "emk");
}

std::unique_ptr<Controller> MakeOfb(const RobotModel& robot, const YamlField& gains) {
  return std::make_unique<GeneratedController>(robot, "ofb", PackedGains(robot, "ofb", gains));
}

}  // namespace rlfj
