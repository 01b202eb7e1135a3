#include "deploy/generated_function.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>
#include <vector>

#include "core/identifier.h"

namespace rlfj::deploy {
namespace {

bool IsIdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsIdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool IsDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

bool StartsWith(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }
bool EndsWith(std::string_view s, std::string_view p) {
  return s.size() >= p.size() && s.substr(s.size() - p.size()) == p;
}

class Retargeter {
 public:
  explicit Retargeter(const FunctionRetarget& r) : r_(r) {}

  std::string Line(std::string_view line) {
    if (line.empty()) return "";
    if (StartsWith(line, "  using std::") && EndsWith(line, ";")) {
      const std::string_view fn = line.substr(13, line.size() - 14);
      if (!IsIdentifier(fn)) Fail(line, "unexpected using-declaration");
      functions_.insert(std::string(fn));
      return std::string(line) + "\n";
    }
    if (StartsWith(line, "  (void)") && EndsWith(line, ";")) {
      const std::string name(line.substr(8, line.size() - 9));
      if (!r_.inputs.count(name) && !r_.outputs.count(name)) Fail(line, "cast of an unknown argument");
      return "";
    }
    if (StartsWith(line, "  const Scalar ")) {
      const size_t eq = line.find(" = ");
      if (eq == std::string_view::npos || !EndsWith(line, ";")) Fail(line, "unexpected declaration");
      const std::string name(line.substr(15, eq - 15));
      if (!IsTemporary(name) || temps_.count(name)) Fail(line, "unexpected temporary");
      const std::string expr = Expression(line.substr(eq + 3, line.size() - eq - 4), line);
      temps_.insert(name);
      return "  const double " + name + " = " + expr + ";\n";
    }
    static constexpr std::string_view kGuard = "  if (!detail::InOpenUnitInterval(";
    if (StartsWith(line, kGuard)) {
      const size_t close = line.rfind(")) return ");
      if (close == std::string_view::npos || !EndsWith(line, ";")) Fail(line, "unexpected guard");
      const std::string_view code = line.substr(close + 10, line.size() - close - 11);
      if (code.empty() || !std::all_of(code.begin(), code.end(), IsDigit)) Fail(line, "unexpected guard code");
      return "  if (!InOpenUnitInterval(" + Expression(line.substr(kGuard.size(), close - kGuard.size()), line) +
             ")) return " + std::string(code) + ";\n";
    }
    if (line == "  return 0;") return "  return 0;\n";
    // An output assignment: NAME[K] = EXPR;
    const size_t bracket = line.find('[');
    if (StartsWith(line, "  ") && bracket != std::string_view::npos && EndsWith(line, ";")) {
      const std::string name(line.substr(2, bracket - 2));
      const size_t close = line.find("] = ", bracket);
      const auto out = r_.outputs.find(name);
      if (out != r_.outputs.end() && close != std::string_view::npos) {
        const std::string_view index = line.substr(bracket + 1, close - bracket - 1);
        if (index.empty() || !std::all_of(index.begin(), index.end(), IsDigit)) Fail(line, "unexpected index");
        const int k = std::stoi(std::string(index));
        return "  " + Access(out->second, k, line) + " = " +
               Expression(line.substr(close + 4, line.size() - close - 5), line) + ";\n";
      }
    }
    Fail(line, "unrecognised statement");
  }

 private:
  static bool IsIdentifier(std::string_view s) {
    return !s.empty() && IsIdentStart(s[0]) && std::all_of(s.begin(), s.end(), IsIdentChar);
  }
  static bool IsTemporary(std::string_view s) {
    return s.size() > 1 && s[0] == 't' && std::all_of(s.begin() + 1, s.end(), IsDigit);
  }

  [[noreturn]] void Fail(std::string_view line, const std::string& why) const {
    throw std::runtime_error("rlfj export: generated function '" + r_.name + "': " + why + " in line '" +
                             std::string(line) + "' (has the emitter's output form changed?)");
  }

  std::string Access(const ArrayAccess& access, int k, std::string_view line) const {
    try {
      return access(k);
    } catch (const std::out_of_range& e) {
      Fail(line, e.what());
    }
  }

  std::string Expression(std::string_view e, std::string_view line) const {
    std::string out;
    size_t i = 0;
    while (i < e.size()) {
      const char c = e[i];
      if (IsIdentStart(c)) {
        size_t j = i;
        while (j < e.size() && IsIdentChar(e[j])) ++j;
        const std::string id(e.substr(i, j - i));
        const auto in = r_.inputs.find(id);
        if (in != r_.inputs.end() && j < e.size() && e[j] == '[') {
          size_t k = j + 1;
          while (k < e.size() && IsDigit(e[k])) ++k;
          if (k == j + 1 || k >= e.size() || e[k] != ']') Fail(line, "unexpected index of '" + id + "'");
          out += Access(in->second, std::stoi(std::string(e.substr(j + 1, k - j - 1))), line);
          i = k + 1;
          continue;
        }
        if (id == "Scalar") {
          out += "double";
        } else if (temps_.count(id)) {
          out += id;
        } else if (functions_.count(id) && j < e.size() && e[j] == '(') {
          out += id;
        } else {
          Fail(line, "unknown identifier '" + id + "'");
        }
        i = j;
      } else if (IsDigit(c) || (c == '.' && i + 1 < e.size() && IsDigit(e[i + 1]))) {
        size_t j = i;
        while (j < e.size() && (IsDigit(e[j]) || e[j] == '.')) ++j;
        if (j < e.size() && (e[j] == 'e' || e[j] == 'E')) {
          size_t k = j + 1;
          if (k < e.size() && (e[k] == '+' || e[k] == '-')) ++k;
          const size_t digits = k;
          while (k < e.size() && IsDigit(e[k])) ++k;
          if (k == digits) Fail(line, "malformed number");
          j = k;
        }
        out.append(e.substr(i, j - i));
        i = j;
      } else if (std::string_view(" +-*/(),").find(c) != std::string_view::npos) {
        out += c;
        ++i;
      } else {
        Fail(line, std::string("unexpected character '") + c + "'");
      }
    }
    return out;
  }

  const FunctionRetarget& r_;
  std::set<std::string> functions_, temps_;
};

}  // namespace

std::string RetargetGeneratedFunction(std::string_view header, const FunctionRetarget& r) {
  // The emitter writes "RLFJ_GENERATED_NOINLINE <int|void> <name>(...) {" on
  // one line after "template <typename Scalar>", and the closing brace alone.
  size_t start = std::string_view::npos;
  for (const char* ret : {"int ", "void "}) {
    const std::string signature = std::string("\nRLFJ_GENERATED_NOINLINE ") + ret + r.name + "(const Scalar* ";
    if (const size_t p = header.find(signature); p != std::string_view::npos) start = p;
  }
  if (start == std::string_view::npos)
    throw std::runtime_error("rlfj export: no generated function '" + r.name + "' in the controller header");
  const size_t open = header.find("{\n", start);
  const size_t end = header.find("\n}\n", open);
  if (open == std::string_view::npos || end == std::string_view::npos)
    throw std::runtime_error("rlfj export: generated function '" + r.name + "' has no body");
  Retargeter t(r);
  std::string body;
  size_t pos = open + 2;
  while (pos <= end) {
    const size_t nl = header.find('\n', pos);
    body += t.Line(header.substr(pos, nl - pos));
    pos = nl + 1;
  }
  return body;
}

bool IsPortableIdentifier(std::string_view s) {
  // The export is also a C header: C++'s keywords (core/identifier.h) and C's
  // `restrict` (C's other keywords begin with '_', refused below).
  if (s.empty() || !IsIdentStart(s[0]) || s[0] == '_' || !std::all_of(s.begin(), s.end(), IsIdentChar)) return false;
  return s.find("__") == std::string_view::npos && !IsCppKeyword(s) && s != "restrict";
}

}  // namespace rlfj::deploy
