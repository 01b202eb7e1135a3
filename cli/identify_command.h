#ifndef RLFJ_CLI_IDENTIFY_COMMAND_H_
#define RLFJ_CLI_IDENTIFY_COMMAND_H_

#include <CLI/CLI.hpp>
#include <functional>

namespace rlfj::cli {

// Adds `identify LOG --robot X [--method idim-ls|output-error] -o REPORT_DIR
// [--force] [column, filter, window, saturation and solver options]` to
// `app` (identify/: log reader, signal processing, IDIM-LS, output error,
// report). The returned action runs it, prints the parameter table and gives
// the exit code (2 for bad input: a malformed log, options that do not fit
// it, or parameters the log does not identify), or returns -1 when `identify`
// was not invoked.
std::function<int()> AddIdentifyCommand(CLI::App& app);

}  // namespace rlfj::cli

#endif  // RLFJ_CLI_IDENTIFY_COMMAND_H_
