#include "codegen/emitter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

namespace rlfj::codegen {
namespace {

using GiNaC::ex;
using GiNaC::numeric;

std::string Exact(const numeric& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// FNV-1a, for a structural sort key that is the same on every run.
struct Hasher {
  uint64_t h = 1469598103934665603ull;
  void Bytes(const std::string& s) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0xff) * 1099511628211ull;
  }
  void Word(uint64_t w) { Bytes(std::to_string(w)); }
};

// Canonical expression graph. Every value is carried as coefficient × node,
// so numeric factors and signs never sit inside a node.
struct Node {
  enum Kind { kLeaf, kAdd, kMul, kFunc } kind = kLeaf;
  std::string text;                              // leaf: C++ text; func: name
  numeric constant = 0;                          // add: constant term; mul: coefficient
  std::vector<std::pair<numeric, int>> terms;    // add: coefficient × child
  std::vector<std::pair<int, int>> factors;      // mul: child ^ exponent
  std::vector<int> args;                         // func
  uint64_t key = 0;                              // structural sort key
};

struct Scaled {
  numeric coef;
  int id;  // -1: the value is just `coef`
};

class Canonicalizer {
 public:
  Canonicalizer(const Dag& dag, bool factor_common) : dag_(dag), factor_common_(factor_common) {}

  // The inputs of the function whose expressions are converted next (one
  // graph can hold several functions; a symbol has the same text in each).
  void SetInputs(const std::vector<std::pair<GiNaC::symbol, std::string>>& inputs) {
    inputs_.clear();
    for (const auto& [s, text] : inputs) inputs_.emplace(s, text);
  }

  Scaled Convert(const ex& e) {
    if (GiNaC::is_a<numeric>(e)) {
      const numeric& v = GiNaC::ex_to<numeric>(e);
      if (v.is_rational()) return {v, -1};
      if (!v.is_real()) throw std::runtime_error("emitter: complex constant " + ToString(e));
      return {1, Leaf(DoubleLiteral(v.to_double()))};
    }
    if (GiNaC::is_a<GiNaC::symbol>(e)) {
      if (dag_.IsNode(e)) {
        const size_t i = dag_.Index(e);
        auto it = node_memo_.find(i);
        if (it == node_memo_.end()) it = node_memo_.emplace(i, Convert(dag_.Definition(i))).first;
        return it->second;
      }
      auto it = inputs_.find(e);
      if (it == inputs_.end())
        throw std::runtime_error("emitter: symbol '" + ToString(e) + "' is not an input of this function");
      return {1, Leaf(it->second)};
    }
    if (GiNaC::is_a<GiNaC::constant>(e)) return {1, Leaf(DoubleLiteral(GiNaC::ex_to<numeric>(GiNaC::evalf(e)).to_double()))};
    if (GiNaC::is_a<GiNaC::add>(e)) return ConvertAdd(e);
    if (GiNaC::is_a<GiNaC::mul>(e) || GiNaC::is_a<GiNaC::power>(e)) return ConvertMul(e);
    if (GiNaC::is_a<GiNaC::function>(e)) return ConvertFunc(e);
    throw std::runtime_error("emitter: cannot emit '" + ToString(e) + "'");
  }

  int Materialize(const Scaled& s) {
    if (s.id < 0) return Leaf(DoubleLiteral(s.coef.to_double()));
    if (s.coef == 1) return s.id;
    Node n;
    n.kind = Node::kMul;
    n.constant = s.coef;
    n.factors = {{s.id, 1}};
    return Intern(std::move(n));
  }

  const Node& node(int id) const { return nodes_[id]; }
  size_t size() const { return nodes_.size(); }

  // A node that sharing reduced to exactly one other (1·x as a sum or a
  // product) stands for that node.
  int Resolve(int id) const {
    for (;;) {
      const Node& n = nodes_[id];
      if (n.kind == Node::kAdd && n.constant.is_zero() && n.terms.size() == 1 && n.terms[0].first == 1)
        id = n.terms[0].second;
      else if (n.kind == Node::kMul && n.constant == 1 && n.factors.size() == 1 && n.factors[0].second == 1)
        id = n.factors[0].first;
      else
        return id;
    }
  }

  // Shares partial products and sums across every node reachable from
  // `roots`: a pair of factors a·b, or of terms a + r·b, that occurs in two or
  // more nodes becomes a node of its own, computed once (e.g. q̇1 q̇2 of
  // q̇1 q̇2 c2 c3 and q̇1 q̇2 s2 s3; the partial sum s2 c3 + c2 s3 of several
  // sums). Each shared occurrence saves one operation and the new node costs
  // one. Greedy in rounds, the most frequent pair first; pairs are ranked by
  // structural keys, so the result is the same on every run.
  void SharePairs(const std::vector<int>& roots) {
    ShareReciprocals(roots);
    for (;;) {
      std::vector<std::pair<PairId, int>> occurrences;  // (pair, host)
      for (int id : Reachable(roots)) ForEachPair(id, [&](const PairId& p) { occurrences.emplace_back(p, id); });
      std::sort(occurrences.begin(), occurrences.end());
      struct Candidate {
        size_t begin, end;  // its hosts in `occurrences`
      };
      std::vector<Candidate> ranked;
      for (size_t i = 0, j; i < occurrences.size(); i = j) {
        for (j = i + 1; j < occurrences.size() && !(occurrences[i].first < occurrences[j].first); ++j) {
        }
        if (j - i >= 2) ranked.push_back({i, j});
      }
      std::sort(ranked.begin(), ranked.end(), [&](const Candidate& x, const Candidate& y) {
        if (x.end - x.begin != y.end - y.begin) return x.end - x.begin > y.end - y.begin;
        return RankLess(occurrences[x.begin].first, occurrences[y.begin].first);
      });
      bool changed = false;
      std::vector<int> still;
      for (const Candidate& c : ranked) {
        const PairId& p = occurrences[c.begin].first;
        still.clear();  // an earlier pair of this round may have taken an operand
        for (size_t k = c.begin; k < c.end; ++k)
          if (Contains(occurrences[k].second, p)) still.push_back(occurrences[k].second);
        if (still.size() < 2) continue;
        const int shared = PairNode(p);
        for (int id : still)
          if (id != shared) Replace(id, p, shared);
        changed = true;
      }
      if (!changed) break;
    }
    MergeResolved(roots);
  }

 private:
  // A denominator d of two or more products becomes one node 1/d that they
  // multiply by: one division instead of one per product (a division costs
  // several multiplications' time; the flop count is one more).
  void ShareReciprocals(const std::vector<int>& roots) {
    std::map<int, std::vector<int>> hosts;  // d -> products dividing by it
    for (int id : Reachable(roots)) {
      const Node& n = nodes_[id];
      if (n.kind != Node::kMul) continue;
      for (const auto& [child, k] : n.factors)
        if (k < 0) hosts[child].push_back(id);
    }
    for (const auto& [d, where] : hosts) {
      if (where.size() < 2) continue;
      Node r;
      r.kind = Node::kMul;
      r.constant = 1;
      r.factors = {{d, -1}};
      const int reciprocal = Intern(std::move(r));
      for (int id : where) {
        if (id == reciprocal) continue;
        Mutate(id, [&](Node& n) {
          std::map<int, int> exps;  // merged, should the product hold 1/d already
          for (const auto& [child, k] : n.factors) exps[child == d ? reciprocal : child] += child == d ? -k : k;
          n.factors.clear();
          for (const auto& [child, k] : exps)
            if (k != 0) n.factors.emplace_back(child, k);
          SortFactors(n);
          if (n.factors.empty()) MakeConstantLeaf(n);
        });
      }
    }
  }

  // a·b (ratio 0; a == b for a²) or a + ratio·b, children ordered by Less.
  struct PairId {
    Node::Kind kind;
    int a, b;
    numeric ratio;  // sum: a + ratio·b
    bool operator<(const PairId& o) const {
      if (std::tie(kind, a, b) != std::tie(o.kind, o.a, o.b)) return std::tie(kind, a, b) < std::tie(o.kind, o.a, o.b);
      return ratio.compare(o.ratio) < 0;
    }
  };
  bool RankLess(const PairId& x, const PairId& y) const {
    const auto kx = std::make_tuple(x.kind, nodes_[x.a].key, nodes_[x.b].key);
    const auto ky = std::make_tuple(y.kind, nodes_[y.a].key, nodes_[y.b].key);
    if (kx != ky) return kx < ky;
    return x.ratio.compare(y.ratio) < 0;
  }

  std::vector<int> Reachable(const std::vector<int>& roots) const {
    std::vector<char> seen(nodes_.size(), 0);
    std::vector<int> out, stack(roots);
    while (!stack.empty()) {
      const int id = stack.back();
      stack.pop_back();
      if (id < 0 || seen[id]) continue;
      seen[id] = 1;
      out.push_back(id);
      const Node& n = nodes_[id];
      for (const auto& t : n.terms) stack.push_back(t.second);
      for (const auto& f : n.factors) stack.push_back(f.first);
      for (int a : n.args) stack.push_back(a);
    }
    return out;
  }

  // x + ratio·y (a product: x·y, ratio 0) with its operands in canonical order.
  PairId MakePair(Node::Kind kind, int x, int y, numeric ratio) const {
    if (Less(y, x)) {
      std::swap(x, y);
      if (kind == Node::kAdd) ratio = ratio.inverse();
    }
    return {kind, x, y, ratio};
  }

  template <typename F>
  void ForEachPair(int id, F&& emit) const {
    const Node& n = nodes_[id];
    if (n.kind == Node::kMul) {
      for (size_t i = 0; i < n.factors.size(); ++i) {
        const auto& [x, kx] = n.factors[i];
        if (kx <= 0) continue;
        if (kx >= 2) emit(PairId{Node::kMul, x, x, 0});
        for (size_t j = i + 1; j < n.factors.size(); ++j)
          if (n.factors[j].second > 0) emit(MakePair(Node::kMul, x, n.factors[j].first, 0));
      }
    } else if (n.kind == Node::kAdd) {
      for (size_t i = 0; i < n.terms.size(); ++i)
        for (size_t j = i + 1; j < n.terms.size(); ++j) {
          emit(MakePair(Node::kAdd, n.terms[i].second, n.terms[j].second, n.terms[j].first / n.terms[i].first));
        }
    }
  }

  bool Contains(int id, const PairId& p) const {
    const Node& n = nodes_[id];
    if (n.kind != p.kind) return false;
    if (n.kind == Node::kMul) {
      int ka = 0, kb = 0;
      for (const auto& [child, k] : n.factors) {
        if (child == p.a) ka = k;
        if (child == p.b) kb = k;
      }
      return p.a == p.b ? ka >= 2 : ka > 0 && kb > 0;
    }
    const numeric *ca = nullptr, *cb = nullptr;
    for (const auto& [c, child] : n.terms) {
      if (child == p.a) ca = &c;
      if (child == p.b) cb = &c;
    }
    return ca && cb && *cb / *ca == p.ratio;
  }

  int PairNode(const PairId& p) {
    Node n;
    n.kind = p.kind;
    if (p.kind == Node::kMul) {
      n.constant = 1;
      if (p.a == p.b)
        n.factors = {{p.a, 2}};
      else
        n.factors = {{p.a, 1}, {p.b, 1}};
    } else {
      n.constant = 0;
      n.terms = {{1, p.a}, {p.ratio, p.b}};
    }
    return Intern(std::move(n));
  }

  // Changes node `id` in place and keeps the intern table true: its old
  // structure is forgotten (a later Intern must not return it for a value it
  // no longer has) and its new one registered; if another node already has
  // the new structure, this one becomes 1·that node.
  template <typename F>
  void Mutate(int id, F&& change) {
    const auto old = intern_.find(Signature(nodes_[id]));
    if (old != intern_.end() && old->second == id) intern_.erase(old);
    change(nodes_[id]);
    Node& n = nodes_[id];
    const auto [it, inserted] = intern_.emplace(Signature(n), id);
    if (inserted || it->second == id) return;
    if (n.kind == Node::kMul) {
      n.constant = 1;
      n.factors = {{it->second, 1}};
    } else if (n.kind == Node::kAdd) {
      n.constant = 0;
      n.terms = {{1, it->second}};
    }
  }

  // Node `id` with pair `p` replaced by node `shared`.
  void Replace(int id, const PairId& p, int shared) {
    Mutate(id, [&](Node& n) { ReplaceIn(n, p, shared); });
  }
  void ReplaceIn(Node& n, const PairId& p, int shared) const {
    if (n.kind == Node::kMul) {
      std::map<int, int> exps(n.factors.begin(), n.factors.end());
      exps[p.a] -= 1;
      exps[p.b] -= 1;
      exps[shared] += 1;
      n.factors.clear();
      for (const auto& [child, k] : exps)
        if (k != 0) n.factors.emplace_back(child, k);
      SortFactors(n);
      if (n.factors.empty()) MakeConstantLeaf(n);
    } else {
      numeric c = 0;
      std::vector<std::pair<numeric, int>> rest;
      for (const auto& t : n.terms) {
        if (t.second == p.a)
          c = t.first;
        else if (t.second != p.b)
          rest.push_back(t);
      }
      // `shared` may be a term already (a + b + (a + b)): one term, summed.
      const auto same = std::find_if(rest.begin(), rest.end(), [&](const auto& t) { return t.second == shared; });
      if (same == rest.end())
        rest.emplace_back(c, shared);
      else if ((same->first += c).is_zero())
        rest.erase(same);
      n.terms = std::move(rest);
      SortTerms(n);
      if (n.terms.empty()) MakeConstantLeaf(n);
    }
  }

  // After sharing, two children of a node can stand for the same node
  // (x − x where x was reached by two routes): their coefficients or
  // exponents are merged. The last change: nothing is interned after it.
  void MergeResolved(const std::vector<int>& roots) {
    for (int id : Reachable(roots)) {
      Node& n = nodes_[id];
      if (Resolve(id) != id) continue;
      if (n.kind == Node::kAdd) {
        std::map<int, numeric> coef;
        for (const auto& [c, child] : n.terms) coef[Resolve(child)] += c;
        if (coef.size() == n.terms.size()) continue;
        n.terms.clear();
        for (const auto& [child, c] : coef)
          if (!c.is_zero()) n.terms.emplace_back(c, child);
        SortTerms(n);
        if (n.terms.empty()) MakeConstantLeaf(n);
      } else if (n.kind == Node::kMul) {
        std::map<int, int> exps;
        for (const auto& [child, k] : n.factors) exps[Resolve(child)] += k;
        if (exps.size() == n.factors.size()) continue;
        n.factors.clear();
        for (const auto& [child, k] : exps)
          if (k != 0) n.factors.emplace_back(child, k);
        SortFactors(n);
        if (n.factors.empty()) MakeConstantLeaf(n);
      }
    }
  }

  void SortTerms(Node& n) const {
    std::sort(n.terms.begin(), n.terms.end(), [&](const auto& x, const auto& y) { return Less(x.second, y.second); });
  }
  void SortFactors(Node& n) const {
    std::sort(n.factors.begin(), n.factors.end(), [&](const auto& x, const auto& y) { return Less(x.first, y.first); });
  }

  static void MakeConstantLeaf(Node& n) {
    n.kind = Node::kLeaf;
    n.text = DoubleLiteral(n.constant.to_double());
    n.terms.clear();
    n.factors.clear();
  }

  int Leaf(const std::string& text) {
    Node n;
    n.kind = Node::kLeaf;
    n.text = text;
    return Intern(std::move(n));
  }

  bool Less(int a, int b) const {
    const Node &x = nodes_[a], &y = nodes_[b];
    if ((x.kind == Node::kLeaf) != (y.kind == Node::kLeaf)) return x.kind == Node::kLeaf;
    if (x.kind == Node::kLeaf) return x.text < y.text;
    if (x.key != y.key) return x.key < y.key;
    return false;
  }

  // Structural identity of a node over its children's ids.
  static std::string Signature(const Node& n) {
    std::string id = std::to_string(n.kind) + "|" + n.text + "|" + Exact(n.constant);
    for (const auto& [c, child] : n.terms) id += "|" + Exact(c) + "*" + std::to_string(child);
    for (const auto& [child, k] : n.factors) id += "|" + std::to_string(child) + "^" + std::to_string(k);
    for (int a : n.args) id += "|" + std::to_string(a);
    return id;
  }

  int Intern(Node n) {
    const std::string id = Signature(n);
    auto it = intern_.find(id);
    if (it != intern_.end()) return it->second;
    Hasher h;
    h.Bytes(std::to_string(n.kind) + "|" + n.text + "|" + Exact(n.constant));
    for (const auto& [c, child] : n.terms) {
      h.Bytes(Exact(c));
      h.Word(nodes_[child].key);
    }
    for (const auto& [child, k] : n.factors) {
      h.Word(nodes_[child].key);
      h.Word(static_cast<uint64_t>(k));
    }
    for (int a : n.args) h.Word(nodes_[a].key);
    n.key = h.h;
    nodes_.push_back(std::move(n));
    intern_.emplace(id, static_cast<int>(nodes_.size() - 1));
    return static_cast<int>(nodes_.size() - 1);
  }

  Scaled ConvertAdd(const ex& e) {
    numeric constant = 0;
    std::map<int, numeric> coef;
    for (size_t i = 0; i < e.nops(); ++i) {
      const Scaled s = Convert(e.op(i));
      if (s.id < 0) {
        constant += s.coef;
        continue;
      }
      const Node& n = nodes_[s.id];
      if (n.kind == Node::kAdd) {  // flatten a nested sum
        constant += s.coef * n.constant;
        for (const auto& [c, child] : n.terms) coef[child] += s.coef * c;
      } else {
        coef[s.id] += s.coef;
      }
    }
    std::vector<std::pair<numeric, int>> terms;
    for (const auto& [child, c] : coef)
      if (!c.is_zero()) terms.emplace_back(c, child);
    return MakeAdd(constant, std::move(terms));
  }

  // constant + Σ c·child in canonical form. Terms whose coefficients agree up
  // to sign are factored, c·a − c·b + c·d = c·(a − b + d): one product for
  // the group instead of one per term (grouped parameter combinations such as
  // 0.4318·(m3 + m4 + m5 + m6) are where this counts).
  Scaled MakeAdd(const numeric& constant, std::vector<std::pair<numeric, int>> terms) {
    if (terms.empty()) return {constant, -1};
    if (terms.size() == 1 && constant.is_zero()) return {terms[0].first, terms[0].second};
    if (factor_common_ && constant.is_zero()) {
      const Scaled f = FactorCommon(terms);
      if (f.id >= 0) return f;
    }
    std::sort(terms.begin(), terms.end(), [&](const auto& a, const auto& b) { return Less(a.second, b.second); });
    std::vector<std::pair<numeric, int>> factored;
    std::vector<char> used(terms.size(), 0);
    for (size_t a = 0; a < terms.size(); ++a) {
      if (used[a]) continue;
      const numeric k = GiNaC::abs(terms[a].first);
      std::vector<std::pair<numeric, int>> group{{terms[a].first / k, terms[a].second}};
      if (k != 1)
        for (size_t b = a + 1; b < terms.size(); ++b)
          if (!used[b] && GiNaC::abs(terms[b].first) == k) {
            used[b] = 1;
            group.emplace_back(terms[b].first / k, terms[b].second);
          }
      if (group.size() == 1) {
        factored.push_back(terms[a]);
        continue;
      }
      const Scaled inner = MakeAdd(0, std::move(group));
      factored.emplace_back(k * inner.coef, inner.id);
    }
    if (factored.size() == 1 && constant.is_zero()) return {factored[0].first, factored[0].second};
    if (factored.size() != terms.size())
      std::sort(factored.begin(), factored.end(), [&](const auto& a, const auto& b) { return Less(a.second, b.second); });
    // Sign convention: the leading term's coefficient is positive.
    const numeric sign = factored[0].first.is_negative() ? numeric(-1) : numeric(1);
    Node n;
    n.kind = Node::kAdd;
    n.constant = sign * constant;
    for (auto& [c, child] : factored) n.terms.emplace_back(sign * c, child);
    return {sign, Intern(std::move(n))};
  }

  Scaled ConvertMul(const ex& e) {
    numeric coef = 1;
    std::map<int, int> exps;
    auto factor = [&](const ex& base, const ex& exponent) {
      if (!GiNaC::is_a<numeric>(exponent) || !GiNaC::ex_to<numeric>(exponent).is_integer()) {
        const Scaled s = ConvertPow(base, exponent);
        coef *= s.coef;
        if (s.id >= 0) exps[s.id] += 1;
        return;
      }
      const int k = GiNaC::ex_to<numeric>(exponent).to_int();
      const Scaled b = Convert(base);
      coef *= b.coef.power(numeric(k));
      if (b.id < 0) return;
      const Node& n = nodes_[b.id];
      if (n.kind == Node::kMul && n.constant == 1) {
        for (const auto& [child, kk] : n.factors) exps[child] += kk * k;
      } else {
        exps[b.id] += k;
      }
    };
    if (GiNaC::is_a<GiNaC::power>(e)) {
      factor(e.op(0), e.op(1));
    } else {
      for (size_t i = 0; i < e.nops(); ++i) {
        const ex f = e.op(i);
        if (GiNaC::is_a<GiNaC::power>(f))
          factor(f.op(0), f.op(1));
        else
          factor(f, 1);
      }
    }
    return MakeMul(coef, exps);
  }

  // coef × Π child^k in canonical form.
  Scaled MakeMul(const numeric& coef, const std::map<int, int>& exps) {
    std::vector<std::pair<int, int>> factors;
    for (const auto& [child, k] : exps)
      if (k != 0) factors.emplace_back(child, k);
    if (coef.is_zero()) return {0, -1};
    if (factors.empty()) return {coef, -1};
    if (factors.size() == 1 && factors[0].second == 1) return {coef, factors[0].first};
    std::sort(factors.begin(), factors.end(), [&](const auto& a, const auto& b) { return Less(a.first, b.first); });
    Node n;
    n.kind = Node::kMul;
    n.constant = 1;
    n.factors = std::move(factors);
    return {coef, Intern(std::move(n))};
  }

  // Child `id` as a product child^k (a leaf, sum or function is itself^1).
  std::map<int, int> FactorsOf(int id) const {
    const Node& n = nodes_[id];
    std::map<int, int> f;
    if (n.kind == Node::kMul && n.constant == 1)
      for (const auto& [child, k] : n.factors) f[child] += k;
    else
      f[id] = 1;
    return f;
  }

  // Σ c·child with a factor common to every term taken out,
  // a·x + a·y = a·(x + y): one product for the sum instead of one per term,
  // and the inner sum (e.g. sin q2 cos q3 + cos q2 sin q3 = sin(q2 + q3) of
  // parallel joints) becomes one node shared wherever it recurs. Returns
  // id −1 when the terms have no common factor.
  Scaled FactorCommon(const std::vector<std::pair<numeric, int>>& terms) {
    std::map<int, int> common = FactorsOf(terms[0].second);
    for (size_t a = 1; a < terms.size() && !common.empty(); ++a) {
      const std::map<int, int> f = FactorsOf(terms[a].second);
      for (auto it = common.begin(); it != common.end();) {
        const auto j = f.find(it->first);
        if (it->second <= 0 || j == f.end() || j->second <= 0) {
          it = common.erase(it);
        } else {
          it->second = std::min(it->second, j->second);
          ++it;
        }
      }
    }
    for (auto it = common.begin(); it != common.end();) it = it->second <= 0 ? common.erase(it) : std::next(it);
    if (common.empty()) return {0, -1};
    numeric rest_constant = 0;
    std::map<int, numeric> rest;
    for (const auto& [c, child] : terms) {
      std::map<int, int> f = FactorsOf(child);
      for (const auto& [x, k] : common) f[x] -= k;
      const Scaled q = MakeMul(c, f);
      if (q.id < 0)
        rest_constant += q.coef;
      else
        rest[q.id] += q.coef;
    }
    std::vector<std::pair<numeric, int>> rest_terms;
    for (const auto& [child, c] : rest)
      if (!c.is_zero()) rest_terms.emplace_back(c, child);
    const Scaled inner = MakeAdd(rest_constant, std::move(rest_terms));
    if (inner.id < 0) return MakeMul(inner.coef, common);
    std::map<int, int> product = common;
    for (const auto& [x, k] : FactorsOf(inner.id)) product[x] += k;
    return MakeMul(inner.coef, product);
  }

  Scaled ConvertPow(const ex& base, const ex& exponent) {
    const int b = Materialize(Convert(base));
    Node n;
    n.kind = Node::kFunc;
    if (exponent == GiNaC::numeric(1, 2)) {
      n.text = "sqrt";
      n.args = {b};
    } else {
      n.text = "pow";
      n.args = {b, Materialize(Convert(exponent))};
    }
    return {1, Intern(std::move(n))};
  }

  Scaled ConvertFunc(const ex& e) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    static const std::map<std::string, int> kParity = {{"sin", -1}, {"tan", -1}, {"sinh", -1}, {"tanh", -1},
                                                       {"cos", 1},  {"cosh", 1}, {"exp", 0},   {"log", 0},
                                                       {"abs", 1}};
    auto it = kParity.find(name);
    if (it == kParity.end()) throw std::runtime_error("emitter: function '" + name + "' is not supported");
    if (e.nops() != 1) throw std::runtime_error("emitter: '" + name + "' takes one argument");
    Scaled arg = Convert(e.op(0));
    if (arg.id < 0)  // a function of a number is a number
      return {1, Leaf(DoubleLiteral(GiNaC::ex_to<numeric>(GiNaC::evalf(e)).to_double()))};
    numeric sign = 1;
    if (arg.coef.is_negative() && it->second != 0) {
      arg.coef = -arg.coef;
      if (it->second < 0) sign = -1;
    }
    Node n;
    n.kind = Node::kFunc;
    n.text = name == "abs" ? "abs" : name;
    n.args = {Materialize(arg)};
    return {sign, Intern(std::move(n))};
  }

  const Dag& dag_;
  const bool factor_common_;
  std::map<ex, std::string, GiNaC::ex_is_less> inputs_;
  std::map<size_t, Scaled> node_memo_;
  std::vector<Node> nodes_;
  std::unordered_map<std::string, int> intern_;
};

class Printer {
 public:
  Printer(const Canonicalizer& c, std::ostringstream& body, EmitStats& stats) : c_(c), body_(body), stats_(stats) {}

  // −x left by sharing: printed as (−x), so its uses are x's.
  bool IsNegation(int id) const {
    const Node& n = c_.node(id);
    return n.kind == Node::kAdd && n.constant.is_zero() && n.terms.size() == 1 && n.terms[0].first == -1;
  }

  void CountUses(int id) {
    id = c_.Resolve(id);
    if (IsNegation(id)) return CountUses(c_.node(id).terms[0].second);
    if (uses_[id]++ > 0) return;
    const Node& n = c_.node(id);
    for (const auto& t : n.terms) CountUses(t.second);
    for (const auto& f : n.factors) CountUses(f.first);
    for (int a : n.args) CountUses(a);
  }

  // Text of node `id` as an operand; introduces a temporary when shared or long.
  std::string Operand(int id, bool force_temp = false) {
    id = c_.Resolve(id);
    auto done = name_.find(id);
    if (done != name_.end()) return done->second;
    const Node& n = c_.node(id);
    if (n.kind == Node::kLeaf) return n.text;
    if (IsNegation(id)) return "(-" + Operand(n.terms[0].second) + ")";
    std::string text = Text(n);
    if (force_temp || uses_[id] > 1 || text.size() > 160) {
      const std::string t = "t" + std::to_string(stats_.temporaries++);
      body_ << "  const Scalar " << t << " = " << text << ";\n";
      name_[id] = t;
      return t;
    }
    name_[id] = Wrap(n, text);
    return name_[id];
  }

  std::string Value(const Scaled& s) {
    if (s.id < 0) return "Scalar(" + DoubleLiteral(s.coef.to_double()) + ")";
    std::string x = Operand(s.id);
    if (s.coef == 1 && x.size() > 1 && x.front() == '(' && uses_[c_.Resolve(s.id)] == 1) x = x.substr(1, x.size() - 2);
    if (s.coef == 1) return x;
    if (s.coef == -1) return "-" + x;
    ++stats_.flops;
    return DoubleLiteral(s.coef.to_double()) + "*" + x;
  }

 private:
  // Operands of a product must not be sums unparenthesised.
  static std::string Wrap(const Node& n, const std::string& text) {
    return n.kind == Node::kAdd || n.kind == Node::kMul ? "(" + text + ")" : text;
  }

  std::string Power(int id, int k) {
    id = c_.Resolve(id);
    const std::string x = Operand(id, c_.node(id).kind != Node::kLeaf && k > 1);
    std::string s = x;
    for (int i = 1; i < k; ++i) s += "*" + x;
    stats_.flops += k - 1;
    return s;
  }

  std::string Text(const Node& n) {
    std::string s;
    switch (n.kind) {
      case Node::kLeaf:
        return n.text;
      case Node::kAdd: {
        bool first = true;
        for (const auto& [c, child] : n.terms) {
          const std::string x = Operand(child);
          const numeric a = GiNaC::abs(c);
          std::string term = a == 1 ? x : DoubleLiteral(a.to_double()) + "*" + x;
          if (a != 1) ++stats_.flops;
          if (first)
            s = (c.is_negative() ? "-" : "") + term;
          else {
            s += (c.is_negative() ? " - " : " + ") + term;
            ++stats_.flops;
          }
          first = false;
        }
        if (!n.constant.is_zero()) {
          s += (n.constant.is_negative() ? " - " : " + ") + DoubleLiteral(GiNaC::abs(n.constant).to_double());
          ++stats_.flops;
        }
        return s;
      }
      case Node::kMul: {
        std::string num, den;
        for (const auto& [child, k] : n.factors) {
          std::string& side = k > 0 ? num : den;
          if (!side.empty()) {
            side += "*";
            ++stats_.flops;
          }
          side += Power(child, std::abs(k));
        }
        if (n.constant != 1) {
          num = DoubleLiteral(n.constant.to_double()) + (num.empty() ? "" : "*" + num);
          if (num.find('*') != std::string::npos) ++stats_.flops;
        }
        if (den.empty()) return num;
        ++stats_.flops;
        const bool compound = den.find('*') != std::string::npos;
        return (num.empty() ? "1.0" : num) + "/" + (compound ? "(" + den + ")" : den);
      }
      case Node::kFunc: {
        ++stats_.flops;
        functions_used_.insert(n.text);
        s = n.text + "(";
        for (size_t i = 0; i < n.args.size(); ++i) s += (i ? ", " : "") + Operand(n.args[i]);
        return s + ")";
      }
    }
    return s;
  }

  const Canonicalizer& c_;
  std::ostringstream& body_;
  EmitStats& stats_;
  std::unordered_map<int, int> uses_;
  std::unordered_map<int, std::string> name_;

 public:
  std::set<std::string> functions_used_;
};

}  // namespace

std::string DoubleLiteral(double v) {
  // inf and nan are not C++ literals: a model with one is wrong, not emittable.
  if (!std::isfinite(v)) throw std::runtime_error("codegen: a constant of the model is not finite (inf or nan)");
  char buf[64];
  if (v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  // Shortest form that reads back to the same double.
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) {
      s = buf;
      break;
    }
  }
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

namespace {

// The functions of `group` from one canonical graph: an expression that two
// of them compute (u in a controller's `derivative` and `intermediates`) is
// computed by the same operations in both, so they agree to the last bit.
std::vector<std::string> EmitCppWith(const Dag& dag, const std::vector<EmitFunction>& group, bool factor_common,
                                     std::vector<EmitStats>* stats_out) {
  Canonicalizer canon(dag, factor_common);
  struct Converted {
    std::vector<Scaled> guards;
    std::vector<std::vector<Scaled>> outs;
  };
  std::vector<Converted> converted;
  std::vector<int> roots;
  for (const EmitFunction& f : group) {
    canon.SetInputs(f.inputs);
    Converted c;
    for (const auto& g : f.guards) c.guards.push_back(canon.Convert(g));
    for (const auto& o : f.outputs) {
      c.outs.emplace_back();
      for (const auto& e : o.values) c.outs.back().push_back(canon.Convert(e));
    }
    for (const auto& g : c.guards) roots.push_back(g.id);
    for (const auto& o : c.outs)
      for (const auto& v : o) roots.push_back(v.id);
    converted.push_back(std::move(c));
  }
  canon.SharePairs(roots);
  std::vector<std::string> texts;
  stats_out->assign(group.size(), EmitStats{});
  for (size_t fi = 0; fi < group.size(); ++fi) {
    const EmitFunction& f = group[fi];
    const auto& [guards, outs] = converted[fi];
    EmitStats& stats = (*stats_out)[fi];
    std::ostringstream body;
    Printer printer(canon, body, stats);
    for (const auto& g : guards)
      if (g.id >= 0) printer.CountUses(g.id);
    for (const auto& o : outs)
      for (const auto& v : o)
        if (v.id >= 0) printer.CountUses(v.id);
    for (size_t k = 0; k < guards.size(); ++k) {
      const std::string v = printer.Value(guards[k]);
      body << "  if (!detail::InOpenUnitInterval(" << v << ")) return " << k + 1 << ";\n";
    }
    for (size_t a = 0; a < outs.size(); ++a)
      for (size_t k = 0; k < outs[a].size(); ++k) {
        const std::string v = printer.Value(outs[a][k]);  // may emit temporaries first
        body << "  " << f.outputs[a].name << "[" << k << "] = " << v << ";\n";
      }
    if (!guards.empty()) body << "  return 0;\n";
    auto is_output = [&](const std::string& arg) {
      for (const auto& o : f.outputs)
        if (o.name == arg) return true;
      return false;
    };
    std::ostringstream out;
    out << "// " << f.doc << "\n";
    out << "template <typename Scalar>\n";
    out << "RLFJ_GENERATED_NOINLINE " << (guards.empty() ? "void " : "int ") << f.name << "(";
    for (size_t i = 0; i < f.args.size(); ++i)
      out << (i ? ", " : "") << (is_output(f.args[i]) ? "Scalar* " : "const Scalar* ") << f.args[i];
    out << ") {\n";
    // std:: overloads for double and std::complex; ceres::Jet's are found by ADL.
    for (const auto& fn : printer.functions_used_) out << "  using std::" << fn << ";\n";
    for (const auto& a : f.args)
      if (!is_output(a)) out << "  (void)" << a << ";\n";
    out << body.str() << "}\n";
    texts.push_back(out.str());
  }
  return texts;
}

}  // namespace

std::vector<std::string> EmitCppGroup(const Dag& dag, const std::vector<EmitFunction>& group,
                                      std::vector<EmitStats>* stats_out) {
  // Taking common factors out of sums saves a product per term but can split
  // a product that other sums share; both canonical forms are emitted and
  // the one with fewer flops in all is kept (the plain one on a tie).
  std::vector<EmitStats> plain, all;
  std::vector<std::string> a = EmitCppWith(dag, group, false, &plain);
  std::vector<std::string> b = EmitCppWith(dag, group, true, &all);
  const auto total = [](const std::vector<EmitStats>& v) {
    size_t flops = 0;
    for (const EmitStats& s : v) flops += s.flops;
    return flops;
  };
  const bool take_b = total(all) < total(plain);
  if (stats_out) *stats_out = take_b ? all : plain;
  return take_b ? b : a;
}

std::string EmitCpp(const Dag& dag, const EmitFunction& f, EmitStats* stats_out) {
  std::vector<EmitStats> stats;
  std::string text = EmitCppGroup(dag, {f}, &stats)[0];
  if (stats_out) *stats_out = stats[0];
  return text;
}

}  // namespace rlfj::codegen
