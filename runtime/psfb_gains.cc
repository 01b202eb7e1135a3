#include "runtime/psfb_gains.h"

#include <set>
#include <stdexcept>

#include "core/block_names.h"

namespace rlfj {
namespace {

bool IsInitialEstimate(const std::string& name) { return name.size() > 1 && name.back() == '0'; }

}  // namespace

std::vector<double> PackGains(const RobotModel& robot, std::string_view kind, const PsfbGainMap& gains) {
  const GeneratedControllerInfo& info = robot.Controller(kind);
  std::vector<double> packed(info.num_gains, 0.0);
  std::set<std::string> known;
  for (const BlockInfo& b : info.gain_blocks) {
    known.insert(b.name);
    auto it = gains.find(b.name);
    std::vector<double> v;
    if (it != gains.end()) {
      v = it->second;
    } else if (b.name == block::J_bar) {
      v = {robot.J_bar};
    } else if (b.name == block::K_m_bar) {
      v = {robot.K_m_bar};
    } else if (b.name == block::J) {
      v = robot.J;
    } else if (b.name == block::B) {
      v = robot.B;
    } else if (b.name == block::K_m) {
      v = robot.K_m;
    } else if (b.name == block::k_o) {
      v = robot.K_m;  // the paper's observer gain, (86), (88)
    } else if (IsInitialEstimate(b.name)) {
      v = {0.0};
    } else {
      throw std::invalid_argument("gain '" + b.name + "' is missing (" + std::to_string(b.size()) + " value" +
                                  (b.size() > 1 ? "s" : "") + ")");
    }
    const size_t given = v.size();
    if (given == 1) v.assign(b.size(), v[0]);
    if (static_cast<int>(v.size()) != b.size())
      throw std::invalid_argument("gain '" + b.name + "' needs " + std::to_string(b.size()) + " values, got " +
                                  std::to_string(given));
    for (int k = 0; k < b.size(); ++k) {
      if (!IsInitialEstimate(b.name) && !(v[k] >= 0))
        throw std::invalid_argument("gain '" + b.name + "' entry " + std::to_string(k) + " must be >= 0");
      packed[b.offset + k] = v[k];
    }
  }
  for (const auto& [name, v] : gains)
    if (!known.count(name)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument("unknown gain '" + name + "' (known: " + list + ")");
    }
  return packed;
}

PsfbTruth TruePsfbParameters(const RobotModel& robot) {
  const int n = robot.dof, p = robot.num_base_params;
  std::vector<double> theta_b(p);
  robot.f.base_parameters(robot.theta_true.data(), theta_b.data());
  PsfbTruth t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < p; ++j) t.Phi_v.push_back(theta_b[j] / robot.K_m[i]);
  for (int i = 0; i < n; ++i) {
    t.theta_L.insert(t.theta_L.end(), {robot.J[i], robot.B[i], robot.K_m[i]});
    t.theta_f.insert(t.theta_f.end(), {robot.B[i] / robot.J[i], robot.K_m[i] / robot.J[i], 1.0 / robot.J[i]});
  }
  return t;
}

std::vector<double> EmkGains(const RobotModel& robot, std::vector<double> packed) {
  const GeneratedControllerInfo& info = robot.Controller("psfb");
  const PsfbTruth truth = TruePsfbParameters(robot);
  auto set = [&](const char* name, const std::vector<double>* values) {
    const BlockInfo& b = GeneratedControllerInfo::Find(info.gain_blocks, name);
    for (int k = 0; k < b.size(); ++k) packed[b.offset + k] = values ? (*values)[k] : 0.0;
  };
  set(block::Gamma, nullptr);
  set(block::Gamma_L, nullptr);
  set(block::Gamma_f, nullptr);
  set(block::Phi_v_hat0, &truth.Phi_v);
  set(block::theta_L_hat0, &truth.theta_L);
  set(block::theta_f_hat0, &truth.theta_f);
  return packed;
}

}  // namespace rlfj
