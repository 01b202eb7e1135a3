#ifndef RLFJ_CORE_FNV1A_H_
#define RLFJ_CORE_FNV1A_H_

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace rlfj {

// FNV-1a 64-bit digest of `text` as 16 hex digits: the staleness stamp of
// generated code and of robot modules (detects change, not tampering).
inline std::string Fnv1a64Hex(std::string_view text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace rlfj

#endif  // RLFJ_CORE_FNV1A_H_
