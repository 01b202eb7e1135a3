#include "codegen/dag.h"

#include <algorithm>
#include <set>
#include <sstream>
#include <stdexcept>

namespace rlfj::codegen {
namespace {

bool IsTrivial(const GiNaC::ex& e) {
  if (GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::symbol>(e) || GiNaC::is_a<GiNaC::constant>(e))
    return true;
  return GiNaC::is_a<GiNaC::mul>(e) && e.nops() == 2 &&
         ((GiNaC::is_a<GiNaC::numeric>(e.op(0)) && GiNaC::is_a<GiNaC::symbol>(e.op(1))) ||
          (GiNaC::is_a<GiNaC::numeric>(e.op(1)) && GiNaC::is_a<GiNaC::symbol>(e.op(0))));
}

void CollectSymbols(const GiNaC::ex& e, std::set<GiNaC::ex, GiNaC::ex_is_less>& out) {
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    out.insert(e);
    return;
  }
  for (size_t i = 0; i < e.nops(); ++i) CollectSymbols(e.op(i), out);
}

}  // namespace

std::string ToString(const GiNaC::ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

GiNaC::ex Dag::Add(const GiNaC::ex& e) {
  if (IsTrivial(e)) return e;
  auto it = index_of_definition_.find(e);
  if (it != index_of_definition_.end()) return symbols_[it->second];
  const size_t i = symbols_.size();
  symbols_.emplace_back("n" + std::to_string(i));
  definitions_.push_back(e);
  index_of_symbol_.emplace(symbols_.back(), i);
  index_of_definition_.emplace(e, i);
  return symbols_.back();
}

bool Dag::IsNode(const GiNaC::ex& e) const { return index_of_symbol_.count(e) != 0; }

size_t Dag::Index(const GiNaC::ex& e) const { return index_of_symbol_.at(e); }

std::vector<GiNaC::symbol> Dag::SymbolsOf(const GiNaC::ex& e) const {
  std::set<GiNaC::ex, GiNaC::ex_is_less> found;
  CollectSymbols(e, found);
  // Sort keys looked up once per symbol, not once per comparison.
  struct Keyed {
    bool input;
    size_t index;
    std::string name;
    GiNaC::symbol s;
  };
  std::vector<Keyed> keyed;
  keyed.reserve(found.size());
  for (const auto& e : found) {
    const GiNaC::symbol& s = GiNaC::ex_to<GiNaC::symbol>(e);
    const auto it = index_of_symbol_.find(e);
    if (it != index_of_symbol_.end())
      keyed.push_back({false, it->second, {}, s});
    else
      keyed.push_back({true, 0, s.get_name(), s});
  }
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    if (a.input != b.input) return b.input;
    return a.input ? a.name < b.name : a.index < b.index;
  });
  std::vector<GiNaC::symbol> syms;
  syms.reserve(keyed.size());
  for (const auto& k : keyed) syms.push_back(k.s);
  return syms;
}

GiNaC::ex Dag::Derivative(const GiNaC::ex& e, Direction& dir) {
  GiNaC::ex sum = 0;
  for (const GiNaC::symbol& s : SymbolsOf(e)) {
    GiNaC::ex ds;
    if (IsNode(s)) {
      const size_t i = Index(s);
      auto it = dir.node_cache_.find(i);
      if (it == dir.node_cache_.end()) {
        const GiNaC::ex def = definitions_[i];  // a copy: Derivative() grows definitions_
        const GiNaC::ex d = Derivative(def, dir);
        it = dir.node_cache_.emplace(i, d).first;
      }
      ds = it->second;
    } else {
      auto it = dir.seeds_.find(s);
      if (it == dir.seeds_.end()) continue;
      ds = it->second;
    }
    if (ds.is_zero()) continue;
    sum += e.diff(s) * ds;
  }
  return Add(sum);
}

namespace {

using Coefficients = std::vector<GiNaC::ex>;

bool Constant(const Coefficients& c) {
  for (size_t k = 1; k < c.size(); ++k)
    if (!c[k].is_zero()) return false;
  return true;
}

// (a b)_k = Σ_j a_j b_{k−j}, truncated at the order of a.
Coefficients Cauchy(const Coefficients& a, const Coefficients& b) {
  Coefficients c(a.size(), GiNaC::ex(0));
  for (size_t k = 0; k < a.size(); ++k)
    for (size_t j = 0; j <= k; ++j) c[k] += a[j] * b[k - j];
  return c;
}

}  // namespace

std::vector<GiNaC::ex> Dag::Taylor(const GiNaC::ex& e, Series& s) {
  Coefficients c = SeriesOf(e, s);
  c[0] = e;
  for (size_t k = 1; k < c.size(); ++k) c[k] = Add(c[k]);
  return c;
}

std::vector<GiNaC::ex> Dag::SeriesOf(const GiNaC::ex& e, Series& s) {
  const size_t K = static_cast<size_t>(s.order_);
  Coefficients c(K + 1, GiNaC::ex(0));
  c[0] = e;
  if (GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::constant>(e)) return c;
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    if (IsNode(e)) {
      const size_t i = Index(e);
      auto it = s.node_cache_.find(i);
      if (it == s.node_cache_.end()) {
        const GiNaC::ex def = definitions_[i];  // a copy: Taylor() grows definitions_
        Coefficients d = SeriesOf(def, s);
        d[0] = e;
        for (size_t k = 1; k <= K; ++k) d[k] = Add(d[k]);
        it = s.node_cache_.emplace(i, std::move(d)).first;
      }
      return it->second;
    }
    auto it = s.seeds_.find(e);
    if (it != s.seeds_.end())
      for (size_t k = 1; k <= K && k <= it->second.size(); ++k) c[k] = it->second[k - 1];
    return c;
  }
  if (GiNaC::is_a<GiNaC::add>(e)) {
    for (size_t i = 0; i < e.nops(); ++i) {
      const Coefficients t = SeriesOf(e.op(i), s);
      for (size_t k = 1; k <= K; ++k) c[k] += t[k];
    }
    return c;
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    Coefficients p = SeriesOf(e.op(0), s);
    for (size_t i = 1; i < e.nops(); ++i) {
      const Coefficients f = SeriesOf(e.op(i), s);
      if (Constant(f))
        for (auto& x : p) x *= f[0];
      else
        p = Cauchy(p, f);
    }
    p[0] = e;
    return p;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    const Coefficients x = SeriesOf(e.op(0), s);
    if (Constant(x)) return c;
    const GiNaC::ex r = e.op(1);
    if (GiNaC::is_a<GiNaC::numeric>(r) && GiNaC::ex_to<GiNaC::numeric>(r).is_pos_integer()) {
      Coefficients p = x;
      for (int k = 1; k < GiNaC::ex_to<GiNaC::numeric>(r).to_int(); ++k) p = Cauchy(p, x);
      p[0] = e;
      return p;
    }
    if (!GiNaC::is_a<GiNaC::numeric>(r)) throw std::domain_error("Taylor: power with a symbolic exponent");
    // y = x^r: k x_0 y_k = Σ_{j=1..k} (r j − (k − j)) x_j y_{k−j}.
    for (size_t k = 1; k <= K; ++k) {
      GiNaC::ex acc = 0;
      for (size_t j = 1; j <= k; ++j)
        acc += (r * static_cast<int>(j) - static_cast<int>(k - j)) * x[j] * c[k - j];
      c[k] = Add(acc / (static_cast<int>(k) * x[0]));
    }
    return c;
  }
  if (GiNaC::is_a<GiNaC::function>(e) && e.nops() == 1) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    const Coefficients u = SeriesOf(e.op(0), s);
    if (Constant(u)) return c;
    if (name == "sin" || name == "cos") {
      // s_k = (1/k) Σ j u_j c_{k−j},  c_k = −(1/k) Σ j u_j s_{k−j}.
      Coefficients sn(K + 1), cs(K + 1);
      sn[0] = GiNaC::sin(e.op(0));
      cs[0] = GiNaC::cos(e.op(0));
      for (size_t k = 1; k <= K; ++k) {
        GiNaC::ex a = 0, b = 0;
        for (size_t j = 1; j <= k; ++j) {
          a += static_cast<int>(j) * u[j] * cs[k - j];
          b -= static_cast<int>(j) * u[j] * sn[k - j];
        }
        sn[k] = Add(a / static_cast<int>(k));
        cs[k] = Add(b / static_cast<int>(k));
      }
      Coefficients& out = name == "sin" ? sn : cs;
      out[0] = e;
      return out;
    }
    if (name == "exp") {
      // y_k = (1/k) Σ j u_j y_{k−j}.
      for (size_t k = 1; k <= K; ++k) {
        GiNaC::ex a = 0;
        for (size_t j = 1; j <= k; ++j) a += static_cast<int>(j) * u[j] * c[k - j];
        c[k] = Add(a / static_cast<int>(k));
      }
      return c;
    }
    throw std::domain_error("Taylor: no recurrence for '" + name + "'");
  }
  throw std::domain_error("Taylor: cannot expand '" + ToString(e) + "'");
}

GiNaC::ex Dag::Substitute(const GiNaC::ex& e, const GiNaC::exmap& subs, std::map<size_t, GiNaC::ex>& memo) {
  GiNaC::exmap m;
  for (const GiNaC::symbol& s : SymbolsOf(e)) {
    if (IsNode(s)) {
      const size_t i = Index(s);
      auto it = memo.find(i);
      if (it == memo.end()) {
        const GiNaC::ex def = definitions_[i];  // a copy: Add() grows definitions_
        const GiNaC::ex replaced = Substitute(def, subs, memo);
        it = memo.emplace(i, replaced.is_equal(def) ? GiNaC::ex(s) : Add(replaced)).first;
      }
      if (!it->second.is_equal(s)) m[s] = it->second;
    } else if (auto it = subs.find(s); it != subs.end()) {
      m[s] = it->second;
    }
  }
  return m.empty() ? e : e.subs(m, GiNaC::subs_options::no_pattern);
}

std::vector<size_t> Dag::Reachable(const std::vector<GiNaC::ex>& roots) const {
  std::vector<char> mark(symbols_.size(), 0);
  std::vector<size_t> stack;
  auto visit = [&](const GiNaC::ex& e) {
    std::set<GiNaC::ex, GiNaC::ex_is_less> found;
    CollectSymbols(e, found);
    for (const auto& s : found)
      if (IsNode(s) && !mark[Index(s)]) {
        mark[Index(s)] = 1;
        stack.push_back(Index(s));
      }
  };
  for (const auto& r : roots) visit(r);
  while (!stack.empty()) {
    const size_t i = stack.back();
    stack.pop_back();
    visit(definitions_[i]);
  }
  std::vector<size_t> out;
  for (size_t i = 0; i < mark.size(); ++i)
    if (mark[i]) out.push_back(i);
  return out;
}

GiNaC::ex Dag::Expand(const GiNaC::ex& e) const {
  GiNaC::exmap m;
  for (size_t i : Reachable({e})) m[symbols_[i]] = definitions_[i].subs(m, GiNaC::subs_options::no_pattern);
  return e.subs(m, GiNaC::subs_options::no_pattern);
}

GiNaC::ex Dag::Evaluate(const GiNaC::ex& e, const GiNaC::exmap& values,
                        std::map<size_t, GiNaC::ex>& cache) const {
  // Only the nodes not yet in `cache` are walked: callers evaluate many
  // entries of one DAG at one point, and re-walking every entry's full
  // reachable set made that quadratic.
  std::set<size_t> todo, cached;
  std::vector<size_t> stack;
  auto visit = [&](const GiNaC::ex& x) {
    std::set<GiNaC::ex, GiNaC::ex_is_less> found;
    CollectSymbols(x, found);
    for (const auto& s : found) {
      if (!IsNode(s)) continue;
      const size_t i = Index(s);
      if (cache.count(i))
        cached.insert(i);
      else if (todo.insert(i).second)
        stack.push_back(i);
    }
  };
  visit(e);
  while (!stack.empty()) {
    const size_t i = stack.back();
    stack.pop_back();
    visit(definitions_[i]);
  }
  GiNaC::exmap m = values;
  for (size_t i : cached) m[symbols_[i]] = cache.at(i);
  for (size_t i : todo) {  // ascending: a definition refers to earlier nodes only
    const GiNaC::ex v = GiNaC::evalf(definitions_[i].subs(m, GiNaC::subs_options::no_pattern));
    cache.emplace(i, v);
    m[symbols_[i]] = v;
  }
  return GiNaC::evalf(e.subs(m, GiNaC::subs_options::no_pattern));
}

}  // namespace rlfj::codegen
