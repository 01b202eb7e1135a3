#ifndef RLFJ_DEPLOY_GENERATED_FUNCTION_H_
#define RLFJ_DEPLOY_GENERATED_FUNCTION_H_

#include <functional>
#include <map>
#include <string>
#include <string_view>

namespace rlfj::deploy {

// How the flat arrays of a generated function are reached in the export:
// array name -> the C++ text for element `index` (e.g. gains[42] ->
// "g->Phi_v_hat0[0]"). Inputs are read; outputs are only ever assigned.
using ArrayAccess = std::function<std::string(int index)>;

struct FunctionRetarget {
  std::string name;                             // derivative, initial_state, ...
  std::map<std::string, ArrayAccess> inputs;    // qd_jet, q, q_m, x, gains
  std::map<std::string, ArrayAccess> outputs;   // u, x_dot, x0
};

// The body of the generated function template `r.name` of a controller
// header (codegen/emitter.cc), instantiated at double by text: the same
// statements in the same order with Scalar = double and every array element
// replaced by its access, so that a compiler evaluates exactly the operations
// the runtime's instantiation evaluates. Returns the statements between the
// braces, one per line, indented by two spaces; the guards' detail::
// InOpenUnitInterval becomes InOpenUnitInterval, which the caller defines.
//
// Strict: any line or token the emitter does not produce (an unknown
// identifier, an index out of an access's range, a string, a preprocessor
// line) throws std::runtime_error naming the function and the line, so that a
// change of the emitter's output form fails the export instead of changing
// what it computes.
std::string RetargetGeneratedFunction(std::string_view header, const FunctionRetarget& r);

// True when `s` is a valid C and C++ identifier that is not a keyword of
// either language and is not reserved (no leading underscore, no "__").
bool IsPortableIdentifier(std::string_view s);

}  // namespace rlfj::deploy

#endif  // RLFJ_DEPLOY_GENERATED_FUNCTION_H_
