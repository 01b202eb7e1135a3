#include "core/checked_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <utility>

namespace rlfj {
namespace {

// Bytes left before an injected write fault; negative when none is armed.
std::atomic<long long> fault_budget{-1};
std::atomic<int> fault_errno{ENOSPC};

// write(2) as the tests may see it: a short write at the fault boundary, then
// the injected error.
ssize_t FaultableWrite(int fd, const char* data, size_t size) {
  long long budget = fault_budget.load();
  if (budget >= 0) {
    if (budget == 0) {
      errno = fault_errno.load();
      return -1;
    }
    size = std::min<size_t>(size, static_cast<size_t>(budget));
    fault_budget.store(budget - static_cast<long long>(size));
  }
  return ::write(fd, data, size);
}

}  // namespace

WriteError::WriteError(const std::string& what, const std::string& path, int error_number)
    : std::runtime_error(what + " " + path + ": " + std::strerror(error_number)), path_(path), errno_(error_number) {}

CheckedFile::CheckedFile(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw WriteError("cannot create", path_, errno);
}

CheckedFile::~CheckedFile() {
  if (fd_ >= 0) ::close(fd_);
}

CheckedFile::CheckedFile(CheckedFile&& other) noexcept
    : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)) {}

void CheckedFile::Write(std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = FaultableWrite(fd_, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw WriteError("cannot write", path_, errno);
    }
    data.remove_prefix(static_cast<size_t>(n));
  }
}

void CheckedFile::Sync() {
  if (::fsync(fd_) != 0) throw WriteError("cannot fsync", path_, errno);
}

void CheckedFile::Close() {
  Sync();
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) throw WriteError("cannot close", path_, errno);
}

void WriteFileChecked(const std::string& path, std::string_view content) {
  CheckedFile f(path);
  f.Write(content);
  f.Close();
}

void SyncFolder(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw WriteError("cannot open", path, errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw WriteError("cannot fsync", path, err);
}

void InjectWriteFaultForTesting(long long bytes, int error_number) {
  fault_errno.store(error_number);
  fault_budget.store(bytes < 0 ? -1 : bytes);
}

}  // namespace rlfj
