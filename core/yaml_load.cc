#include "core/yaml_load.h"

#include <fstream>
#include <set>
#include <sstream>

#include "core/input_error.h"
#include "core/utf8.h"

namespace rlfj {
namespace {

int LineOf(const YAML::Node& n, int fallback) {
  const int line = n.Mark().line;
  return line >= 0 ? line + 1 : fallback;
}

std::string Join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

class StrictWalk {
 public:
  explicit StrictWalk(const std::string& file) : file_(file) {}

  void Walk(const YAML::Node& n, const std::string& key, int depth, int parent_line) {
    const int line = LineOf(n, parent_line);
    if (++visited_ > kMaxYamlNodesVisited)
      throw InputError(file_, line, key, "too many nodes (aliases expand to more than " +
                                             std::to_string(kMaxYamlNodesVisited) + ")");
    if (depth > kMaxYamlDepth)
      throw InputError(file_, line, key, "nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) Walk(n[i], key + "[" + std::to_string(i) + "]", depth + 1, line);
    } else if (n.IsMap()) {
      std::set<std::string> seen;
      for (const auto& kv : n) {
        const int key_line = LineOf(kv.first, line);
        if (!kv.first.IsScalar())
          throw InputError(file_, key_line, key, "a key must be a plain name, not a list or mapping");
        const std::string k = kv.first.Scalar();
        if (kv.first.IsNull() || k.empty() || k == "~") throw InputError(file_, key_line, key, "empty (null) key");
        const std::string path = Join(key, k);
        if (!seen.insert(k).second) throw InputError(file_, key_line, path, "duplicate key");
        Walk(kv.second, path, depth + 1, key_line);
      }
    }
  }

 private:
  const std::string& file_;
  long visited_ = 0;
};

}  // namespace

YAML::Node LoadYamlStrict(const std::string& text, const std::string& file, bool require_mapping) {
  if (text.size() > kMaxYamlBytes)
    throw InputError(file, 1, "", "file too large (" + std::to_string(text.size()) + " bytes, at most " +
                                      std::to_string(kMaxYamlBytes) + ")");
  if (const std::size_t bad = FirstInvalidUtf8(text); bad != std::string::npos) {
    const TextPosition p = PositionOf(text, bad);
    throw InputError(file, p.line, "", "invalid UTF-8 at column " + std::to_string(p.column));
  }
  if (text.find('\0') != std::string::npos) {
    const TextPosition p = PositionOf(text, text.find('\0'));
    throw InputError(file, p.line, "", "NUL byte at column " + std::to_string(p.column));
  }
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 1, "", "malformed YAML: " + e.msg);
  } catch (const std::exception& e) {  // yaml-cpp's own recursion guard and allocation failures
    throw InputError(file, 1, "", std::string("malformed YAML: ") + e.what());
  }
  if (docs.size() > 1)
    throw InputError(file, LineOf(docs[1], 1), "", "more than one YAML document (a second '---')");
  YAML::Node root = docs.empty() ? YAML::Node() : docs[0];
  if (require_mapping) {
    if (!root.IsDefined() || root.IsNull())
      throw InputError(file, 1, "", "empty file: expected a mapping of keys at the top level");
    if (!root.IsMap()) throw InputError(file, LineOf(root, 1), "", "expected a mapping of keys at the top level");
  }
  StrictWalk(file).Walk(root, "", 0, 1);
  return root;
}

YAML::Node LoadYamlFileStrict(const std::string& path, std::string* text, bool require_mapping) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 1, "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, 1, "", "cannot read file");
  std::string s = ss.str();
  YAML::Node root = LoadYamlStrict(s, path, require_mapping);
  if (text) *text = std::move(s);
  return root;
}

}  // namespace rlfj
