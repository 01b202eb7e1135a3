#include "core/yaml_load.h"

#include <fstream>
#include <string_view>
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

// The line of a second document's start ('---' after content, or content
// after '...'), or 0. Document markers are only markers at column 0, so a
// line scan finds them exactly.
int SecondDocumentLine(const std::string& text) {
  bool content = false, ended = false;
  int line = 0;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string_view l(text.data() + begin, end - begin);
    ++line;
    auto marker = [&](std::string_view m) {
      return l.substr(0, 3) == m && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    };
    const std::size_t first = l.find_first_not_of(" \t\r");
    const bool blank = first == std::string_view::npos || l[first] == '#';
    if (marker("---")) {
      if (content || ended) return line;
    } else if (marker("...")) {
      ended = true;
    } else if (!blank && l[0] != '%') {
      if (ended) return line;
      content = true;
    }
    begin = end + 1;
  }
  return 0;
}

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
  if (const int second = SecondDocumentLine(text); second > 0)
    throw InputError(file, second, "", "more than one YAML document (a second '---' or content after '...')");
  YAML::Node root;
  try {
    // YAML::Load, not LoadAll: yaml-cpp 0.7's LoadAll loops forever on a
    // document that starts with ','. One document is checked for above.
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 1, "", "malformed YAML: " + e.msg);
  } catch (const std::exception& e) {  // yaml-cpp's own recursion guard and allocation failures
    throw InputError(file, 1, "", std::string("malformed YAML: ") + e.what());
  }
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
