#ifndef RLFJ_CORE_COMPLEX_STEP_H_
#define RLFJ_CORE_COMPLEX_STEP_H_

#include <complex>

namespace rlfj {

// Complex-step differentiation: for f holomorphic near the real x,
//   f'(x) dx = Im f(x + i h dx) / h + O(h²),
// with no difference taken, so h can lie far below rounding and the
// derivative is exact to rounding. One step for the whole project: 1e-30
// leaves h² (1e-60) far below rounding, keeps products of two perturbed
// quantities far from underflow, and represents h·f' for derivatives down to
// about 1e-270.
inline constexpr double kComplexStep = 1e-30;

// x + i h dx: the point at which f is evaluated.
inline std::complex<double> ComplexStepped(double x, double dx = 1.0) { return {x, kComplexStep * dx}; }

// The derivative carried by a value computed at ComplexStepped points.
inline double ComplexStepDerivative(const std::complex<double>& f) { return f.imag() / kComplexStep; }

}  // namespace rlfj

#endif  // RLFJ_CORE_COMPLEX_STEP_H_
