#include "runtime/gnuplot_quote.h"

#include "core/utf8.h"

namespace rlfj {

std::string GnuplotQuote(std::string_view text) {
  std::string out = "'";
  while (!text.empty()) {
    const std::size_t bad = FirstInvalidUtf8(text);
    const std::string_view good = text.substr(0, bad);
    for (const char c : good) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7f)
        out += ' ';
      else if (c == '\'')
        out += "'.\"'\".'";  // gnuplot 5.4 misreads a doubled '' at the start of a literal
      else
        out += c;
    }
    if (bad == std::string_view::npos) break;
    out += '?';
    text.remove_prefix(bad + 1);
  }
  return out + "'";
}

}  // namespace rlfj
