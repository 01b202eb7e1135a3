#ifndef RLFJ_RUNTIME_RUN_PROCESS_H_
#define RLFJ_RUNTIME_RUN_PROCESS_H_

#include <string>
#include <vector>

namespace rlfj {

struct ProcessResult {
  int exit_code = -1;  // the child's exit status; 128 + signal when it was killed
  std::string output;  // its standard output and error, interleaved
};

// Runs argv[0] (a path, or a name looked up in PATH) with `argv`, without a
// shell: posix_spawn with the argument vector as given, so no argument is
// ever interpreted as shell syntax. Throws std::runtime_error when the
// program cannot be started.
ProcessResult RunProcess(const std::vector<std::string>& argv);

// Runs every command of `commands` with at most `jobs` of them at a time;
// results in the order of `commands`.
std::vector<ProcessResult> RunProcesses(const std::vector<std::vector<std::string>>& commands, int jobs);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_RUN_PROCESS_H_
