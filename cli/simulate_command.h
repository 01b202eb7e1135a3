#ifndef RLFJ_CLI_SIMULATE_COMMAND_H_
#define RLFJ_CLI_SIMULATE_COMMAND_H_

#include <CLI/CLI.hpp>
#include <functional>

namespace rlfj::cli {

// Adds `simulate SCENARIO -o RUN_DIR [--force] [--no-plots]` and
// `report RUN_DIR... [--no-plots]` to `app`. The returned action runs the one
// that was selected and gives the exit code (1 when the simulation failed;
// the partial run folder stays readable), or -1 when neither was.
std::function<int()> AddSimulateCommand(CLI::App& app);

}  // namespace rlfj::cli

#endif  // RLFJ_CLI_SIMULATE_COMMAND_H_
