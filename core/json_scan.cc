#include "core/json_scan.h"

#include <cmath>
#include <set>
#include <vector>

#include "core/input_error.h"
#include "core/number.h"
#include "core/utf8.h"

namespace rlfj {

int LineOfOffset(const std::string& text, std::size_t offset) { return PositionOf(text, offset).line; }

JsonLines ScanJson(const std::string& text, const std::string& file, double max_magnitude,
                   std::vector<std::pair<std::size_t, std::string>>* starts) {
  if (const std::size_t bad = FirstInvalidUtf8(text); bad != std::string::npos) {
    const TextPosition p = PositionOf(text, bad);
    throw InputError(file, p.line, "", "invalid UTF-8 at column " + std::to_string(p.column));
  }
  struct Frame {
    bool object;
    std::string path;
    std::set<std::string> keys;
    std::string key;  // the last key read (objects)
    std::size_t index = 0;  // the next element (arrays)
    bool expect_key = true;
  };
  std::vector<Frame> stack;
  JsonLines lines;
  int line = 1;
  // The path of the value that starts now.
  auto value_path = [&]() -> std::string {
    if (stack.empty()) return "";
    const Frame& f = stack.back();
    if (f.object) return f.path.empty() ? f.key : f.path + "." + f.key;
    return f.path + "[" + std::to_string(f.index) + "]";
  };
  const std::size_t n = text.size();
  std::size_t i = 0;
  auto begin_value = [&]() {
    const std::string p = value_path();
    lines.emplace(p, line);
    if (starts) starts->emplace_back(i, p);
    return p;
  };
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == ':') {
      ++i;
      continue;
    }
    if (c == ',') {
      if (!stack.empty()) {
        if (stack.back().object)
          stack.back().expect_key = true;
        else
          ++stack.back().index;
      }
      ++i;
      continue;
    }
    if (c == '"') {
      std::string s;
      std::size_t j = i + 1;
      while (j < n && text[j] != '"') {
        if (text[j] == '\\' && j + 1 < n) {
          s += text[j];
          ++j;
        }
        if (text[j] == '\n') break;  // the parser will say what is wrong
        s += text[j++];
      }
      if (!stack.empty() && stack.back().object && stack.back().expect_key) {
        Frame& f = stack.back();
        f.key = s;
        f.expect_key = false;
        const std::string p = value_path();
        if (!f.keys.insert(s).second) throw InputError(file, line, p, "duplicate key");
      } else {
        begin_value();
      }
      i = j < n ? j + 1 : n;
      continue;
    }
    if (c == '{' || c == '[') {
      const std::string p = begin_value();
      if (static_cast<int>(stack.size()) >= kMaxJsonDepth)
        throw InputError(file, line, p, "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
      stack.push_back(Frame{c == '{', p, {}, "", 0, true});
      ++i;
      continue;
    }
    if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
      ++i;
      continue;
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
      std::size_t j = i;
      while (j < n && (text[j] == '-' || text[j] == '+' || text[j] == '.' || text[j] == 'e' || text[j] == 'E' ||
                       (text[j] >= '0' && text[j] <= '9')))
        ++j;
      const std::string lit = text.substr(i, j - i);
      const std::string p = begin_value();
      const ParsedNumber v = ParseFiniteNumber(lit);
      if (!v.ok) throw InputError(file, line, p, "'" + lit.substr(0, 40) + "': " + v.error);
      if (std::abs(v.value) > max_magnitude)
        throw InputError(file, line, p, "'" + lit.substr(0, 40) + "' is out of range " +
                                            RangeText(-max_magnitude, max_magnitude));
      i = j;
      continue;
    }
    // true, false, null, and anything else (which the parser will reject).
    auto letter = [](char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z'); };
    if (letter(c)) {  // NaN, Infinity: not JSON, but the error should name their key
      begin_value();
      while (i < n && letter(text[i])) ++i;
    } else {
      ++i;
    }
  }
  return lines;
}

}  // namespace rlfj
