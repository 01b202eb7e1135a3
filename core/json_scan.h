#ifndef RLFJ_CORE_JSON_SCAN_H_
#define RLFJ_CORE_JSON_SCAN_H_

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace rlfj {

// The line (1-based) where each value of a JSON document starts, by key path
// in the style of YamlField ("gains.K_p", "qd_jet[2]"); the root is "".
using JsonLines = std::map<std::string, int>;

inline constexpr int kMaxJsonDepth = 64;

// Checks a user's JSON text before nlohmann's parser sees it, and maps key
// paths to lines so that later errors can name a line. Throws InputError
// (file, line >= 1, key path) for invalid UTF-8, nesting deeper than
// kMaxJsonDepth, a duplicate key in an object (nlohmann would keep the last
// silently) and a number that is not a finite double (1e999 overflows) or is
// above `max_magnitude`. Syntax errors are left to the parser (its byte
// offset gives their line, see LineOfOffset).
// `starts`, if given, receives (byte offset, key path) of every value in file
// order, so that a parser error at an offset can name the key it is in.
JsonLines ScanJson(const std::string& text, const std::string& file, double max_magnitude,
                   std::vector<std::pair<std::size_t, std::string>>* starts = nullptr);

// The line of byte `offset` of `text` (1-based).
int LineOfOffset(const std::string& text, std::size_t offset);

}  // namespace rlfj

#endif  // RLFJ_CORE_JSON_SCAN_H_
