#ifndef RLFJ_VERIFY_GAIN_ANALYSIS_H_
#define RLFJ_VERIFY_GAIN_ANALYSIS_H_

#include <complex>
#include <string>
#include <utility>
#include <vector>

#include "runtime/robot_model.h"
#include "verify/controller_checks.h"

namespace rlfj::verify {

// The sufficient gain condition (79) of Theorem 1 with diagonal gains (minima
// over the joints):
//   min{λ_min(K_m) α1 Ψ, λ_min(K_m) α3 Ψ, α2, 1, k_L, k_m} > 1/(α2 k_n1) + Σ_{i=2..6} 1/k_ni.
// k_n1 enters only through k = (1 + k_n1 ζ1²)/m1 (29), with bounds ζ1, m1 the
// paper does not give, so the right side is reported without 1/(α2 k_n1): a
// lower bound, which is enough to show a violation.
struct GainCondition {
  std::vector<std::pair<std::string, double>> lhs_terms, rhs_terms;
  double lhs = 0, rhs_lower_bound = 0;
  bool violated = false;  // lhs <= rhs_lower_bound: (79) fails whatever k_n1 is
};
GainCondition EvaluateCondition79(const RobotModel& robot, const std::vector<double>& gains);

// Closed-loop state (q, q̇, q_m, q̇_m, x) at rest at q_d0 with the desired
// trajectory held there: q = q_d0, q_m = q + K_m⁻¹ G(q) (static deflection),
// velocities zero, the controller's filters at their steady state (psfb) or
// its observer at the plant's state (ofb), and the adaptive estimates moved
// from the gains' initial values to where the adaptation settles while q_d0
// is held (the controller's torque there is G(q)): an equilibrium of the
// closed loop also under gravity, whenever the adaptation gains allow one
// (Linearisation::equilibrium_residual reports how exactly).
ClosedLoopPoint RestPoint(const RobotModel& robot, const std::vector<double>& gains, const std::vector<double>& q_d0,
                          const std::string& kind = "psfb");

// Eigenvalues of the Jacobian of the closed-loop vector field (plant +
// generated controller, true parameters) at `at`, by complex step: exact to
// rounding. Sorted by decreasing real part.
//
// At rest the adaptation states (w, θ̂_L, θ̂_f: n·p + 6n of them) are neutral:
// nothing depends on them while the errors vanish, so their columns of the
// Jacobian are zero and they contribute exact zero eigenvalues (exact ones of
// the sampled map). Stability is decided on the other modes.
//
// Eigenvalues come from LAPACK's balancing dgeevx (verify/eigenvalues.h): the
// Jacobians of high-gain loops have entries over 12+ orders of magnitude, and
// an unbalanced solver loses digits of the slow modes that decide stability.
// Each eigenvalue carries its condition number and an error bound; a verdict
// is uncertain when a non-neutral eigenvalue lies within its bound of the
// stability margin (Re λ = 0 here, |λ| = 1 for the sampled map).
struct Linearisation {
  std::vector<std::complex<double>> eigenvalues;
  std::vector<double> condition, error_bound;  // per eigenvalue, same order (Eigenvalue)
  double equilibrium_residual = 0;  // ‖Ẋ‖∞ at the point (0 at an equilibrium)
  // max_i |Ẋ_i| / Σ_j |∂Ẋ_i/∂X_j| ulp_j, ulp_j one ulp of the largest entry of
  // X_j's block: the residual against what moving every state by one such ulp
  // changes in the vector field (to first order). Up to
  // 16: the point is an equilibrium to the rounding of its states, which high
  // gains amplify (docs/arms.md, "Gravity: the held equilibrium"); far above:
  // it is not an equilibrium.
  double residual_in_ulps = 0;
  bool at_rounding() const { return residual_in_ulps <= 16; }
  int size = 0;
  int neutral = 0;                  // eigenvalues with |λ| < 1e-9
  std::complex<double> rightmost;   // the non-neutral eigenvalue with the largest real part
  double rightmost_error = 0;       // its error bound
  bool verdict_uncertain = false;   // a non-neutral eigenvalue with |Re λ| <= its error bound
  double fastest = 0;               // max |λ| (the stiffness a simulation or a sampler faces)
  bool stable() const { return rightmost.real() < 0; }
};
Linearisation LineariseClosedLoop(const RobotModel& robot, const ClosedLoopPoint& at);

// How the controller state is advanced over one sample period T while the
// measurements y = (q, q_m) are held: x+ = x + T f(x, y) (forward Euler, what
// a sampled C controller does), the exact flow of ẋ = f(x, y) with y held, or
// backward Euler x+ = x + T f(x+, y).
enum class Discretisation { kForwardEuler, kExact, kBackwardEuler };
const char* DiscretisationName(Discretisation d);

// The sampled-data loop linearised at `at` (an equilibrium): the plant over one
// period with u held (exact zero-order-hold discretisation of its Jacobian),
// u_k and the controller step computed from the samples of q, q_m. Stable iff
// the spectral radius is below 1.
struct SampledLinearisation {
  double sample_rate = 0;
  Discretisation scheme = Discretisation::kForwardEuler;
  double spectral_radius = 0;  // over the non-neutral eigenvalues
  int neutral = 0;             // eigenvalues with |λ − 1| < 1e-8 (the adaptation states)
  std::vector<std::complex<double>> eigenvalues;  // of the one-period map, by decreasing modulus
  std::vector<double> condition, error_bound;     // per eigenvalue, same order (Eigenvalue)
  // The radius is known to ± this: max over the non-neutral eigenvalues of
  // |λ| ± their error bounds.
  double spectral_radius_error = 0;
  bool verdict_uncertain = false;  // 1 lies within spectral_radius ± spectral_radius_error
  bool stable() const { return spectral_radius < 1; }
};
SampledLinearisation LineariseSampledData(const RobotModel& robot, const ClosedLoopPoint& at, double sample_rate,
                                          Discretisation scheme);

// Human-readable report of the three, naming unstable and poorly damped
// modes; `c` is (79) for the PSFB, null for the OFB (whose (97) needs a run).
std::string FormatGainReport(const RobotModel& robot, const GainCondition* c, const Linearisation& lin,
                             const std::vector<SampledLinearisation>& sampled = {}, double damping_threshold = 0.05);

// What `rlfj verify gains` reports for a scenario's gains: (79) for the PSFB
// (the OFB's (97) needs ζ1 of (26), which only a run can estimate: rlfj
// verify lyapunov), the continuous linearisation at rest at q_d0 and the
// sampled-data one at each rate with the forward-Euler, exact and
// backward-Euler controller steps (in that order per rate).
struct GainAnalysis {
  bool has_condition = false;
  GainCondition condition;
  Linearisation continuous;
  std::vector<SampledLinearisation> sampled;
  // (79) not violated, and both the continuous and the first sampled loop stable.
  bool passed() const {
    return !(has_condition && condition.violated) && continuous.stable() &&
           (sampled.empty() || sampled.front().stable());
  }
};
GainAnalysis AnalyseGains(const RobotModel& robot, const std::string& kind, const std::vector<double>& packed,
                          const std::vector<double>& q_d0, const std::vector<double>& rates);

}  // namespace rlfj::verify

#endif  // RLFJ_VERIFY_GAIN_ANALYSIS_H_
