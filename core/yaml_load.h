#ifndef RLFJ_CORE_YAML_LOAD_H_
#define RLFJ_CORE_YAML_LOAD_H_

#include <yaml-cpp/yaml.h>

#include <string>

namespace rlfj {

// Limits of what a user's YAML file may be: reading stays linear in the
// file's size whatever it holds (aliases are shared by yaml-cpp but would be
// walked once per use, so the walk has its own budget).
inline constexpr std::size_t kMaxYamlBytes = 16u << 20;
inline constexpr long kMaxYamlNodesVisited = 1000000;
inline constexpr int kMaxYamlDepth = 64;

// Parses a user's YAML text strictly, or throws rlfj::InputError naming the
// file, a line >= 1 and (where there is one) the key path: invalid UTF-8
// (line and column of the first bad byte), a file larger than kMaxYamlBytes,
// malformed YAML, more than one document, nesting deeper than kMaxYamlDepth,
// a mapping key that is not a scalar or is null, and a duplicate key at any
// depth (yaml-cpp would keep the first silently). With `require_mapping`, an
// empty file or one whose top level is not a mapping is an error at line 1.
YAML::Node LoadYamlStrict(const std::string& text, const std::string& file, bool require_mapping = true);

// Reads `path` (InputError "cannot open file" at line 1 when it cannot be
// read) and parses it as above; the raw text is returned in *text if given.
YAML::Node LoadYamlFileStrict(const std::string& path, std::string* text = nullptr, bool require_mapping = true);

}  // namespace rlfj

#endif  // RLFJ_CORE_YAML_LOAD_H_
