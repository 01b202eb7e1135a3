#ifndef RLFJ_CORE_CHECKED_FILE_H_
#define RLFJ_CORE_CHECKED_FILE_H_

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rlfj {

// A failed write, flush, fsync, close or rename of an output: names the path
// and the system's reason (strerror, e.g. "No space left on device"). Kept
// apart from other runtime errors so that a run stops on it instead of
// recording it as a simulation failure.
class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& what, const std::string& path, int error_number);
  const std::string& path() const { return path_; }
  int error_number() const { return errno_; }

 private:
  std::string path_;
  int errno_;
};

// A file written through a POSIX descriptor where every write, fsync and
// close is checked and throws WriteError. Nothing is buffered here (callers
// that stream small pieces buffer themselves), so a failure is seen at the
// write that caused it, not at some later flush.
class CheckedFile {
 public:
  // Creates (truncates) `path`; throws WriteError.
  explicit CheckedFile(std::string path);
  ~CheckedFile();  // closes without checking when Close() was not called
  CheckedFile(CheckedFile&& other) noexcept;
  CheckedFile& operator=(CheckedFile&&) = delete;
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;

  void Write(std::string_view data);
  // fsync: the data is on the device when it returns.
  void Sync();
  // Sync() and a checked close.
  void Close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// Creates `path` holding `content`, fsync'ed and closed, every step checked.
void WriteFileChecked(const std::string& path, std::string_view content);

// fsync of a folder (makes the names in it durable: a rename or a new file).
void SyncFolder(const std::string& path);

// Fault injection for tests: after `bytes` more bytes have been written by
// any CheckedFile, every further write fails with `error_number` (ENOSPC by
// default), as on a full disk. A negative `bytes` removes the fault.
void InjectWriteFaultForTesting(long long bytes, int error_number = 28 /* ENOSPC */);

}  // namespace rlfj

#endif  // RLFJ_CORE_CHECKED_FILE_H_
