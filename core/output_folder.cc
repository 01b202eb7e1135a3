#include "core/output_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace rlfj {
namespace {

namespace fs = std::filesystem;

struct Names {
  fs::path target, parent, lock, staging, trash;
};

Names NamesOf(const std::string& target) {
  fs::path t = fs::path(target).lexically_normal();
  if (t.filename().empty()) t = t.parent_path();  // "runs/x/"
  const std::string name = t.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw std::runtime_error("'" + target + "' cannot be an output: name a file or folder");
  Names n;
  n.target = t;
  n.parent = t.has_parent_path() ? t.parent_path() : fs::path(".");
  n.lock = n.parent / ("." + name + ".rlfj-lock");
  n.staging = n.parent / ("." + name + ".rlfj-new");
  n.trash = n.parent / ("." + name + ".rlfj-old");
  return n;
}

void Note(const std::string& message) { std::fprintf(stderr, "rlfj: note: %s\n", message.c_str()); }

// Removes the lock file while still holding the lock (see AcquireLock), then releases it.
void ReleaseLock(const std::string& lock, int fd) {
  ::unlink(lock.c_str());
  ::close(fd);
}

void CreateParent(const fs::path& parent) {
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw WriteError("cannot create folder", parent.string(), ec.value());
}

// An exclusive flock on the lock file, held until ReleaseLock (or the
// process dies). The holder's pid is written into it for the message a
// second writer gets. The holder removes the file when it is done, so a
// writer that locked a file which was removed meanwhile (its inode is no
// longer the one at the path) tries again with a new one.
int AcquireLock(const Names& n) {
  const std::string lock = n.lock.string();
  for (;;) {
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw WriteError("cannot create lock file", lock, errno);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      char pid[32] = {};
      const ssize_t got = ::pread(fd, pid, sizeof pid - 1, 0);
      ::close(fd);
      if (err != EWOULDBLOCK) throw WriteError("cannot lock", lock, err);
      std::string holder = got > 0 ? std::string(pid, static_cast<size_t>(got)) : std::string();
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      throw std::runtime_error(n.target.string() + " is being written by another rlfj process" +
                               (holder.empty() ? std::string() : " (pid " + holder + ")") +
                               "; wait for it to finish or write elsewhere");
    }
    struct stat locked {}, at_path {};
    if (::fstat(fd, &locked) != 0 || ::stat(lock.c_str(), &at_path) != 0 || locked.st_ino != at_path.st_ino ||
        locked.st_dev != at_path.st_dev) {
      ::close(fd);  // removed by the writer before us after we opened it
      continue;
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      const int err = errno;
      ReleaseLock(lock, fd);
      throw WriteError("cannot write", lock, err);
    }
    return fd;
  }
}

void Rename(const fs::path& from, const fs::path& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) throw WriteError("cannot rename " + from.string() + " to", to.string(), errno);
}

void RemoveAll(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
  if (ec) throw WriteError("cannot remove", p.string(), ec.value());
}

// What a writer that died (kill -9, power loss) left beside the target.
void Recover(const Names& n) {
  std::error_code ec;
  if (!fs::exists(n.target, ec) && fs::exists(n.trash, ec)) {
    // Died between the two renames of the fallback swap: the previous output is whole in .rlfj-old.
    Rename(n.trash, n.target);
    Note("restored " + n.target.string() + " from " + n.trash.string() + " (an earlier writer was interrupted)");
  }
  if (fs::exists(fs::symlink_status(n.staging, ec))) {
    RemoveAll(n.staging);
    Note("removed " + n.staging.string() + ", left unfinished by an interrupted earlier writer of " +
         n.target.string());
  }
  if (fs::exists(fs::symlink_status(n.trash, ec))) {
    RemoveAll(n.trash);
    Note("removed " + n.trash.string() + ", the output an interrupted earlier writer had replaced");
  }
}

void SyncFile(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw WriteError("cannot open", p.string(), errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw WriteError("cannot fsync", p.string(), err);
}

// Every file and folder under `root` on the device, also those written by
// other programs (gnuplot's plots).
void SyncTree(const fs::path& root) {
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(root)) {
    if (e.is_symlink()) continue;
    if (e.is_directory())
      SyncFolder(e.path().string());
    else if (e.is_regular_file())
      SyncFile(e.path());
  }
  SyncFolder(root.string());
}

}  // namespace

OutputFolder::OutputFolder(const std::string& target) {
  const Names n = NamesOf(target);
  target_ = n.target.string();
  lock_ = n.lock.string();
  staging_ = n.staging.string();
  trash_ = n.trash.string();
  CreateParent(n.parent);
  lock_fd_ = AcquireLock(n);
  try {
    Recover(n);
    std::error_code ec;
    if (fs::exists(n.target, ec) && !fs::is_directory(n.target, ec))
      throw std::runtime_error(target_ + " exists and is not a folder");
    if (!fs::create_directory(n.staging, ec) || ec)
      throw WriteError("cannot create folder", staging_, ec ? ec.value() : EEXIST);
  } catch (...) {
    ReleaseLock(lock_, lock_fd_);
    throw;
  }
}

OutputFolder::~OutputFolder() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
  ReleaseLock(lock_, lock_fd_);
}

std::string OutputFolder::Path(const std::string& name) const { return (fs::path(staging_) / name).string(); }

bool OutputFolder::TargetExists() const {
  std::error_code ec;
  return fs::exists(target_, ec);
}

bool OutputFolder::TargetEmpty() const {
  std::error_code ec;
  return !TargetExists() || fs::is_empty(target_, ec);
}

void OutputFolder::WriteFile(const std::string& name, std::string_view content) {
  WriteFileChecked(Path(name), content);
}

void OutputFolder::KeepOtherEntries(const std::set<std::string>& owned) {
  if (!TargetExists()) return;
  for (const fs::directory_entry& e : fs::directory_iterator(target_)) {
    const std::string name = e.path().filename().string();
    const fs::path to = fs::path(staging_) / name;
    std::error_code ec;
    if (owned.count(name) || fs::exists(fs::symlink_status(to, ec))) continue;
    fs::copy(e.path(), to, fs::copy_options::recursive | fs::copy_options::copy_symlinks |
                               fs::copy_options::create_hard_links, ec);
    if (ec) {  // a target that is a mount point of its own: copy instead
      fs::remove_all(to, ec);
      fs::copy(e.path(), to, fs::copy_options::recursive | fs::copy_options::copy_symlinks, ec);
      if (ec) throw WriteError("cannot carry over", e.path().string(), ec.value());
    }
  }
}

void OutputFolder::Commit() {
  const fs::path target(target_), staging(staging_), trash(trash_);
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  SyncTree(staging);
  fs::path previous;  // where the previous output is after the swap
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target, ec))) {
    Rename(staging, target);
  } else if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    previous = staging;
  } else if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {
    Rename(target, trash);
    Rename(staging, target);
    previous = trash;
  } else {
    throw WriteError("cannot swap " + staging_ + " in as", target_, errno);
  }
  committed_ = true;
  SyncFolder(parent.string());
  if (!previous.empty()) {
    fs::remove_all(previous, ec);
    if (ec) Note("could not remove the previous output " + previous.string() + ": " + ec.message());
  }
}

void WriteOutputFile(const std::string& path, std::string_view content) {
  const Names n = NamesOf(path);
  CreateParent(n.parent);
  const int lock = AcquireLock(n);
  try {
    std::error_code ec;
    if (fs::exists(fs::symlink_status(n.staging, ec))) {
      RemoveAll(n.staging);
      Note("removed " + n.staging.string() + ", left unfinished by an interrupted earlier writer of " +
           n.target.string());
    }
    if (fs::is_directory(n.target, ec)) throw std::runtime_error(n.target.string() + " is a folder, not a file");
    WriteFileChecked(n.staging.string(), content);
    Rename(n.staging, n.target);
    SyncFolder(n.parent.string());
  } catch (...) {
    std::error_code ec;
    fs::remove(n.staging, ec);
    ReleaseLock(n.lock.string(), lock);
    throw;
  }
  ReleaseLock(n.lock.string(), lock);
}

}  // namespace rlfj
