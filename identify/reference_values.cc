#include "identify/reference_values.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/input_error.h"
#include "identify/identification.h"

namespace rlfj::identify {

ReferenceValues DescriptionReference(const RobotModel& robot) {
  return {"robot description (robots/" + robot.name + ".yaml)", DescriptionParameters(robot)};
}

std::optional<ReferenceValues> RunFolderReference(const RobotModel& robot, const std::string& log_path) {
  const std::filesystem::path meta_path = std::filesystem::path(log_path).parent_path() / "meta.json";
  std::ifstream in(meta_path);
  if (!in) return std::nullopt;
  const std::string file = meta_path.string();
  const nlohmann::json meta = nlohmann::json::parse(in, nullptr, false);
  if (meta.is_discarded() || !meta.is_object()) throw InputError(file, 0, "", "not a JSON object");
  const std::string robot_name = meta.value("/robot/name"_json_pointer, std::string());
  if (robot_name != robot.name)
    throw InputError(file, 0, "robot.name",
                     "the run was made with robot '" + robot_name + "', not '" + robot.name + "'");
  if (!meta.contains("plant") || !meta["plant"].is_object()) throw InputError(file, 0, "plant", "missing");
  const nlohmann::json& plant = meta["plant"];
  PlantParameters p;
  for (const std::string& name : robot.param_names) {
    if (!plant.contains("theta") || !plant["theta"].contains(name) || !plant["theta"][name].is_number())
      throw InputError(file, 0, "plant.theta." + name, "missing or not a number");
    p.theta.push_back(plant["theta"][name].get<double>());
  }
  for (const char* key : {"J", "B", "K_m"}) {
    const nlohmann::json& v = plant.contains(key) ? plant[key] : nlohmann::json();
    if (!v.is_array() || static_cast<int>(v.size()) != robot.dof)
      throw InputError(file, 0, std::string("plant.") + key, "expected " + std::to_string(robot.dof) + " numbers");
    for (const auto& e : v) {
      if (!e.is_number()) throw InputError(file, 0, std::string("plant.") + key, "expected numbers");
      (key[0] == 'J' ? p.J : key[0] == 'B' ? p.B : p.K_m).push_back(e.get<double>());
    }
  }
  const int n = robot.dof, p_b = robot.num_base_params;
  ReferenceValues r;
  r.source = "plant of the simulation (" + file + ")";
  r.x.resize(p_b + 3 * n);
  robot.f.base_parameters(p.theta.data(), r.x.data());
  for (int i = 0; i < n; ++i) {
    r.x[p_b + i] = p.J[static_cast<size_t>(i)];
    r.x[p_b + n + i] = p.B[static_cast<size_t>(i)];
    r.x[p_b + 2 * n + i] = p.K_m[static_cast<size_t>(i)];
  }
  return r;
}

}  // namespace rlfj::identify
