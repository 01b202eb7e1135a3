#ifndef RLFJ_CODEGEN_EMITTER_H_
#define RLFJ_CODEGEN_EMITTER_H_

#include <ginac/ginac.h>

#include <string>
#include <utility>
#include <vector>

#include "codegen/dag.h"

namespace rlfj::codegen {

// An output parameter of an emitted function: name[k] = values[k].
struct OutputArray {
  std::string name;
  std::vector<GiNaC::ex> values;
};

// One straight-line C++ function to emit from DAG expressions.
struct EmitFunction {
  std::string name;
  std::string doc;                // one-line comment above the function
  std::vector<std::string> args;  // pointer parameter names, in order; the
                                  // ones named in `outputs` are written
  std::vector<std::pair<GiNaC::symbol, std::string>> inputs;  // symbol -> C++ access, e.g. q[0]
  std::vector<OutputArray> outputs;
  // Values that must lie in (−1, 1) before anything else is computed; the
  // function then returns int: 0, or k + 1 for the first guard k that fails
  // (NaN fails too). Without guards it returns void.
  std::vector<GiNaC::ex> guards;
};

struct EmitStats {
  size_t temporaries = 0;
  size_t flops = 0;  // +, −, ×, ÷ and elementary-function calls after CSE
};

// Emits `f` as a function template over Scalar. Each expression is first
// brought to a canonical form of the emitter's own — operands ordered by a
// structural key that does not involve GiNaC's address-seeded hashes, the sign
// of every sum fixed so its leading term is positive, numeric factors pulled
// out — and common subexpressions across all outputs are shared. The text is
// therefore a function of the mathematics only, identical on every run. Two
// canonical forms are emitted, with and without factors common to every term
// of a sum taken out (a·x + a·y = a·(x + y)), and the one with fewer flops is
// returned (the plain one on a tie).
std::string EmitCpp(const Dag& dag, const EmitFunction& f, EmitStats* stats);

// The functions of one header from one canonical graph, with partial sums,
// products and reciprocals shared across all of them: what two functions both
// compute (u in a controller's `derivative` and `intermediates`, M in
// `mass_matrix` and `evaluate_all`) is computed by the same operations, so
// the two agree to the last bit. One text and one EmitStats per function.
std::vector<std::string> EmitCppGroup(const Dag& dag, const std::vector<EmitFunction>& group,
                                      std::vector<EmitStats>* stats);

// Formats a double so that it reads back exactly and always looks like a
// floating-point literal ("2.0", "0.10000000000000001").
std::string DoubleLiteral(double v);

}  // namespace rlfj::codegen

#endif  // RLFJ_CODEGEN_EMITTER_H_
