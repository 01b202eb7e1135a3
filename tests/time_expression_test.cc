// TimeExpression: a user's q_d(t) and its first four derivatives by truncated
// Taylor arithmetic, against derivatives written out by hand for each
// operation, and its input errors.
#include "runtime/time_expression.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/complex_step.h"
#include "core/input_error.h"

namespace rlfj {
namespace {

using Derivatives = std::function<std::array<double, 5>(double t)>;

struct Case {
  std::string text;
  Derivatives exact;  // f, f', f'', f''', f'''' written out by hand
};

std::vector<Case> Cases() {
  return {
      {"t^3 - 2*t", [](double t) { return std::array<double, 5>{t * t * t - 2 * t, 3 * t * t - 2, 6 * t, 6, 0}; }},
      {"exp(2*t)",
       [](double t) {
         const double e = std::exp(2 * t);
         return std::array<double, 5>{e, 2 * e, 4 * e, 8 * e, 16 * e};
       }},
      {"log(t)",
       [](double t) {
         return std::array<double, 5>{std::log(t), 1 / t, -1 / (t * t), 2 / (t * t * t), -6 / (t * t * t * t)};
       }},
      {"0.5*sin(3*t + 1)",
       [](double t) {
         const double s = std::sin(3 * t + 1), c = std::cos(3 * t + 1);
         return std::array<double, 5>{0.5 * s, 1.5 * c, -4.5 * s, -13.5 * c, 40.5 * s};
       }},
      {"cos(t)/t",  // (cos t)/t by Leibniz' rule on cos(t) · t⁻¹
       [](double t) {
         const double c = std::cos(t), s = std::sin(t);
         const double i1 = 1 / t, i2 = -1 / (t * t), i3 = 2 / (t * t * t), i4 = -6 / std::pow(t, 4),
                      i5 = 24 / std::pow(t, 5);
         return std::array<double, 5>{c * i1, -s * i1 + c * i2, -c * i1 - 2 * s * i2 + c * i3,
                                      s * i1 - 3 * c * i2 - 3 * s * i3 + c * i4,
                                      c * i1 + 4 * s * i2 - 6 * c * i3 - 4 * s * i4 + c * i5};
       }},
      {"sqrt(t)",
       [](double t) {
         const double r = std::sqrt(t);
         return std::array<double, 5>{r, 0.5 / r, -0.25 / (r * t), 0.375 / (r * t * t), -0.9375 / (r * t * t * t)};
       }},
      {"t**2.5",
       [](double t) {
         return std::array<double, 5>{std::pow(t, 2.5), 2.5 * std::pow(t, 1.5), 3.75 * std::sqrt(t),
                                      1.875 / std::sqrt(t), -0.9375 / std::pow(t, 1.5)};
       }},
      {"atan(t)",
       [](double t) {
         const double u = 1 + t * t;
         return std::array<double, 5>{std::atan(t), 1 / u, -2 * t / (u * u), (6 * t * t - 2) / (u * u * u),
                                      24 * t * (1 - t * t) / (u * u * u * u)};
       }},
      {"asin(t/4)",
       [](double t) {
         const double x = t / 4, w = 1 - x * x;  // d/dx asin x = w^(-1/2), chain factor 1/4 per order
         const double d1 = std::pow(w, -0.5), d2 = x * std::pow(w, -1.5), d3 = (1 + 2 * x * x) * std::pow(w, -2.5),
                      d4 = (9 * x + 6 * x * x * x) * std::pow(w, -3.5);
         return std::array<double, 5>{std::asin(x), d1 / 4, d2 / 16, d3 / 64, d4 / 256};
       }},
      {"acos(t/4) + asin(t/4)", [](double) { return std::array<double, 5>{M_PI / 2, 0, 0, 0, 0}; }},
      {"tanh(t)",
       [](double t) {
         const double y = std::tanh(t), s = 1 - y * y;
         return std::array<double, 5>{y, s, -2 * y * s, s * (6 * y * y - 2), s * (16 * y - 24 * y * y * y)};
       }},
      {"cosh(t)^2 - sinh(t)^2", [](double) { return std::array<double, 5>{1, 0, 0, 0, 0}; }},
      {"tan(t) - sin(t)/cos(t)", [](double) { return std::array<double, 5>{0, 0, 0, 0, 0}; }},
      {"abs(t - 2)^3",
       [](double t) {
         const double x = t - 2, s = x < 0 ? -1 : 1;
         return std::array<double, 5>{std::abs(x * x * x), 3 * s * x * x, 6 * s * x, 6 * s, 0};
       }},
      {"2^t",
       [](double t) {
         const double l = std::log(2.0), v = std::pow(2.0, t);
         return std::array<double, 5>{v, l * v, l * l * v, l * l * l * v, l * l * l * l * v};
       }},
      {"-t^2 + pi", [](double t) { return std::array<double, 5>{-t * t + M_PI, -2 * t, -2, 0, 0}; }},
      {"1/(1 + t^-2)",  // t²/(1 + t²) = 1 − 1/(1 + t²)
       [](double t) {
         const double u = 1 + t * t;
         return std::array<double, 5>{1 - 1 / u, 2 * t / (u * u), (2 - 6 * t * t) / (u * u * u),
                                      24 * t * (t * t - 1) / (u * u * u * u),
                                      -24 * (5 * std::pow(t, 4) - 10 * t * t + 1) / std::pow(u, 5)};
       }},
  };
}

TEST(TimeExpression, DerivativesMatchTheirClosedForms) {
  for (const Case& c : Cases())
    for (double t : {0.3, 0.9, 1.7, 3.1}) {
      const TimeExpression f({c.text, "s.yaml", 1, "q_d[0]"});
      const auto got = f.Evaluate(t);
      const auto want = c.exact(t);
      for (int k = 0; k <= 4; ++k)
        EXPECT_NEAR(got[k], want[k], 1e-12 * (1 + std::abs(want[k]))) << c.text << " d^" << k << " at t = " << t;
    }
}

TEST(TimeExpression, ComplexEvaluationIsTheHolomorphicExtension) {
  // Im f^(k)(t + ih)/h = f^(k+1)(t) for h far below rounding.
  for (const Case& c : Cases()) {
    const TimeExpression f({c.text, "s.yaml", 1, "q_d[0]"});
    const double t = 1.3, h = kComplexStep;
    const auto real = f.Evaluate(t);
    const auto moved = f.Evaluate(std::complex<double>(t, h));
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(moved[k].imag() / h, real[k + 1], 1e-12 * (1 + std::abs(real[k + 1]))) << c.text << " d^" << k;
  }
}

// Each bad text, the fragment its message must contain.
TEST(TimeExpression, RejectsBadTextNamingFileLineKeyAndColumn) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"sin(x*t)", "'x'"},
      {"zeta(t)", "'zeta'"},
      {"1e400*t", "overflows"},
      {"1e-99999999*t", "underflows"},
      {"sin(t", "missing ')'"},
      {"t +", "operand"},
      {"t ) ", "unexpected ')'"},
      {"log(-1) + t", "not a real number"},
      {"1.2.3 * t", "malformed number"},
      {std::string(300, '(') + "t" + std::string(300, ')'), "nested deeper"},
      {"", "operand"},
      {"t $ 2", "unexpected '$'"},
  };
  for (const auto& [text, fragment] : bad) {
    try {
      TimeExpression({text, "s.yaml", 7, "trajectory.q_d[1]"});
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "s.yaml");
      EXPECT_EQ(e.line(), 7);
      EXPECT_EQ(e.key(), "trajectory.q_d[1]");
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("column"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace rlfj
