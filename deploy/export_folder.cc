#include "deploy/export_folder.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace rlfj::deploy {

namespace fs = std::filesystem;

void WriteExportFolder(const std::map<std::string, std::string>& files, const std::string& out_dir, bool force) {
  const fs::path out = fs::path(out_dir).lexically_normal();
  if (out.empty() || out == "." || out == "..") throw std::runtime_error("rlfj export: '" + out_dir + "' is not a folder to write");
  if (fs::exists(out) && !force) {
    std::ifstream manifest(out / "export.json");
    const std::string text((std::istreambuf_iterator<char>(manifest)), {});
    if (text.find("\"generated_by\": \"rlfj export\"") == std::string::npos)
      throw std::runtime_error(out.string() + ": exists and was not written by rlfj export; pass --force to replace it");
  }
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  fs::create_directories(parent);
  const std::string tag = "." + out.filename().string() + ".tmp-" + std::to_string(::getpid());
  const fs::path tmp = parent / tag, old = parent / (tag + ".old");
  fs::remove_all(tmp);
  fs::create_directory(tmp);
  for (const auto& [name, text] : files) {
    std::ofstream f(tmp / name, std::ios::binary);
    f << text;
    if (!f.flush()) {
      fs::remove_all(tmp);
      throw std::runtime_error((tmp / name).string() + ": write failed");
    }
  }
  fs::remove_all(old);
  if (fs::exists(out)) fs::rename(out, old);
  fs::rename(tmp, out);
  fs::remove_all(old);
}

}  // namespace rlfj::deploy
