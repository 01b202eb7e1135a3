#ifndef RLFJ_RUNTIME_GNUPLOT_QUOTE_H_
#define RLFJ_RUNTIME_GNUPLOT_QUOTE_H_

#include <string>
#include <string_view>

namespace rlfj {

// `text` as one gnuplot string expression made of single-quoted literals, the
// only form in which any text (a scenario's name, a path, a log's column
// name) is written into a plot script. Inside single quotes gnuplot expands
// nothing: no backquote command substitution, no @macro, no backslash
// escapes, and `!` or `system` are just characters. A quote closes the
// literal and is concatenated as "'" ('it'."'".'s'), because gnuplot 5.4
// misreads the documented doubling ('') when it opens a literal. What could still leave
// the literal is a line break, which ends the command and starts a new one
// (`x\n!touch FILE` would run a shell): every control character (newline,
// carriage return, tab, escape, DEL and the rest of U+0000..U+001F) becomes a
// space, and bytes that are not well-formed UTF-8 become '?', so the literal
// is always one line of valid text.
std::string GnuplotQuote(std::string_view text);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_GNUPLOT_QUOTE_H_
