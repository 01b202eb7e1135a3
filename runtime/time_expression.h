#ifndef RLFJ_RUNTIME_TIME_EXPRESSION_H_
#define RLFJ_RUNTIME_TIME_EXPRESSION_H_

#include <array>
#include <complex>
#include <string>
#include <vector>

namespace rlfj {

// Where an expression came from, for error messages.
struct ExpressionSource {
  std::string text;  // in the symbol t, e.g. "0.5*sin(2*t) + pi/4"
  std::string file;
  int line = 0;
  std::string key;
};

// A scalar function of time written by a user (a trajectory's q_d,i(t)),
// parsed once and evaluated together with its first kOrder time derivatives
// by truncated Taylor arithmetic: every operation propagates the Taylor
// coefficients of its operands, so the derivatives are exact up to rounding
// (no differences are taken) and cost O(kOrder²) per operation. It needs no
// computer algebra, so the simulator does not depend on the code generator.
//
// Syntax: numbers, t, pi, + − * / ^ (also **; right-associative, binding
// tighter than unary minus), parentheses, and the functions sin cos tan exp
// log sqrt sinh cosh tanh asin acos atan abs of one argument.
class TimeExpression {
 public:
  static constexpr int kOrder = 4;
  template <typename S>
  using Jet = std::array<S, kOrder + 1>;  // d^k f / dt^k, k = 0..kOrder

  // Throws InputError naming the source's file, line and key (and the column
  // in the text) for a syntax error, a name other than t and pi, an unknown
  // function, a literal that overflows double, a constant subexpression that
  // is not a real number, or nesting deeper than a few hundred levels.
  explicit TimeExpression(const ExpressionSource& source);

  // f(t) and its derivatives; for complex t the same formulas (|x| continued
  // analytically from the real axis), so that jet[k+1] can be checked against
  // the complex-step derivative of jet[k].
  Jet<double> Evaluate(double t) const;
  Jet<std::complex<double>> Evaluate(std::complex<double> t) const;

  const std::string& text() const { return text_; }

  enum class Op {
    kConst, kT, kAdd, kSub, kMul, kDiv, kNeg, kPowInt, kPow, kSqrt, kSin, kCos, kTan, kExp, kLog,
    kSinh, kCosh, kTanh, kAsin, kAcos, kAtan, kAbs
  };
  // One operation of the program, operands by index of earlier operations.
  struct Node {
    Op op = Op::kConst;
    int a = -1, b = -1;
    double value = 0;  // kConst
    long n = 0;        // kPowInt
  };

 private:
  std::string text_;
  std::vector<Node> program_;  // postfix order; the last node is the result
};

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_TIME_EXPRESSION_H_
