#include "core/number.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace rlfj {

ParsedNumber ParseFiniteNumber(std::string_view s) {
  ParsedNumber r;
  std::string_view body = s;
  if (!body.empty() && body.front() == '+') body.remove_prefix(1);
  // from_chars also reads "inf", "nan" and (with chars_format::general) no
  // hexadecimal; require a digit or a dot first so that only decimals pass.
  if (body.empty() || !((body.front() >= '0' && body.front() <= '9') || body.front() == '.' || body.front() == '-')) {
    r.error = "not a number";
    return r;
  }
  double v = 0;
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    // from_chars does not say which way; the exponent's sign does.
    const auto e = body.find_first_of("eE");
    const bool tiny = e != std::string_view::npos && e + 1 < body.size() && body[e + 1] == '-';
    r.error = tiny ? "too small for a double (|x| < 2.2e-308 and not 0)" : "overflows a double (|x| > 1.8e308)";
    return r;
  }
  if (ec != std::errc() || end != body.data() + body.size()) {
    r.error = "not a number";
    return r;
  }
  if (!std::isfinite(v)) {
    r.error = "not a finite number";
    return r;
  }
  if (v != 0 && std::fpclassify(v) == FP_SUBNORMAL) {
    r.error = "too small for a double (|x| < 2.2e-308 and not 0)";
    return r;
  }
  r.ok = true;
  r.value = v;
  return r;
}

std::string RangeText(double lo, double hi) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%g, %g]", lo, hi);
  return buf;
}

}  // namespace rlfj
