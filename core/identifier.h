#ifndef RLFJ_CORE_IDENTIFIER_H_
#define RLFJ_CORE_IDENTIFIER_H_

#include <string>
#include <string_view>

namespace rlfj {

// A name a user chooses that becomes part of generated C++ (joint names,
// parameter names, the robot's namespace) or of a file name: it must be a C
// identifier [A-Za-z_][A-Za-z0-9_]*, at most 64 bytes, not a C++ keyword or
// alternative token, and not reserved (no "__", no leading "_" + capital).
// Returns an empty string when `name` is acceptable, otherwise why not.
std::string IdentifierProblem(std::string_view name);

bool IsCppKeyword(std::string_view name);

}  // namespace rlfj

#endif  // RLFJ_CORE_IDENTIFIER_H_
