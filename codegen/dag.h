#ifndef RLFJ_CODEGEN_DAG_H_
#define RLFJ_CODEGEN_DAG_H_

#include <ginac/ginac.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace rlfj::codegen {

// Straight-line symbolic program: every intermediate is a named node whose
// definition refers only to inputs and earlier nodes. Derivatives are taken
// node by node (forward mode), so expressions never swell into one tree, and
// the DAG is emitted as it stands (docs/design.md, "How to derive without
// expression swell").
//
// Node creation order is a function of the calls made, never of GiNaC's
// hash-dependent operand order, so that emission is deterministic.
// GiNaC's own text of `e` (operand order varies from run to run: messages only).
std::string ToString(const GiNaC::ex& e);

class Dag {
 public:
  // Returns `e` itself when it is trivial (a number, a symbol, or a number
  // times a symbol), an existing node with the same definition, or a new node.
  GiNaC::ex Add(const GiNaC::ex& e);

  bool IsNode(const GiNaC::ex& e) const;
  // Index of node symbol `e`; requires IsNode(e).
  size_t Index(const GiNaC::ex& e) const;
  const GiNaC::symbol& Symbol(size_t i) const { return symbols_[i]; }
  const GiNaC::ex& Definition(size_t i) const { return definitions_[i]; }
  size_t size() const { return symbols_.size(); }

  // Direction of a forward-mode derivative: the derivative of each input
  // symbol (absent inputs have derivative zero). Memoises node derivatives.
  class Direction {
   public:
    explicit Direction(GiNaC::exmap seeds) : seeds_(std::move(seeds)) {}

   private:
    friend class Dag;
    GiNaC::exmap seeds_;
    std::map<size_t, GiNaC::ex> node_cache_;
  };

  // Truncated Taylor series along a curve t -> inputs(t): input s has the
  // coefficients seeds[s] = [s_1, ..., s_K] (s_0 is s itself, absent inputs
  // are constant). Memoises the series of nodes.
  class Series {
   public:
    Series(std::map<GiNaC::ex, std::vector<GiNaC::ex>, GiNaC::ex_is_less> seeds, int order)
        : seeds_(std::move(seeds)), order_(order) {}
    int order() const { return order_; }

   private:
    friend class Dag;
    std::map<GiNaC::ex, std::vector<GiNaC::ex>, GiNaC::ex_is_less> seeds_;
    int order_;
    std::map<size_t, std::vector<GiNaC::ex>> node_cache_;
  };

  // Coefficients [e_0 = e, e_1, ..., e_K] of e(t) = Σ e_k t^k along `s`
  // (so d^k e/dt^k = k! e_k), each added to the DAG. One pass through the
  // straight-line program carries all K orders (the Cauchy product for ×,
  // the usual recurrences for powers, sin, cos, exp), where differentiating
  // K times would differentiate the derivative's own, larger program.
  // Throws std::domain_error for a function it has no recurrence for.
  std::vector<GiNaC::ex> Taylor(const GiNaC::ex& e, Series& s);

  // Total derivative of `e` along `dir`: Σ_s ∂e/∂s · ṡ over the symbols s of
  // e, where ṡ is the seed for inputs and the (recursively built) derivative
  // node for nodes. The result is added to the DAG.
  GiNaC::ex Derivative(const GiNaC::ex& e, Direction& dir);

  // `e` with the inputs in `subs` replaced (e.g. q -> q_d to evaluate the
  // regressor at the desired trajectory). Nodes that depend on a replaced
  // input are rebuilt as new nodes, the rest are shared; `memo` caches the
  // rebuilt nodes across calls with the same `subs`.
  GiNaC::ex Substitute(const GiNaC::ex& e, const GiNaC::exmap& subs, std::map<size_t, GiNaC::ex>& memo);

  // Records that node `node` has derivative `value` along `dir` (used after
  // proving a derivative equal to `value`, e.g. an exact cancellation).
  void SetDerivative(Direction& dir, const GiNaC::ex& node, const GiNaC::ex& value) const {
    dir.node_cache_[Index(node)] = value;
  }

  // Symbols of `e` in a deterministic order: nodes by index, then inputs by name.
  std::vector<GiNaC::symbol> SymbolsOf(const GiNaC::ex& e) const;

  // Indices of the nodes `roots` depend on, ascending.
  std::vector<size_t> Reachable(const std::vector<GiNaC::ex>& roots) const;

  // `e` with every node replaced by its definition, recursively (only for
  // checks on small expressions: this is the swelling the DAG avoids).
  GiNaC::ex Expand(const GiNaC::ex& e) const;

  // Numeric value of `e` with inputs substituted by `values` (exact numbers or
  // floats); node values are memoised in `cache`.
  GiNaC::ex Evaluate(const GiNaC::ex& e, const GiNaC::exmap& values, std::map<size_t, GiNaC::ex>& cache) const;

 private:
  std::vector<GiNaC::ex> SeriesOf(const GiNaC::ex& e, Series& s);

  std::vector<GiNaC::symbol> symbols_;
  std::vector<GiNaC::ex> definitions_;
  std::map<GiNaC::ex, size_t, GiNaC::ex_is_less> index_of_symbol_;
  std::map<GiNaC::ex, size_t, GiNaC::ex_is_less> index_of_definition_;
};

}  // namespace rlfj::codegen

#endif  // RLFJ_CODEGEN_DAG_H_
