#ifndef RLFJ_CORE_YAML_FIELD_H_
#define RLFJ_CORE_YAML_FIELD_H_

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

namespace rlfj {

// A node of a user's YAML file together with where it is: the file, its
// line, and its key path from the root (e.g. "controller.gains.K_p[1]"). Every
// reader throws rlfj::InputError naming all three, so a scenario or a
// controller's gain block is checked by the same rules wherever it is read.
// A missing key is a YamlField whose present() is false and whose line is the
// line of the mapping it was looked up in.
class YamlField {
 public:
  // No number a user writes in a YAML input is larger than this: keys with a
  // physical meaning have tighter bounds of their own (README schema).
  static constexpr double kMaxMagnitude = 1e15;

  YamlField(YAML::Node node, std::string file, std::string key, int line);
  // The root of a document.
  static YamlField Root(const YAML::Node& root, const std::string& file);

  bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  int line() const { return line_; }

  // Child by key or index (absent children are allowed; see present()).
  YamlField operator[](const std::string& k) const;
  YamlField operator[](size_t i) const;
  // A child that must be present.
  YamlField Require(const std::string& k) const;
  // The keys of a mapping, in file order.
  std::vector<std::string> Keys() const;

  [[noreturn]] void Fail(const std::string& message) const;
  // Fails unless this is a mapping whose keys are all in `allowed`; the
  // message lists the allowed keys.
  void CheckKeys(const std::set<std::string>& allowed) const;

  std::string AsString() const;
  // A one-line text of at most max_bytes bytes with no control characters
  // (newline, tab, escape, DEL): names and titles that reach plots, reports
  // and file headers. With `multiline`, newlines and tabs are allowed (free
  // text that only reaches JSON, which escapes them).
  std::string AsLabel(std::size_t max_bytes = 200, bool multiline = false) const;
  // A finite decimal number with |x| <= kMaxMagnitude (ParseFiniteNumber:
  // 1e400 overflows and is refused here, at its line, not turned into inf).
  double AsDouble() const;
  // A finite number in [lo, hi] (the message gives the range).
  double AsDoubleIn(double lo, double hi) const;
  double AsPositive() const;
  double AsNonNegative() const;
  long AsInteger() const;
  bool AsBool() const;
  // A list of n numbers, or one number meaning "the same for every entry".
  std::vector<double> AsVector(size_t n) const;
  // Like AsVector with every entry checked to be > 0 (or >= 0).
  std::vector<double> AsPositiveVector(size_t n) const;
  std::vector<double> AsNonNegativeVector(size_t n) const;
  // One of `choices` (the message lists them).
  std::string AsChoice(const std::set<std::string>& choices) const;

 private:
  YAML::Node node_;
  std::string file_, key_;
  int line_;
};

}  // namespace rlfj

#endif  // RLFJ_CORE_YAML_FIELD_H_
