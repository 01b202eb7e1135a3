#ifndef RLFJ_CLI_CODEGEN_COMMAND_H_
#define RLFJ_CLI_CODEGEN_COMMAND_H_

#include <CLI/CLI.hpp>
#include <functional>

namespace rlfj::cli {

// Adds `codegen DESCRIPTION [-o DIR] [--force]` to `app`; the returned action
// runs it and gives the exit code. Shared by `rlfj` and the bootstrap tool
// `rlfj-codegen`, which needs no generated code to build (so that a robot
// whose generated code does not compile can still be regenerated).
std::function<int()> AddCodegenCommand(CLI::App& app);

}  // namespace rlfj::cli

#endif  // RLFJ_CLI_CODEGEN_COMMAND_H_
