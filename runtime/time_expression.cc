#include "runtime/time_expression.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>

#include "core/input_error.h"

namespace rlfj {
namespace {

using Op = TimeExpression::Op;
using Node = TimeExpression::Node;
constexpr int K = TimeExpression::kOrder;
constexpr int kMaxDepth = 200;        // nesting of parentheses, calls and operators
constexpr size_t kMaxLength = 10000;  // characters of one expression

// Recursive descent over the grammar
//   sum     := product (('+' | '-') product)*
//   product := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | power
//   power   := primary (('^' | '**') unary)?
//   primary := number | name | name '(' sum ')' | '(' sum ')'
// emitting a postfix program and folding constant subexpressions.
class Parser {
 public:
  Parser(const ExpressionSource& src, std::vector<Node>* program) : src_(src), text_(src.text), out_(program) {}

  void Parse() {
    if (text_.size() > kMaxLength) Fail("expression longer than " + std::to_string(kMaxLength) + " characters", 0);
    Sum(0);
    Skip();
    if (pos_ != text_.size()) Fail("unexpected '" + std::string(1, text_[pos_]) + "'", pos_);
  }

 private:
  [[noreturn]] void Fail(const std::string& what, size_t at) const {
    throw InputError(src_.file, src_.line, src_.key,
                     what + " at column " + std::to_string(at + 1) + " of '" + text_ + "'");
  }
  void Skip() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool Accept(const char* token) {
    Skip();
    const size_t len = std::char_traits<char>::length(token);
    if (text_.compare(pos_, len, token) != 0) return false;
    if (len == 1 && token[0] == '*' && text_.compare(pos_, 2, "**") == 0) return false;  // that is a power
    pos_ += len;
    return true;
  }
  void Deeper(int depth) const {
    if (depth > kMaxDepth) Fail("expression nested deeper than " + std::to_string(kMaxDepth) + " levels", pos_);
  }

  int Sum(int depth) {
    Deeper(depth);
    int acc = Product(depth + 1);
    for (;;) {
      if (Accept("+"))
        acc = Binary(Op::kAdd, acc, Product(depth + 1));
      else if (Accept("-"))
        acc = Binary(Op::kSub, acc, Product(depth + 1));
      else
        return acc;
    }
  }
  int Product(int depth) {
    Deeper(depth);
    int acc = Unary(depth + 1);
    for (;;) {
      if (Accept("*"))
        acc = Binary(Op::kMul, acc, Unary(depth + 1));
      else if (Accept("/"))
        acc = Binary(Op::kDiv, acc, Unary(depth + 1));
      else
        return acc;
    }
  }
  int Unary(int depth) {
    Deeper(depth);
    if (Accept("-")) return Emit({Op::kNeg, Unary(depth + 1)});
    if (Accept("+")) return Unary(depth + 1);
    return Power(depth + 1);
  }
  int Power(int depth) {
    Deeper(depth);
    const int base = Primary(depth + 1);
    if (!Accept("^") && !Accept("**")) return base;
    const int exponent = Unary(depth + 1);
    const Node& e = (*out_)[exponent];
    if (e.op == Op::kConst && e.value == std::round(e.value) && std::abs(e.value) <= 64)
      return Emit({Op::kPowInt, base, -1, 0, static_cast<long>(e.value)});
    if (e.op == Op::kConst && e.value == 0.5) return Emit({Op::kSqrt, base});
    return Binary(Op::kPow, base, exponent);
  }
  int Primary(int depth) {
    Deeper(depth);
    Skip();
    if (pos_ >= text_.size()) Fail("expression ends where an operand was expected", pos_);
    const char c = text_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return Number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return Name(depth);
    if (Accept("(")) {
      const int inner = Sum(depth + 1);
      if (!Accept(")")) Fail("missing ')'", pos_);
      return inner;
    }
    Fail("unexpected '" + std::string(1, c) + "'", pos_);
  }
  int Number() {
    const size_t start = pos_;
    while (pos_ < text_.size() && (std::isdigit(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '.')) ++pos_;
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      size_t p = pos_ + 1;
      if (p < text_.size() && (text_[p] == '+' || text_[p] == '-')) ++p;
      if (p < text_.size() && std::isdigit(static_cast<unsigned char>(text_[p]))) {
        pos_ = p;
        while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
      }
    }
    const std::string literal = text_.substr(start, pos_ - start);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(literal.c_str(), &end);
    if (end != literal.c_str() + literal.size()) Fail("malformed number '" + literal + "'", start);
    if (!std::isfinite(v) || (errno == ERANGE && std::abs(v) > 1))
      Fail("number '" + literal + "' overflows a double", start);
    if (errno == ERANGE) Fail("number '" + literal + "' underflows a double", start);
    return Emit({Op::kConst, -1, -1, v});
  }
  int Name(int depth) {
    const size_t start = pos_;
    while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) ++pos_;
    const std::string name = text_.substr(start, pos_ - start);
    if (Accept("(")) {
      static const std::map<std::string, Op> kFunctions = {
          {"sin", Op::kSin},   {"cos", Op::kCos},   {"tan", Op::kTan},   {"exp", Op::kExp},   {"log", Op::kLog},
          {"sqrt", Op::kSqrt}, {"sinh", Op::kSinh}, {"cosh", Op::kCosh}, {"tanh", Op::kTanh}, {"asin", Op::kAsin},
          {"acos", Op::kAcos}, {"atan", Op::kAtan}, {"abs", Op::kAbs}};
      const auto it = kFunctions.find(name);
      if (it == kFunctions.end())
        Fail("function '" + name +
                 "' is not supported in trajectories (supported: sin cos tan exp log sqrt sinh cosh tanh asin acos "
                 "atan abs)",
             start);
      const int arg = Sum(depth + 1);
      if (!Accept(")")) Fail("missing ')' after the argument of '" + name + "'", pos_);
      return Emit({it->second, arg});
    }
    if (name == "t") return Emit({Op::kT});
    if (name == "pi") return Emit({Op::kConst, -1, -1, std::numbers::pi});
    Fail("undefined symbol '" + name + "' (a trajectory may use t and pi)", start);
  }

  int Binary(Op op, int a, int b) { return Emit({op, a, b}); }

  // Appends `node`, or its value when every operand is a constant.
  int Emit(Node node) {
    const bool constant = node.op != Op::kT && (node.op == Op::kConst || ((node.a < 0 || Const(node.a)) &&
                                                                         (node.b < 0 || Const(node.b))));
    if (constant && node.op != Op::kConst) {
      std::vector<Node> tiny;
      const auto copy = [&](int i) {
        if (i < 0) return -1;
        tiny.push_back((*out_)[i]);
        return static_cast<int>(tiny.size()) - 1;
      };
      Node folded = node;
      folded.a = copy(node.a);
      folded.b = copy(node.b);
      tiny.push_back(folded);
      const double v = EvaluateProgram(tiny, 0.0)[0];
      if (!std::isfinite(v)) Fail("a constant subexpression is not a real number", pos_);
      node = Node{Op::kConst, -1, -1, v};
    }
    out_->push_back(node);
    return static_cast<int>(out_->size()) - 1;
  }
  bool Const(int i) const { return (*out_)[i].op == Op::kConst; }

 public:
  static TimeExpression::Jet<double> EvaluateProgram(const std::vector<Node>& program, double t);

 private:
  const ExpressionSource& src_;
  const std::string& text_;
  std::vector<Node>* out_;
  size_t pos_ = 0;
};

// ---- truncated Taylor arithmetic: J[k] is the k-th Taylor coefficient

template <typename S>
using Jet = TimeExpression::Jet<S>;

template <typename S>
Jet<S> Mul(const Jet<S>& a, const Jet<S>& b) {
  Jet<S> c{};
  for (int k = 0; k <= K; ++k)
    for (int j = 0; j <= k; ++j) c[k] += a[j] * b[k - j];
  return c;
}

template <typename S>
Jet<S> Div(const Jet<S>& a, const Jet<S>& b) {
  Jet<S> c{};
  for (int k = 0; k <= K; ++k) {
    S s = a[k];
    for (int j = 1; j <= k; ++j) s -= b[j] * c[k - j];
    c[k] = s / b[0];
  }
  return c;
}

// c' = a' g (the derivative rule of exp, asin, atan, ...): c_k = (1/k) Σ j a_j g_{k−j}.
template <typename S>
void Integrate(const Jet<S>& a, const Jet<S>& g, Jet<S>* c) {
  for (int k = 1; k <= K; ++k) {
    S s = 0.0;
    for (int j = 1; j <= k; ++j) s += double(j) * a[j] * g[k - j];
    (*c)[k] = s / double(k);
  }
}

template <typename S>
Jet<S> Exp(const Jet<S>& a) {
  Jet<S> c{};
  c[0] = std::exp(a[0]);
  for (int k = 1; k <= K; ++k) {  // c' = a' c, filled in order
    S s = 0.0;
    for (int j = 1; j <= k; ++j) s += double(j) * a[j] * c[k - j];
    c[k] = s / double(k);
  }
  return c;
}

template <typename S>
Jet<S> Log(const Jet<S>& a) {
  Jet<S> c{};
  c[0] = std::log(a[0]);
  for (int k = 1; k <= K; ++k) {  // a c' = a'
    S s = double(k) * a[k];
    for (int j = 1; j < k; ++j) s -= double(j) * c[j] * a[k - j];
    c[k] = s / (double(k) * a[0]);
  }
  return c;
}

template <typename S>
Jet<S> Sqrt(const Jet<S>& a) {
  Jet<S> c{};
  c[0] = std::sqrt(a[0]);
  for (int k = 1; k <= K; ++k) {  // c² = a
    S s = a[k];
    for (int j = 1; j < k; ++j) s -= c[j] * c[k - j];
    c[k] = s / (2.0 * c[0]);
  }
  return c;
}

// sin and cos (sign = −1), or sinh and cosh (sign = +1), of a together.
template <typename S>
void SinCos(const Jet<S>& a, double sign, Jet<S>* s, Jet<S>* c) {
  (*s)[0] = sign < 0 ? std::sin(a[0]) : std::sinh(a[0]);
  (*c)[0] = sign < 0 ? std::cos(a[0]) : std::cosh(a[0]);
  for (int k = 1; k <= K; ++k) {  // s' = a' c, c' = ±a' s
    S ss = 0.0, cc = 0.0;
    for (int j = 1; j <= k; ++j) {
      ss += double(j) * a[j] * (*c)[k - j];
      cc += double(j) * a[j] * (*s)[k - j];
    }
    (*s)[k] = ss / double(k);
    (*c)[k] = sign * cc / double(k);
  }
}

template <typename S>
Jet<S> PowInt(Jet<S> x, long n) {
  const bool invert = n < 0;
  unsigned long m = static_cast<unsigned long>(invert ? -n : n);
  Jet<S> result{}, base = x;
  result[0] = 1.0;
  while (m) {
    if (m & 1UL) result = Mul(result, base);
    m >>= 1;
    if (m) base = Mul(base, base);
  }
  if (!invert) return result;
  Jet<S> one{};
  one[0] = 1.0;
  return Div(one, result);
}

double Real(double x) { return x; }
double Real(std::complex<double> x) { return x.real(); }

template <typename S>
Jet<S> Run(const std::vector<Node>& program, S t) {
  std::vector<Jet<S>> r(program.size());
  for (size_t i = 0; i < program.size(); ++i) {
    const Node& in = program[i];
    Jet<S>& c = r[i];
    c.fill(S(0.0));
    const Jet<S>* a = in.a >= 0 ? &r[in.a] : nullptr;
    const Jet<S>* b = in.b >= 0 ? &r[in.b] : nullptr;
    switch (in.op) {
      case Op::kConst: c[0] = in.value; break;
      case Op::kT: c[0] = t, c[1] = 1.0; break;
      case Op::kAdd: for (int k = 0; k <= K; ++k) c[k] = (*a)[k] + (*b)[k]; break;
      case Op::kSub: for (int k = 0; k <= K; ++k) c[k] = (*a)[k] - (*b)[k]; break;
      case Op::kNeg: for (int k = 0; k <= K; ++k) c[k] = -(*a)[k]; break;
      case Op::kMul: c = Mul(*a, *b); break;
      case Op::kDiv: c = Div(*a, *b); break;
      case Op::kPowInt: c = PowInt(*a, in.n); break;
      case Op::kPow: c = Exp(Mul(*b, Log(*a))); break;
      case Op::kSqrt: c = Sqrt(*a); break;
      case Op::kSin: case Op::kCos: case Op::kTan: {
        Jet<S> s, co;
        SinCos(*a, -1.0, &s, &co);
        c = in.op == Op::kSin ? s : in.op == Op::kCos ? co : Div(s, co);
        break;
      }
      case Op::kSinh: case Op::kCosh: case Op::kTanh: {
        Jet<S> s, co;
        SinCos(*a, +1.0, &s, &co);
        c = in.op == Op::kSinh ? s : in.op == Op::kCosh ? co : Div(s, co);
        break;
      }
      case Op::kExp: c = Exp(*a); break;
      case Op::kLog: c = Log(*a); break;
      case Op::kAsin: case Op::kAcos: {  // asin' = a' (1 − a²)^(−1/2)
        Jet<S> one_minus{};
        const Jet<S> a2 = Mul(*a, *a);
        for (int k = 0; k <= K; ++k) one_minus[k] = -a2[k];
        one_minus[0] += 1.0;
        Jet<S> one{};
        one[0] = 1.0;
        const Jet<S> g = Div(one, Sqrt(one_minus));
        Integrate(*a, g, &c);
        if (in.op == Op::kAcos)
          for (int k = 1; k <= K; ++k) c[k] = -c[k];
        c[0] = in.op == Op::kAsin ? std::asin((*a)[0]) : std::acos((*a)[0]);
        break;
      }
      case Op::kAtan: {  // atan' = a' / (1 + a²)
        Jet<S> one_plus = Mul(*a, *a), one{};
        one_plus[0] += 1.0;
        one[0] = 1.0;
        Integrate(*a, Div(one, one_plus), &c);
        c[0] = std::atan((*a)[0]);
        break;
      }
      // |x| continued analytically from the real axis (its complex step is
      // then sign(x)), not the complex modulus.
      case Op::kAbs:
        for (int k = 0; k <= K; ++k) c[k] = Real((*a)[0]) < 0 ? S(-(*a)[k]) : (*a)[k];
        break;
    }
  }
  // Taylor coefficients to derivatives: d^k f/dt^k = k! c_k.
  Jet<S> d = r.back();
  double factorial = 1;
  for (int k = 1; k <= K; ++k) d[k] *= (factorial *= k);
  return d;
}

Jet<double> Parser::EvaluateProgram(const std::vector<Node>& program, double t) { return Run(program, t); }

}  // namespace

TimeExpression::TimeExpression(const ExpressionSource& source) : text_(source.text) {
  Parser(source, &program_).Parse();
}

TimeExpression::Jet<double> TimeExpression::Evaluate(double t) const { return Run(program_, t); }

TimeExpression::Jet<std::complex<double>> TimeExpression::Evaluate(std::complex<double> t) const {
  return Run(program_, t);
}

}  // namespace rlfj
