#ifndef RLFJ_CLI_CODEGEN_COMMAND_H_
#define RLFJ_CLI_CODEGEN_COMMAND_H_

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace rlfj::cli {

// Runs after codegen wrote its output folder (the folder is the argument).
using AfterCodegen = std::function<void(const std::string& out_dir)>;

// Adds `codegen DESCRIPTION [-o DIR] [--force]` to `app`; the returned action
// runs it and gives the exit code. Shared by `rlfj` and the bootstrap tool
// `rlfj-codegen`, which needs no generated code to build (so that a robot
// whose generated code does not compile can still be regenerated). With
// `after` (the rlfj CLI: build the robot's loadable module) the command also
// takes --no-module, which skips it.
std::function<int()> AddCodegenCommand(CLI::App& app, AfterCodegen after = {});

}  // namespace rlfj::cli

#endif  // RLFJ_CLI_CODEGEN_COMMAND_H_
