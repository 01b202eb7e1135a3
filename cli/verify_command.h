#ifndef RLFJ_CLI_VERIFY_COMMAND_H_
#define RLFJ_CLI_VERIFY_COMMAND_H_

#include <CLI/CLI.hpp>
#include <functional>

namespace rlfj::cli {

// Adds `verify model|controller|gains ...` to `app`; the returned action runs
// the chosen check, prints its table and gives the exit code (1 when a check
// fails), or returns -1 when `verify` was not invoked.
std::function<int()> AddVerifyCommand(CLI::App& app);

}  // namespace rlfj::cli

#endif  // RLFJ_CLI_VERIFY_COMMAND_H_
