#ifndef RLFJ_CODEGEN_PSFB_H_
#define RLFJ_CODEGEN_PSFB_H_

#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "codegen/model.h"

namespace rlfj {

// A named block of runtime inputs or outputs, laid out contiguously.
struct Block {
  std::string name;  // e.g. "Gamma_L", "Omega_1"
  int rows = 1, cols = 1;
  std::vector<GiNaC::symbol> symbols;  // inputs: the symbols, row-major
  std::vector<GiNaC::ex> values;       // outputs: the expressions, row-major
  std::string doc;
};

struct PsfbOptions {
  // Test hook: derive the drift part `a` of q̇_md with the raw link velocity
  // q̇ instead of its measurable surrogate, as a broken derivation would; the
  // implementability proof must then reject it.
  bool keep_link_velocity_in_a = false;
};

// The adaptive partial-state-feedback controller of Sections 3–4, derived for
// the model's base regressor. Every output is an expression over the runtime
// inputs only (proved by CheckImplementable).
struct PsfbDerivation {
  int n = 0, p = 0;  // joints, base parameters per joint block
  // Runtime inputs.
  std::vector<GiNaC::symbol> qd_jet;  // q_d^(k)_i at index k*n + i, k = 0..4
  std::vector<GiNaC::symbol> q, q_m;  // measurements
  std::vector<Block> states;          // x = (p, w, ε0, ε1, ε2, v0, θ̂_L, θ̂_f)
  std::vector<Block> gains;           // gains and initial estimates
  // Outputs.
  std::vector<GiNaC::ex> u, x_dot, x0, y;
  std::vector<Block> intermediates;  // q_md, a, Omega_1, Y_L, u_m, eta_L, ...

  std::vector<GiNaC::symbol> StateSymbols() const;
  std::vector<GiNaC::symbol> GainSymbols() const;
};

// Derives the controller on the model's DAG. Throws std::runtime_error naming
// the term and the offending symbol when a result is not implementable (uses
// q̇, q̇_m, η, r̃2, a true plant parameter, or a derivative the inputs do not
// provide) or an affinity claim fails.
PsfbDerivation DerivePsfb(SymbolicModel& model, const PsfbOptions& options = {});

}  // namespace rlfj

#endif  // RLFJ_CODEGEN_PSFB_H_
