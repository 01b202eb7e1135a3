// The emitter's text against the mathematics: random expression sets, rich in
// the shared sums, products and denominators that the emitter regroups
// (codegen/emitter.cc, SharePairs), are emitted, the emitted straight-line
// C++ is interpreted here line by line, and every output is compared with
// GiNaC's 30-digit evaluation of the expression it came from; the same for
// the model functions and controllers of shipped robots. This checks the
// regrouping without compiling anything; the shipped robots' compiled code
// is checked against GiNaC in emitter_test (GeneratedVsGinac). (The random
// sets did not catch one regrouping bug that the robots did: a sum left with
// the same term twice. Both kinds stay.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "codegen/description.h"
#include "codegen/emitter.h"
#include "codegen/model.h"
#include "codegen/ofb.h"
#include "codegen/psfb.h"
#include "core/uniform.h"

namespace rlfj {
namespace {

using GiNaC::ex;
using GiNaC::numeric;
using GiNaC::symbol;

// Evaluates the body of one emitted function: `const Scalar tN = e;` and
// `out[k] = e;` lines over input arrays (x[i], q[i], theta[j], ...), with
// + − × ÷, unary minus, parentheses, Scalar(c), literals and sin, cos, sqrt,
// tanh, exp. Outputs are the arrays written, by name.
using Arrays = std::map<std::string, std::vector<double>>;
class Interpreter {
 public:
  explicit Interpreter(Arrays inputs) : in_(std::move(inputs)) {}
  Interpreter(const std::vector<double>& x, size_t outputs) : in_{{"x", x}}, outputs_(outputs) {}

  // The single output array `out` (the second constructor).
  const std::vector<double>& Run(const std::string& text) {
    RunAll(text);
    std::vector<double>& out = out_["out"];
    out.resize(std::max(out.size(), outputs_), NAN);
    return out;
  }

  const Arrays& RunAll(const std::string& text) {
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
      const size_t eq = line.find(" = ");
      if (eq == std::string::npos || line.back() != ';' || line.find('(') < eq) continue;  // declarations, usings
      std::string lhs = line.substr(0, eq);
      s_ = line.substr(eq + 3, line.size() - eq - 4);
      pos_ = 0;
      const double v = Sum();
      if (pos_ != s_.size()) throw std::runtime_error("trailing text in: " + line);
      lhs.erase(0, lhs.find_first_not_of(' '));
      const size_t bracket = lhs.find('[');
      if (lhs.rfind("const Scalar ", 0) == 0) {
        temps_[lhs.substr(13)] = v;
      } else if (bracket != std::string::npos) {
        std::vector<double>& out = out_[lhs.substr(0, bracket)];
        const size_t k = std::stoul(lhs.substr(bracket + 1));
        if (out.size() <= k) out.resize(k + 1, NAN);
        out[k] = v;
      } else {
        throw std::runtime_error("unexpected line: " + line);
      }
    }
    return out_;
  }

 private:
  void Skip() {
    while (pos_ < s_.size() && s_[pos_] == ' ') ++pos_;
  }
  bool Eat(char c) {
    Skip();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  double Sum() {
    double v = Product();
    for (;;) {
      if (Eat('+'))
        v += Product();
      else if (Eat('-'))
        v -= Product();
      else
        return v;
    }
  }
  double Product() {
    double v = Unary();
    for (;;) {
      if (Eat('*'))
        v *= Unary();
      else if (Eat('/'))
        v /= Unary();
      else
        return v;
    }
  }
  double Unary() { return Eat('-') ? -Unary() : Primary(); }
  double Primary() {
    Skip();
    if (Eat('(')) {
      const double v = Sum();
      if (!Eat(')')) throw std::runtime_error("missing ) in " + s_);
      return v;
    }
    if (std::isdigit(static_cast<unsigned char>(s_[pos_]))) {
      size_t used = 0;
      const double v = std::stod(s_.substr(pos_), &used);
      pos_ += used;
      return v;
    }
    const size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) ++pos_;
    const std::string name = s_.substr(start, pos_ - start);
    if (const auto array = in_.find(name); array != in_.end()) {
      if (!Eat('[')) throw std::runtime_error(name + " without [ in " + s_);
      size_t used = 0;
      const size_t i = std::stoul(s_.substr(pos_), &used);
      pos_ += used;
      if (!Eat(']')) throw std::runtime_error(name + "[ without ] in " + s_);
      return array->second.at(i);
    }
    if (Eat('(')) {
      const double a = Sum();
      if (!Eat(')')) throw std::runtime_error("missing ) after " + name + " in " + s_);
      static const std::map<std::string, double (*)(double)> kFunctions = {
          {"Scalar", [](double v) { return v; }}, {"sin", [](double v) { return std::sin(v); }},
          {"cos", [](double v) { return std::cos(v); }}, {"sqrt", [](double v) { return std::sqrt(v); }},
          {"tanh", [](double v) { return std::tanh(v); }}, {"exp", [](double v) { return std::exp(v); }}};
      return kFunctions.at(name)(a);
    }
    const auto t = temps_.find(name);
    if (t == temps_.end()) throw std::runtime_error("unknown name '" + name + "' in " + s_);
    return t->second;
  }

  const Arrays in_;
  size_t outputs_ = 0;
  Arrays out_;
  std::map<std::string, double> temps_;
  std::string s_;
  size_t pos_ = 0;
};

// Random expressions over a..e built from a pool that keeps its earlier
// members, so that sums, products and denominators recur across outputs and
// inside one another, with coefficients that agree, differ by sign or by a
// rational factor.
std::vector<ex> RandomOutputs(std::mt19937& g, const std::vector<symbol>& s) {
  std::uniform_int_distribution<int> pick_op(0, 8);
  const std::vector<ex> coef = {1, -1, 2, numeric(3, 7), numeric(-5, 8), numeric(2159, 5000)};
  std::vector<ex> pool(s.begin(), s.end());
  for (const symbol& v : s) {
    pool.push_back(GiNaC::sin(v));
    pool.push_back(GiNaC::cos(v));
  }
  auto any = [&]() { return pool[std::uniform_int_distribution<size_t>(0, pool.size() - 1)(g)]; };
  auto k = [&]() { return coef[std::uniform_int_distribution<size_t>(0, coef.size() - 1)(g)]; };
  for (int step = 0; step < 40; ++step) {
    const ex a = any(), b = any(), c = any();
    switch (pick_op(g)) {
      case 0: pool.push_back(k() * a + k() * b); break;
      case 1: pool.push_back(k() * a + k() * b + k() * c); break;
      case 2: pool.push_back(a * b); break;
      case 3: pool.push_back(a * b * c); break;
      case 4: pool.push_back(a / (2 + GiNaC::cos(b))); break;  // denominators in [1, 3]
      case 5: pool.push_back(k() * a * b + c); break;
      case 6: pool.push_back(a * a * b - k() * c); break;
      case 7: {  // equal coefficients are grouped into a sum of their own
        const ex kk = k();
        pool.push_back(kk * a + kk * b + c);
        break;
      }
      default: pool.push_back(a + b - k() * (a + c)); break;  // sums of sums, flattened

    }
  }
  std::vector<ex> outputs(pool.end() - 16, pool.end());
  outputs.push_back(pool[pool.size() - 1] + pool[pool.size() - 2] - pool[pool.size() - 3]);
  return outputs;
}

TEST(EmittedText, EvaluatesToTheExpressionsItWasEmittedFrom) {
  const std::vector<symbol> s = {symbol("a"), symbol("b"), symbol("c"), symbol("d"), symbol("e")};
  std::mt19937 g(20261221);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  GiNaC::Digits = 30;
  double worst = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const std::vector<ex> outputs = RandomOutputs(g, s);
    codegen::Dag dag;
    codegen::EmitFunction f{"f", "test", {"x", "out"}, {}, {{"out", {}}}, {}};
    for (const ex& e : outputs) f.outputs[0].values.push_back(dag.Add(e));
    for (size_t i = 0; i < s.size(); ++i) f.inputs.emplace_back(s[i], "x[" + std::to_string(i) + "]");
    codegen::EmitStats stats;
    const std::string text = codegen::EmitCpp(dag, f, &stats);
    for (int point = 0; point < 3; ++point) {
      std::vector<double> x(s.size());
      GiNaC::exmap at;
      for (size_t i = 0; i < s.size(); ++i) at[s[i]] = x[i] = u(g);
      Interpreter run(x, outputs.size());
      const std::vector<double> got = run.Run(text);
      double scale = 1;
      std::vector<double> want;
      for (const ex& e : outputs) {
        want.push_back(GiNaC::ex_to<numeric>(GiNaC::evalf(e.subs(at))).to_double());
        scale = std::max(scale, std::abs(want.back()));
      }
      for (size_t k = 0; k < outputs.size(); ++k) {
        const double err = std::abs(got[k] - want[k]) / scale;
        worst = std::max(worst, err);
        ASSERT_LE(err, 1e-12) << "trial " << trial << " output " << k << ": " << outputs[k] << "\n" << text;
      }
    }
  }
  std::printf("emitted text vs GiNaC over 60 random functions: worst relative difference %.3g\n", worst);
}

// The model functions of shipped robots, emitted as `rlfj codegen` emits
// them and interpreted, against GiNaC's 30-digit evaluation of the model's
// DAG: the derivation's own structures (Christoffel symbols, derivatives
// along directions, Taylor coefficients) rather than random ones.
class RobotText : public ::testing::TestWithParam<const char*> {};

TEST_P(RobotText, ModelFunctionsEvaluateToTheModel) {
  const std::string robot = GetParam();
  const codegen::PlantDescription d =
      codegen::LoadDescription(std::string(RLFJ_SOURCE_DIR) + "/robots/" + robot + ".yaml");
  codegen::SymbolicModel m = codegen::BuildModel(d);
  const int n = m.n;
  std::vector<std::pair<symbol, std::string>> inputs;
  auto add = [&](const std::vector<symbol>& v, const std::string& name) {
    for (size_t i = 0; i < v.size(); ++i) inputs.emplace_back(v[i], name + "[" + std::to_string(i) + "]");
  };
  add(m.q, "q");
  add(m.qd, "qd");
  add(m.qdd, "qdd");
  add(m.q3, "q3d");
  add(m.theta, "theta");
  const std::vector<std::pair<std::string, const std::vector<ex>*>> functions = {
      {"M", &m.M}, {"V_m", &m.V_m}, {"G", &m.G}, {"h", &m.h}, {"tau", &m.tau}, {"Y", &m.Y}, {"Y_dot", &m.Y_dot}};
  Uniform rnd(7);
  GiNaC::Digits = 30;
  for (const auto& [name, values] : functions) {
    codegen::EmitFunction f{"f", "test", {name}, inputs, {{name, *values}}, {}};
    const std::string text = codegen::EmitCpp(m.dag, f, nullptr);
    for (int point = 0; point < 4; ++point) {
      Arrays in;
      GiNaC::exmap at;
      auto draw = [&](const std::vector<symbol>& v, const std::string& array, double lo, double hi) {
        for (const symbol& x : v) in[array].push_back(GiNaC::ex_to<numeric>(at[x] = rnd(lo, hi)).to_double());
      };
      draw(m.q, "q", -3, 3);
      draw(m.qd, "qd", -2, 2);
      draw(m.qdd, "qdd", -2, 2);
      draw(m.q3, "q3d", -2, 2);
      draw(m.theta, "theta", 0.1, 2);
      Interpreter run(in);
      const std::vector<double>& got = run.RunAll(text).at(name);
      ASSERT_EQ(got.size(), values->size()) << name;
      std::map<size_t, ex> cache;
      double scale = 0, diff = 0;
      for (size_t k = 0; k < values->size(); ++k) {
        const double want = GiNaC::ex_to<numeric>(m.dag.Evaluate((*values)[k], at, cache)).to_double();
        scale = std::max(scale, std::abs(want));
        diff = std::max(diff, std::abs(want - got[k]));
      }
      EXPECT_LE(diff, 1e-12 * std::max(scale, 1.0))
          << robot << " " << name << " at point " << point << " (n = " << n << ")";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, RobotText, ::testing::Values("planar3", "puma560", "imi2"));

// The controllers' derivative, intermediates and initial_state the same way,
// guards included: thousands of temporaries, the emitter's largest functions.
// Inputs are drawn at random (the identity holds wherever the expressions are
// defined, not only where the tanh filters are in their domain).
class ControllerText : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(ControllerText, FunctionsEvaluateToTheDerivation) {
  const auto [robot, controller] = GetParam();
  const codegen::PlantDescription d =
      codegen::LoadDescription(std::string(RLFJ_SOURCE_DIR) + "/robots/" + robot + ".yaml");
  codegen::SymbolicModel m = codegen::BuildModel(d);
  const codegen::ControllerDerivation c =
      std::string(controller) == "psfb" ? codegen::DerivePsfb(m) : codegen::DeriveOfb(m);
  std::vector<std::pair<symbol, std::string>> inputs;
  const std::vector<std::pair<std::string, std::vector<symbol>>> arrays = {
      {"qd_jet", c.qd_jet}, {"q", c.q}, {"q_m", c.q_m}, {"x", c.StateSymbols()}, {"gains", c.GainSymbols()}};
  for (const auto& [name, v] : arrays)
    for (size_t i = 0; i < v.size(); ++i) inputs.emplace_back(v[i], name + "[" + std::to_string(i) + "]");
  std::vector<ex> derivative = c.u, intermediates;
  for (const ex& e : c.StateDerivative()) derivative.push_back(e);
  for (const auto& b : c.intermediates) intermediates.insert(intermediates.end(), b.values.begin(), b.values.end());
  Uniform rnd(11);
  GiNaC::Digits = 30;
  for (const auto& [function, values] : {std::pair{"derivative", derivative}, std::pair{"intermediates", intermediates},
                                         std::pair{"initial_state", c.InitialState()}}) {
  // With the tanh filters' guards, as rlfj codegen emits them (the guards'
  // values are shared with the outputs).
  const std::vector<ex> guards = std::string(function) == "initial_state" ? std::vector<ex>{} : c.y;
  codegen::EmitFunction f{"f", "test", {"out"}, inputs, {{"out", values}}, guards};
  const std::string text = codegen::EmitCpp(m.dag, f, nullptr);
  for (int point = 0; point < 2; ++point) {
    Arrays in;
    GiNaC::exmap at;
    for (const auto& [name, v] : arrays)
      for (const symbol& x : v) in[name].push_back(GiNaC::ex_to<numeric>(at[x] = rnd(0.1, 0.9)).to_double());
    Interpreter run(in);
    const std::vector<double>& got = run.RunAll(text).at("out");
    ASSERT_EQ(got.size(), values.size());
    std::map<size_t, ex> cache;
    for (size_t k = 0; k < values.size(); ++k) {
      const double want = GiNaC::ex_to<numeric>(m.dag.Evaluate(values[k], at, cache)).to_double();
      ASSERT_LE(std::abs(want - got[k]), 1e-11 * std::max(std::abs(want), 1.0))
          << robot << " " << controller << " " << function << " output " << k << " at point " << point;
    }
  }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, ControllerText,
                         ::testing::Values(std::pair{"imi2", "psfb"}, std::pair{"imi2", "ofb"},
                                           std::pair{"planar3", "psfb"}, std::pair{"puma560", "psfb"},
                                           std::pair{"puma560", "ofb"}));

// Functions emitted as one group compute what they share with the same
// operations. `second` also needs b + c, so b + c becomes a node of its own
// and a + b + c is a + (b + c) there; emitted alone, `first` would compute
// (a + b) + c, which at a = 1e16, b = −1e16, c = 1 is 1 where a + (b + c) is
// 0. Emitted as one group, both compute it the same way.
TEST(EmittedText, AGroupComputesSharedOutputsIdentically) {
  const symbol a("a"), b("b"), c("c"), d("d");
  const std::vector<std::pair<symbol, std::string>> inputs = {{a, "x[0]"}, {b, "x[1]"}, {c, "x[2]"}, {d, "x[3]"}};
  codegen::Dag dag;
  const ex sum = dag.Add(a + b + c);
  const codegen::EmitFunction first{"first", "test", {"x", "out"}, inputs, {{"out", {sum}}}, {}};
  const codegen::EmitFunction second{"second", "test", {"x", "out"}, inputs, {{"out", {sum, dag.Add(b + c + d)}}}, {}};
  const std::vector<double> x = {1e16, -1e16, 1, 0.5};
  auto values = [&](const std::vector<std::string>& texts) {
    Interpreter one(x, 1), two(x, 2);
    return std::pair{one.Run(texts[0])[0], two.Run(texts[1])[0]};
  };
  // Alone: the two functions disagree (the premise of the test).
  const auto [alone1, alone2] = values({codegen::EmitCpp(dag, first, nullptr), codegen::EmitCpp(dag, second, nullptr)});
  ASSERT_NE(alone1, alone2);
  std::vector<codegen::EmitStats> stats;
  const std::vector<std::string> texts = codegen::EmitCppGroup(dag, {first, second}, &stats);
  ASSERT_EQ(texts.size(), 2u);
  const auto [v1, v2] = values(texts);
  EXPECT_EQ(v1, v2) << texts[0] << texts[1];
}

// The interpreter itself, on text whose value is known.
TEST(EmittedText, InterpreterReadsTheEmittersGrammar) {
  const std::string text =
      "  const Scalar t0 = x[0]*x[1] - 2.0*(x[1]/(x[0] + 1.0));\n"
      "  const Scalar t1 = (-t0) + sin(x[0]);\n"
      "  out[0] = -(t1*t1);\n"
      "  out[1] = Scalar(0.5);\n";
  Interpreter run({0.5, 3.0}, 2);
  const std::vector<double> out = run.Run(text);
  const double t0 = 0.5 * 3.0 - 2.0 * (3.0 / 1.5), t1 = -t0 + std::sin(0.5);
  EXPECT_DOUBLE_EQ(out[0], -(t1 * t1));
  EXPECT_DOUBLE_EQ(out[1], 0.5);
}

}  // namespace
}  // namespace rlfj
