#ifndef RLFJ_CORE_OUTPUT_FOLDER_H_
#define RLFJ_CORE_OUTPUT_FOLDER_H_

#include <set>
#include <string>
#include <string_view>

#include "core/checked_file.h"

namespace rlfj {

// The one way rlfj writes an output folder (codegen's generated/<robot>,
// simulate's run folder, identify's report folder). For a target
// PARENT/NAME:
//   - PARENT/.NAME.rlfj-lock is flock'ed for the writer's lifetime: a second
//     writer of the same target fails at once (the kernel drops the lock when
//     a process dies, also on kill -9); the writer removes the file when done;
//   - the new folder is built in PARENT/.NAME.rlfj-new (same filesystem);
//   - Commit() fsyncs it and swaps it in with one atomic exchange of the two
//     names (renameat2 RENAME_EXCHANGE; where the filesystem lacks it: rename
//     target -> PARENT/.NAME.rlfj-old, new -> target), then removes the
//     previous folder.
// So the target is at every instant either the previous folder or the new
// one, each whole. A writer that dies leaves a .rlfj-new (or .rlfj-old)
// folder, which the next writer of that target removes (or, when the target
// itself is missing, restores) with a message on stderr.
class OutputFolder {
 public:
  // Locks `target`, recovers what an interrupted writer left, and creates an
  // empty new folder. Throws std::runtime_error when another process holds
  // the lock or `target` exists and is not a folder; WriteError when the
  // folders cannot be made.
  explicit OutputFolder(const std::string& target);
  // Without Commit(): removes the new folder; the target is untouched.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& target() const { return target_; }
  // The folder being built; write everything here.
  const std::string& path() const { return staging_; }
  // path()/name.
  std::string Path(const std::string& name) const;
  // Whether the target exists (a previous output), and whether it is empty.
  bool TargetExists() const;
  bool TargetEmpty() const;
  // Creates path()/name holding `content`, every write checked.
  void WriteFile(const std::string& name, std::string_view content);
  // Carries the target's entries whose names are not in `owned` (files a
  // user put into a run folder) into the new folder, as hard links.
  void KeepOtherEntries(const std::set<std::string>& owned);
  // Swaps the new folder in (see above). Throws WriteError.
  void Commit();

 private:
  std::string target_, lock_, staging_, trash_;
  int lock_fd_ = -1;
  bool committed_ = false;
};

// A single output file (tune's scenario, report --compare's table) written
// by the same rules: locked, built in PARENT/.NAME.rlfj-new, fsync'ed and
// renamed over `path`. Throws WriteError or std::runtime_error (locked).
void WriteOutputFile(const std::string& path, std::string_view content);

}  // namespace rlfj

#endif  // RLFJ_CORE_OUTPUT_FOLDER_H_
