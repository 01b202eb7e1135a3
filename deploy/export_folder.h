#ifndef RLFJ_DEPLOY_EXPORT_FOLDER_H_
#define RLFJ_DEPLOY_EXPORT_FOLDER_H_

#include <map>
#include <string>

namespace rlfj::deploy {

// Writes `files` into `out_dir` as a whole: into a sibling temporary folder
// that then replaces `out_dir` by rename, so a reader never sees half an
// export. An existing `out_dir` is replaced only when it holds an
// export.json written by rlfj export, or when `force` is set; otherwise
// throws std::runtime_error before writing anything. (Local; to be replaced
// by the shared output-folder writer of core/.)
void WriteExportFolder(const std::map<std::string, std::string>& files, const std::string& out_dir, bool force);

}  // namespace rlfj::deploy

#endif  // RLFJ_DEPLOY_EXPORT_FOLDER_H_
