#include "core/yaml_field.h"

#include <cmath>

#include "core/input_error.h"
#include "core/number.h"

namespace rlfj {
namespace {

int LineOf(const YAML::Node& node, int fallback) {
  if (!node.IsDefined()) return fallback;
  const int line = node.Mark().line;
  return line >= 0 ? line + 1 : fallback;
}

std::string List(const std::set<std::string>& s) {
  std::string out;
  for (const auto& a : s) out += (out.empty() ? "" : ", ") + a;
  return out;
}

}  // namespace

YamlField::YamlField(YAML::Node node, std::string file, std::string key, int line)
    : node_(std::move(node)), file_(std::move(file)), key_(std::move(key)), line_(LineOf(node_, line)) {}

YamlField YamlField::Root(const YAML::Node& root, const std::string& file) { return YamlField(root, file, "", 1); }

YamlField YamlField::operator[](const std::string& k) const {
  const std::string key = key_.empty() ? k : key_ + "." + k;
  if (!node_.IsDefined() || !node_.IsMap()) return YamlField(YAML::Node(YAML::NodeType::Undefined), file_, key, line_);
  return YamlField(node_[k], file_, key, line_);
}

YamlField YamlField::operator[](size_t i) const {
  const std::string key = key_ + "[" + std::to_string(i) + "]";
  if (!node_.IsDefined() || !node_.IsSequence() || i >= node_.size())
    return YamlField(YAML::Node(YAML::NodeType::Undefined), file_, key, line_);
  return YamlField(node_[i], file_, key, line_);
}

YamlField YamlField::Require(const std::string& k) const {
  YamlField f = (*this)[k];
  if (!f.present()) f.Fail("missing required key");
  return f;
}

std::vector<std::string> YamlField::Keys() const {
  std::vector<std::string> keys;
  if (node_.IsDefined() && node_.IsMap())
    for (const auto& kv : node_) keys.push_back(kv.first.Scalar());
  return keys;
}

void YamlField::Fail(const std::string& message) const { throw InputError(file_, line_, key_, message); }

void YamlField::CheckKeys(const std::set<std::string>& allowed) const {
  if (!node_.IsDefined() || !node_.IsMap()) Fail("expected a mapping (keys: " + List(allowed) + ")");
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) YamlField(kv.first, file_, key_, line_).Fail("a key must be a plain name");
    const std::string k = kv.first.Scalar();
    if (!allowed.count(k))
      YamlField(kv.first, file_, key_.empty() ? k : key_ + "." + k, line_)
          .Fail("unknown key (allowed here: " + List(allowed) + ")");
  }
}

std::string YamlField::AsString() const {
  if (!present()) Fail("missing value");
  if (!node_.IsScalar()) Fail("expected a single value");
  return node_.as<std::string>();
}

std::string YamlField::AsLabel(std::size_t max_bytes, bool multiline) const {
  const std::string s = AsString();
  if (s.size() > max_bytes) Fail("too long (" + std::to_string(s.size()) + " bytes, at most " + std::to_string(max_bytes) + ")");
  for (const unsigned char c : s) {
    if (multiline && (c == '\n' || c == '\t')) continue;
    if (c < 0x20 || c == 0x7f)
      Fail(multiline ? "must be printable text (no control character but newline and tab)"
                     : "must be one line of printable text (no newline, tab or control character)");
  }
  return s;
}

double YamlField::AsDouble() const {
  const std::string s = AsString();
  const ParsedNumber p = ParseFiniteNumber(s);
  if (!p.ok) Fail("expected a finite number, got '" + s + "' (" + p.error + ")");
  if (std::abs(p.value) > kMaxMagnitude) Fail("|" + s + "| is above the largest accepted magnitude 1e15");
  return p.value;
}

double YamlField::AsDoubleIn(double lo, double hi) const {
  const double v = AsDouble();
  if (!(v >= lo && v <= hi)) Fail("must be in " + RangeText(lo, hi) + ", got " + AsString());
  return v;
}

double YamlField::AsPositive() const {
  const double v = AsDouble();
  if (!(v > 0)) Fail("must be positive, got " + AsString());
  return v;
}

double YamlField::AsNonNegative() const {
  const double v = AsDouble();
  if (!(v >= 0)) Fail("must be non-negative, got " + AsString());
  return v;
}

long YamlField::AsInteger() const {
  const double v = AsDouble();
  if (v != std::floor(v) || std::abs(v) > 9e15) Fail("expected an integer, got '" + AsString() + "'");
  return static_cast<long>(v);
}

bool YamlField::AsBool() const {
  const std::string s = AsString();
  if (s == "true") return true;
  if (s == "false") return false;
  Fail("expected true or false, got '" + s + "'");
}

std::vector<double> YamlField::AsVector(size_t n) const {
  if (!present()) Fail("missing value");
  if (node_.IsScalar()) return std::vector<double>(n, AsDouble());
  if (!node_.IsSequence() || node_.size() != n)
    Fail("expected " + std::to_string(n) + " numbers (one per entry) or a single number");
  std::vector<double> v;
  for (size_t i = 0; i < n; ++i) v.push_back((*this)[i].AsDouble());
  return v;
}

std::vector<double> YamlField::AsPositiveVector(size_t n) const {
  std::vector<double> v = AsVector(n);
  for (size_t i = 0; i < n; ++i)
    if (!(v[i] > 0)) (node_.IsSequence() ? (*this)[i] : *this).Fail("must be positive");
  return v;
}

std::vector<double> YamlField::AsNonNegativeVector(size_t n) const {
  std::vector<double> v = AsVector(n);
  for (size_t i = 0; i < n; ++i)
    if (!(v[i] >= 0)) (node_.IsSequence() ? (*this)[i] : *this).Fail("must be non-negative");
  return v;
}

std::string YamlField::AsChoice(const std::set<std::string>& choices) const {
  const std::string s = AsString();
  if (!choices.count(s)) Fail("expected one of " + List(choices) + ", got '" + s + "'");
  return s;
}

}  // namespace rlfj
