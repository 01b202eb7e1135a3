#include "runtime/trajectory.h"

#include <fmt/core.h>
#include <ginac/ginac.h>

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "codegen/description.h"
#include "core/input_error.h"

namespace rlfj {
namespace {

// e^z − 1 without the cancellation of exp(z) − 1 near 0 (the start of eq. 98
// lives there: 1 − e^{−c t⁴} ≈ c t⁴). The complex version keeps the real part
// accurate as e^a cos b − 1 = expm1(a) cos b − 2 sin²(b/2).
double Expm1(double x) { return std::expm1(x); }
std::complex<double> Expm1(std::complex<double> z) {
  const double a = z.real(), b = z.imag();
  const double s = std::sin(0.5 * b);
  return {std::expm1(a) * std::cos(b) - 2.0 * s * s, std::exp(a) * std::sin(b)};
}

void Resize(int n, auto* jet) {
  for (auto& v : *jet) v.resize(static_cast<size_t>(n));
}

// g = e^{p}, p = −c t⁴, and its first four derivatives (complete Bell
// polynomials in p', p'', p''', p''''), with 1 − g computed accurately.
template <typename S>
struct StartRamp {
  S g[5];
  S one_minus_g;
  StartRamp(double c, S t) {
    const S t2 = t * t, t3 = t2 * t, t4 = t2 * t2;
    const S p1 = -4.0 * c * t3, p2 = -12.0 * c * t2, p3 = -24.0 * c * t;
    const double p4 = -24.0 * c;
    const S e = std::exp(-c * t4);
    g[0] = e;
    g[1] = p1 * e;
    g[2] = (p2 + p1 * p1) * e;
    g[3] = (p3 + 3.0 * p1 * p2 + p1 * p1 * p1) * e;
    g[4] = (p4 + 4.0 * p1 * p3 + 3.0 * p2 * p2 + 6.0 * p1 * p1 * p2 + p1 * p1 * p1 * p1) * e;
    one_minus_g = -Expm1(-c * t4);
  }
};

// d^k/dt^k of A sin(φ(t)), φ = ω t (1 − g), by Faà di Bruno's formula.
template <typename S>
void ChirpJet(double A, double w, double c, S t, S out[5]) {
  const StartRamp<S> r(c, t);
  // s = t g, s^(k) = t g^(k) + k g^(k−1); φ = ω (t − s). φ' = ω (1 − s') is
  // formed as ω ((1 − g) − t g') to keep its accuracy at small t.
  const S s2 = 2.0 * r.g[1] + t * r.g[2], s3 = 3.0 * r.g[2] + t * r.g[3], s4 = 4.0 * r.g[3] + t * r.g[4];
  const S phi = w * t * r.one_minus_g;
  const S f1 = w * (r.one_minus_g - t * r.g[1]), f2 = -w * s2, f3 = -w * s3, f4 = -w * s4;
  const S sn = std::sin(phi), cs = std::cos(phi);
  out[0] = A * sn;
  out[1] = A * cs * f1;
  out[2] = A * (cs * f2 - sn * f1 * f1);
  out[3] = A * (cs * f3 - 3.0 * sn * f1 * f2 - cs * f1 * f1 * f1);
  out[4] = A * (cs * f4 - 4.0 * sn * f1 * f3 - 3.0 * sn * f2 * f2 - 6.0 * cs * f1 * f1 * f2 +
                sn * f1 * f1 * f1 * f1);
}

// d^k/dt^k of A sin(ω t)(1 − g), by Leibniz's rule.
template <typename S>
void EnvelopeJet(double A, double w, double c, S t, S out[5]) {
  const StartRamp<S> r(c, t);
  const S sn = std::sin(w * t), cs = std::cos(w * t);
  const S sine[5] = {sn, w * cs, -w * w * sn, -w * w * w * cs, w * w * w * w * sn};
  const S env[5] = {r.one_minus_g, -r.g[1], -r.g[2], -r.g[3], -r.g[4]};
  static constexpr double kBinomial[5][5] = {
      {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};
  for (int k = 0; k < 5; ++k) {
    S sum = 0.0;
    for (int j = 0; j <= k; ++j) sum += kBinomial[k][j] * sine[j] * env[k - j];
    out[k] = A * sum;
  }
}

void CheckSmoothStart(const SmoothStartParameters& p) {
  const size_t n = p.amplitude.size();
  if (n == 0 || p.omega.size() != n || p.c.size() != n)
    throw std::invalid_argument("smooth-start trajectory: amplitude, omega and c need one entry per joint");
  for (size_t i = 0; i < n; ++i)
    if (!(p.c[i] > 0)) throw std::invalid_argument("smooth-start trajectory: c must be positive");
}

template <typename S, typename JetFn>
void FillSmoothStart(const SmoothStartParameters& p, S t, TrajectoryJet<S>* jet, JetFn fn) {
  const int n = static_cast<int>(p.amplitude.size());
  Resize(n, jet);
  for (int i = 0; i < n; ++i) {
    S out[5];
    fn(p.amplitude[i], p.omega[i], p.c[i], t, out);
    for (int k = 0; k < 5; ++k) (*jet)[k][i] = out[k];
  }
}

std::string SmoothStartText(const SmoothStartParameters& p, bool chirp) {
  std::string s;
  for (size_t i = 0; i < p.amplitude.size(); ++i) {
    if (i) s += "; ";
    s += chirp ? fmt::format("q_d{} = {:g} sin({:g} t (1 - exp(-{:g} t^4)))", i + 1, p.amplitude[i], p.omega[i],
                             p.c[i])
               : fmt::format("q_d{} = {:g} sin({:g} t) (1 - exp(-{:g} t^4))", i + 1, p.amplitude[i], p.omega[i],
                             p.c[i]);
  }
  return s;
}

template <typename S>
void FourierJet(double omega_f, const std::vector<FourierJoint>& joints, S t, TrajectoryJet<S>* jet) {
  Resize(static_cast<int>(joints.size()), jet);
  for (size_t i = 0; i < joints.size(); ++i) {
    const FourierJoint& j = joints[i];
    S out[5] = {S(j.offset), 0.0, 0.0, 0.0, 0.0};
    for (size_t k = 0; k < j.a.size(); ++k) {
      const double w = static_cast<double>(k + 1) * omega_f;
      const S sn = std::sin(w * t), cs = std::cos(w * t);
      // d^m sin = w^m {sin, cos, −sin, −cos}[m mod 4]; d^m cos = w^m {cos, −sin, −cos, sin}[m mod 4].
      const S sin_cycle[4] = {sn, cs, -sn, -cs}, cos_cycle[4] = {cs, -sn, -cs, sn};
      double wm = 1.0;
      for (int m = 0; m < 5; ++m, wm *= w) out[m] += wm * (j.a[k] * sin_cycle[m % 4] + j.b[k] * cos_cycle[m % 4]);
    }
    for (int m = 0; m < 5; ++m) (*jet)[m][i] = out[m];
  }
}

}  // namespace

SmoothStartChirp::SmoothStartChirp(SmoothStartParameters p) : p_(std::move(p)) { CheckSmoothStart(p_); }
std::string SmoothStartChirp::description() const { return SmoothStartText(p_, true); }
void SmoothStartChirp::Evaluate(double t, TrajectoryJet<double>* jet) const {
  FillSmoothStart(p_, t, jet, ChirpJet<double>);
}
void SmoothStartChirp::Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const {
  FillSmoothStart(p_, t, jet, ChirpJet<std::complex<double>>);
}

SmoothStartEnvelope::SmoothStartEnvelope(SmoothStartParameters p) : p_(std::move(p)) { CheckSmoothStart(p_); }
std::string SmoothStartEnvelope::description() const { return SmoothStartText(p_, false); }
void SmoothStartEnvelope::Evaluate(double t, TrajectoryJet<double>* jet) const {
  FillSmoothStart(p_, t, jet, EnvelopeJet<double>);
}
void SmoothStartEnvelope::Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const {
  FillSmoothStart(p_, t, jet, EnvelopeJet<std::complex<double>>);
}

FourierTrajectory::FourierTrajectory(double omega_f, std::vector<FourierJoint> joints)
    : omega_f_(omega_f), joints_(std::move(joints)) {
  if (!(omega_f_ > 0)) throw std::invalid_argument("Fourier trajectory: omega_f must be positive");
  if (joints_.empty()) throw std::invalid_argument("Fourier trajectory: no joints");
  for (const auto& j : joints_)
    if (j.a.size() != j.b.size())
      throw std::invalid_argument("Fourier trajectory: a and b must have the same number of harmonics");
}
std::string FourierTrajectory::description() const {
  std::string s = fmt::format("Fourier series, omega_f = {:g} rad/s:", omega_f_);
  for (size_t i = 0; i < joints_.size(); ++i)
    s += fmt::format(" q_d{}: offset {:g}, {} harmonics;", i + 1, joints_[i].offset, joints_[i].a.size());
  s.pop_back();
  return s;
}
void FourierTrajectory::Evaluate(double t, TrajectoryJet<double>* jet) const {
  FourierJet(omega_f_, joints_, t, jet);
}
void FourierTrajectory::Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const {
  FourierJet(omega_f_, joints_, t, jet);
}

// A straight-line program for one expression in t: each instruction writes
// one register; common subexpressions share a register.
struct ExpressionTrajectory::Program {
  enum class Op { kConst, kT, kAdd, kMul, kPowInt, kPow, kSqrt, kSin, kCos, kTan, kExp, kLog, kSinh, kCosh, kTanh,
                  kAsin, kAcos, kAtan, kAbs };
  struct Instr {
    Op op;
    int a = -1, b = -1;
    double value = 0;  // kConst
    long n = 0;        // kPowInt
  };
  std::vector<Instr> code;

  template <typename S>
  S Run(S t) const {
    std::vector<S> r(code.size());
    for (size_t k = 0; k < code.size(); ++k) {
      const Instr& in = code[k];
      const S a = in.a >= 0 ? r[in.a] : S(0.0);
      switch (in.op) {
        case Op::kConst: r[k] = in.value; break;
        case Op::kT: r[k] = t; break;
        case Op::kAdd: r[k] = a + r[in.b]; break;
        case Op::kMul: r[k] = a * r[in.b]; break;
        case Op::kPowInt: r[k] = PowInt(a, in.n); break;
        case Op::kPow: r[k] = std::pow(a, r[in.b]); break;
        case Op::kSqrt: r[k] = std::sqrt(a); break;
        case Op::kSin: r[k] = std::sin(a); break;
        case Op::kCos: r[k] = std::cos(a); break;
        case Op::kTan: r[k] = std::tan(a); break;
        case Op::kExp: r[k] = std::exp(a); break;
        case Op::kLog: r[k] = std::log(a); break;
        case Op::kSinh: r[k] = std::sinh(a); break;
        case Op::kCosh: r[k] = std::cosh(a); break;
        case Op::kTanh: r[k] = std::tanh(a); break;
        case Op::kAsin: r[k] = std::asin(a); break;
        case Op::kAcos: r[k] = std::acos(a); break;
        case Op::kAtan: r[k] = std::atan(a); break;
        // |x| continued analytically from the real axis (complex step of |x|
        // is then sign(x)), not the complex modulus.
        case Op::kAbs: r[k] = Real(a) < 0 ? S(-a) : a; break;
      }
    }
    return r.back();
  }

  static double Real(double x) { return x; }
  static double Real(std::complex<double> x) { return x.real(); }
  template <typename S>
  static S PowInt(S x, long n) {
    const bool invert = n < 0;
    unsigned long m = static_cast<unsigned long>(invert ? -n : n);
    S result = 1.0, base = x;
    while (m) {
      if (m & 1UL) result *= base;
      base *= base;
      m >>= 1;
    }
    return invert ? S(1.0) / result : result;
  }
};

namespace {

class ProgramCompiler {
 public:
  using Program = ExpressionTrajectory::Program;
  ProgramCompiler(const GiNaC::symbol& t, const ExpressionSource& src, Program* program)
      : t_(t), src_(src), p_(program) {}

  int Compile(const GiNaC::ex& e) {
    if (const auto it = memo_.find(e); it != memo_.end()) return it->second;
    const int reg = CompileNew(e);
    memo_.emplace(e, reg);
    return reg;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(src_.file, src_.line, src_.key, what + " in '" + src_.text + "'");
  }
  int Emit(Program::Instr in) {
    p_->code.push_back(in);
    return static_cast<int>(p_->code.size()) - 1;
  }
  int Constant(double v) { return Emit({Program::Op::kConst, -1, -1, v, 0}); }

  int CompileNew(const GiNaC::ex& e) {
    using Op = Program::Op;
    if (!e.has(t_)) {
      const GiNaC::ex v = GiNaC::evalf(e);
      if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real())
        Fail("constant subexpression '" + Str(e) + "' is not a real number");
      return Constant(GiNaC::ex_to<GiNaC::numeric>(v).to_double());
    }
    if (GiNaC::is_a<GiNaC::symbol>(e)) return Emit({Op::kT});
    if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) {
      const Op op = GiNaC::is_a<GiNaC::add>(e) ? Op::kAdd : Op::kMul;
      int acc = Compile(e.op(0));
      for (size_t k = 1; k < e.nops(); ++k) acc = Emit({op, acc, Compile(e.op(k))});
      return acc;
    }
    if (GiNaC::is_a<GiNaC::power>(e)) {
      const GiNaC::ex base = e.op(0), expo = e.op(1);
      if (GiNaC::is_a<GiNaC::numeric>(expo)) {
        const GiNaC::numeric x = GiNaC::ex_to<GiNaC::numeric>(expo);
        if (x.is_integer()) return Emit({Op::kPowInt, Compile(base), -1, 0, x.to_long()});
        if (x == GiNaC::numeric(1, 2)) return Emit({Op::kSqrt, Compile(base)});
        if (x == GiNaC::numeric(-1, 2)) return Emit({Op::kPowInt, Emit({Op::kSqrt, Compile(base)}), -1, 0, -1});
      }
      return Emit({Op::kPow, Compile(base), Compile(expo)});
    }
    if (GiNaC::is_a<GiNaC::function>(e)) {
      static const std::map<std::string, Op> kFunctions = {
          {"sin", Op::kSin},   {"cos", Op::kCos},   {"tan", Op::kTan},   {"exp", Op::kExp},   {"log", Op::kLog},
          {"sinh", Op::kSinh}, {"cosh", Op::kCosh}, {"tanh", Op::kTanh}, {"asin", Op::kAsin}, {"acos", Op::kAcos},
          {"atan", Op::kAtan}, {"abs", Op::kAbs}};
      const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
      const auto it = kFunctions.find(name);
      if (it == kFunctions.end() || e.nops() != 1) Fail("function '" + name + "' is not supported in trajectories");
      return Emit({it->second, Compile(e.op(0))});
    }
    Fail("cannot evaluate '" + Str(e) + "'");
  }

  static std::string Str(const GiNaC::ex& e) {
    std::ostringstream os;
    os << e;
    return os.str();
  }

  const GiNaC::symbol& t_;
  const ExpressionSource& src_;
  Program* p_;
  std::map<GiNaC::ex, int, GiNaC::ex_is_less> memo_;
};

}  // namespace

ExpressionTrajectory::ExpressionTrajectory(const std::vector<ExpressionSource>& joints) {
  if (joints.empty()) throw std::invalid_argument("expression trajectory: no joints");
  // Real, so that GiNaC simplifies conjugate(t) (it appears in d|x|/dt).
  const GiNaC::realsymbol t("t");
  GiNaC::symtab table;
  table["t"] = t;
  for (const ExpressionSource& src : joints) {
    text_.push_back(src.text);
    GiNaC::ex e = ParseExpression(src.text, table, src.file, src.line, src.key);
    for (int k = 0; k < 5; ++k) {
      auto program = std::make_unique<Program>();
      ProgramCompiler(t, src, program.get()).Compile(e);
      programs_.push_back(std::move(program));
      e = e.diff(t);
    }
  }
}

ExpressionTrajectory::~ExpressionTrajectory() = default;

std::string ExpressionTrajectory::description() const {
  std::string s;
  for (size_t i = 0; i < text_.size(); ++i) s += (i ? "; q_d" : "q_d") + std::to_string(i + 1) + " = " + text_[i];
  return s;
}

void ExpressionTrajectory::Evaluate(double t, TrajectoryJet<double>* jet) const {
  Resize(dof(), jet);
  for (int i = 0; i < dof(); ++i)
    for (int k = 0; k < 5; ++k) (*jet)[k][i] = programs_[5 * i + k]->Run(t);
}

void ExpressionTrajectory::Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const {
  Resize(dof(), jet);
  for (int i = 0; i < dof(); ++i)
    for (int k = 0; k < 5; ++k) (*jet)[k][i] = programs_[5 * i + k]->Run(t);
}

}  // namespace rlfj
