// rlfj-codegen: `rlfj codegen` alone, built without any generated code.
#include <CLI/CLI.hpp>

#include "cli/codegen_command.h"
#include "cli/run_guarded.h"

int main(int argc, char** argv) {
  CLI::App app{"rlfj-codegen: derive a robot's model and emit C++ (the codegen subcommand of rlfj)"};
  app.require_subcommand(1);
  auto codegen = rlfj::cli::AddCodegenCommand(app);
  CLI11_PARSE(app, argc, argv);
  return rlfj::cli::RunGuarded(codegen);
}
