#include "runtime/run_process.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace rlfj {
namespace {

// A started child whose output goes to an unlinked temporary file (a pipe
// would need a reader per child to keep parallel children from blocking).
struct Child {
  pid_t pid = -1;
  int out_fd = -1;
};

Child Start(const std::vector<std::string>& argv) {
  if (argv.empty()) throw std::runtime_error("RunProcess: empty command");
  char tmpl[] = "/tmp/rlfj_process_XXXXXX";
  const int fd = ::mkstemp(tmpl);
  if (fd < 0) throw std::runtime_error(std::string("RunProcess: mkstemp: ") + std::strerror(errno));
  ::unlink(tmpl);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  const bool has_slash = argv[0].find('/') != std::string::npos;
  const int rc = has_slash ? posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ)
                           : posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    ::close(fd);
    throw std::runtime_error("cannot run '" + argv[0] + "': " + std::strerror(rc));
  }
  return {pid, fd};
}

ProcessResult Collect(const Child& c, int status) {
  ProcessResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  ::lseek(c.out_fd, 0, SEEK_SET);
  char buf[4096];
  for (ssize_t n; (n = ::read(c.out_fd, buf, sizeof buf)) > 0;) r.output.append(buf, static_cast<size_t>(n));
  ::close(c.out_fd);
  return r;
}

int Wait(pid_t pid, int options) {
  int status = 0;
  pid_t got;
  while ((got = ::waitpid(pid, &status, options)) < 0 && errno == EINTR) {
  }
  return got == pid ? status : -1;
}

}  // namespace

ProcessResult RunProcess(const std::vector<std::string>& argv) {
  const Child c = Start(argv);
  return Collect(c, Wait(c.pid, 0));
}

std::vector<ProcessResult> RunProcesses(const std::vector<std::vector<std::string>>& commands, int jobs) {
  std::vector<ProcessResult> results(commands.size());
  const size_t width = static_cast<size_t>(jobs < 1 ? 1 : jobs);
  std::vector<std::pair<size_t, Child>> running;
  size_t next = 0;
  try {
    while (next < commands.size() || !running.empty()) {
      while (next < commands.size() && running.size() < width) {
        running.emplace_back(next, Start(commands[next]));
        ++next;
      }
      // Poll (not waitpid(-1), which would reap children that are not ours).
      bool reaped = false;
      for (size_t k = 0; k < running.size(); ++k) {
        const int status = Wait(running[k].second.pid, WNOHANG);
        if (status < 0) continue;
        results[running[k].first] = Collect(running[k].second, status);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
        reaped = true;
        break;
      }
      if (!reaped) ::usleep(5000);
    }
  } catch (...) {
    for (const auto& [i, c] : running) Collect(c, Wait(c.pid, 0));
    throw;
  }
  return results;
}

}  // namespace rlfj
