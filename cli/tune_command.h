#ifndef RLFJ_CLI_TUNE_COMMAND_H_
#define RLFJ_CLI_TUNE_COMMAND_H_

#include <CLI/CLI.hpp>
#include <functional>

namespace rlfj::cli {

// Adds `tune SCENARIO -o OUT.yaml [--rate HZ] [--scheme euler|exact|backward]
// [--max-factor F] [--force]`: runs TuneGains (verify/gain_tuning.h) from the
// scenario's PSFB gains and writes the scenario again with the tuned gains and
// a header that records the command, the objective, the constraints and the
// result.
std::function<int()> AddTuneCommand(CLI::App& app);

}  // namespace rlfj::cli

#endif  // RLFJ_CLI_TUNE_COMMAND_H_
