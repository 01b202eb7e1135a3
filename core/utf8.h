#ifndef RLFJ_CORE_UTF8_H_
#define RLFJ_CORE_UTF8_H_

#include <cstddef>
#include <string_view>

namespace rlfj {

// Where the first byte that is not part of well-formed UTF-8 is (RFC 3629: no
// overlong forms, no surrogates, nothing above U+10FFFF), or npos when the
// whole text is valid. Checked on the raw bytes before any parser sees them,
// so that a parser never has to guess what a broken sequence meant.
std::size_t FirstInvalidUtf8(std::string_view text);

// Line and column (both 1-based, the column in bytes) of byte `offset`.
struct TextPosition {
  int line = 1;
  int column = 1;
};
TextPosition PositionOf(std::string_view text, std::size_t offset);

}  // namespace rlfj

#endif  // RLFJ_CORE_UTF8_H_
