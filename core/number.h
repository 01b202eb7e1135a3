#ifndef RLFJ_CORE_NUMBER_H_
#define RLFJ_CORE_NUMBER_H_

#include <string>
#include <string_view>

namespace rlfj {

// Outcome of reading one decimal number from user text.
struct ParsedNumber {
  bool ok = false;
  double value = 0;
  std::string error;  // why not, when !ok: "not a number", "overflows a double", ...
};

// A finite double written in decimal ("2500", "-1.5e-3", "+0.25"): the whole
// text, no hexadecimal, no inf/nan, and nothing a double cannot hold (1e400
// overflows, 1e-400 underflows to a subnormal or zero and is refused as well:
// the user wrote a number the program cannot represent). Never throws.
ParsedNumber ParseFiniteNumber(std::string_view text);

// "[lo, hi]" for messages, with %g formatting.
std::string RangeText(double lo, double hi);

}  // namespace rlfj

#endif  // RLFJ_CORE_NUMBER_H_
