#ifndef RLFJ_CLI_EXPORT_COMMAND_H_
#define RLFJ_CLI_EXPORT_COMMAND_H_

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>

namespace rlfj::cli {

// Adds `export controller ROBOT [--controller psfb|emk|ofb] -o DIR
// [--scenario S.yaml] [--force]`: a dependency-free C/C++17 controller for a
// real-time loop (deploy/controller_export.h, docs/deployment.md).
std::function<int()> AddExportCommand(CLI::App& app);

// The export's files (also used by tests). With a scenario, its robot and
// controller must match (InputError naming the file, line and key otherwise),
// its gains are compiled in exactly as the simulator packs them and its
// trajectory becomes the scenario trajectory; without one, the gains are the
// description's defaults (deploy::DescriptionGains). `controller` may be
// empty when a scenario names it.
std::map<std::string, std::string> RenderExport(const std::string& robot, const std::string& controller,
                                                const std::string& scenario_path);

}  // namespace rlfj::cli

#endif  // RLFJ_CLI_EXPORT_COMMAND_H_
