#include "cli/eval_command.h"

#include <fstream>
#include <iostream>
#include <memory>
#include <set>

#include "core/input_error.h"
#include "runtime/psfb_gains.h"

namespace rlfj::cli {
namespace {

using Json = nlohmann::json;
using OJson = nlohmann::ordered_json;

std::vector<double> Numbers(const Json& v, const std::string& file, const std::string& key, size_t size) {
  std::vector<double> out;
  if (v.is_number()) out.assign(size ? size : 1, v.get<double>());
  else if (v.is_array())
    for (const auto& x : v) {
      if (!x.is_number()) throw InputError(file, 0, key, "expected numbers");
      out.push_back(x.get<double>());
    }
  else
    throw InputError(file, 0, key, "expected a number or a list of numbers");
  if (size && out.size() != size)
    throw InputError(file, 0, key, "expected " + std::to_string(size) + " values, got " + std::to_string(out.size()));
  return out;
}

OJson Block(const std::vector<double>& v, const BlockInfo& b) {
  if (b.size() == 1) return v[b.offset];
  OJson rows = OJson::array();
  for (int r = 0; r < b.rows; ++r) {
    OJson row = OJson::array();
    for (int c = 0; c < b.cols; ++c) row.push_back(v[b.offset + r * b.cols + c]);
    rows.push_back(b.cols == 1 ? row[0] : row);
  }
  return rows;
}

}  // namespace

OJson EvaluateAt(const RobotModel& robot, const Json& point, const std::vector<std::string>& names,
                 const std::string& file, const std::string& kind) {
  const GeneratedControllerInfo* found = nullptr;
  try {
    found = &robot.Controller(kind);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, "", e.what());
  }
  const GeneratedControllerInfo& info = *found;
  // Output feedback never reads q_m; it may be left out.
  const bool needs_q_m = kind != "ofb";
  if (!point.is_object()) throw InputError(file, 0, "", "expected a JSON object");
  const size_t n = robot.dof;
  static const std::set<std::string> kKeys = {"t", "q", "q_m", "qd_jet", "gains", "state"};
  for (const auto& [k, v] : point.items())
    if (!kKeys.count(k)) throw InputError(file, 0, k, "unknown key (known: t, q, q_m, qd_jet, gains, state)");
  for (const char* k : {"q", "q_m", "qd_jet", "gains"})
    if (!point.contains(k) && (needs_q_m || std::string(k) != "q_m"))
      throw InputError(file, 0, k, "missing required key");
  const std::vector<double> q = Numbers(point["q"], file, "q", n),
                            q_m = point.contains("q_m") ? Numbers(point["q_m"], file, "q_m", n)
                                                        : std::vector<double>(n, 0.0);
  if (!point["qd_jet"].is_array() || point["qd_jet"].size() != 5)
    throw InputError(file, 0, "qd_jet", "expected five rows: q_d and its first four time derivatives");
  std::vector<double> jet;
  for (int k = 0; k < 5; ++k) {
    const auto row = Numbers(point["qd_jet"][k], file, "qd_jet[" + std::to_string(k) + "]", n);
    jet.insert(jet.end(), row.begin(), row.end());
  }
  PsfbGainMap gains;
  if (!point["gains"].is_object()) throw InputError(file, 0, "gains", "expected an object of gain blocks");
  for (const auto& [k, v] : point["gains"].items()) gains[k] = Numbers(v, file, "gains." + k, 0);
  std::vector<double> packed;
  try {
    packed = PackGains(robot, kind, gains);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, "gains", e.what());
  }
  std::vector<double> x(info.num_states);
  info.f.initial_state(jet.data(), q.data(), q_m.data(), packed.data(), x.data());
  if (point.contains("state")) {
    if (!point["state"].is_object()) throw InputError(file, 0, "state", "expected an object of state blocks");
    for (const auto& [k, v] : point["state"].items()) {
      const BlockInfo* b = nullptr;
      for (const auto& s : info.state_blocks)
        if (s.name == k) b = &s;
      if (!b) throw InputError(file, 0, "state." + k, "unknown state block");
      const auto vals = Numbers(v, file, "state." + k, b->size());
      std::copy(vals.begin(), vals.end(), x.begin() + b->offset);
    }
  }
  std::vector<double> inter(info.num_intermediates), u(n), x_dot(info.num_states);
  const int status = info.f.intermediates(jet.data(), q.data(), q_m.data(), x.data(), packed.data(), inter.data());
  OJson out;
  out["robot"] = robot.name;
  out["controller"] = kind;
  if (point.contains("t")) out["t"] = point["t"];
  if (status != 0) {
    out["status"] = "error: tanh-filter output y_" + std::to_string(status) + " has left (-1, 1)";
    return out;
  }
  info.f.derivative(jet.data(), q.data(), q_m.data(), x.data(), packed.data(), u.data(), x_dot.data());
  out["status"] = "ok";
  const std::set<std::string> wanted(names.begin(), names.end());
  std::set<std::string> known;
  auto want = [&](const std::string& name) {
    known.insert(name);
    return wanted.empty() || wanted.count(name);
  };
  for (const auto& b : info.intermediate_blocks)
    if (want(b.name)) out["intermediates"][b.name] = Block(inter, b);
  if (want("x_dot"))
    for (const auto& b : info.state_blocks) out["x_dot"][b.name] = Block(x_dot, b);
  if (want("state"))
    for (const auto& b : info.state_blocks) out["state"][b.name] = Block(x, b);
  for (const auto& w : wanted)
    if (!known.count(w)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError(file, 0, "--name", "no output '" + w + "' (known: " + list + ")");
    }
  return out;
}

std::function<int()> AddEvalCommand(CLI::App& app) {
  struct Options {
    std::string robot, point;
    std::vector<std::string> names;
    std::string kind = "psfb";
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("eval", "evaluate a generated controller's named intermediates at a point (JSON)");
  cmd->add_option("robot", o->robot, "generated robot name")->required();
  cmd->add_option("point", o->point, "JSON file with q, q_m, qd_jet, gains[, state, t]; - for stdin")->required();
  cmd->add_option("--controller", o->kind, "generated controller: psfb (default) or ofb (q_m may be omitted)")
      ->check(CLI::IsMember({"psfb", "ofb"}));
  cmd->add_option("--name", o->names, "output to print (repeatable; default all): q_md, Omega_1, u, x_dot, ...");
  return [o, cmd]() -> int {
    if (!*cmd) return -1;
    Json point;
    try {
      if (o->point == "-") {
        point = Json::parse(std::cin);
      } else {
        std::ifstream in(o->point);
        if (!in) throw InputError(o->point, 0, "", "cannot open file");
        point = Json::parse(in);
      }
    } catch (const Json::parse_error& e) {
      throw InputError(o->point, 0, "", std::string("malformed JSON: ") + e.what());
    }
    std::cout << EvaluateAt(FindRobot(o->robot), point, o->names, o->point, o->kind).dump(2) << "\n";
    return 0;
  };
}

}  // namespace rlfj::cli
