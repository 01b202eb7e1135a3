#ifndef RLFJ_VERIFY_OFB_LYAPUNOV_H_
#define RLFJ_VERIFY_OFB_LYAPUNOV_H_

#include <string>
#include <vector>

#include "runtime/robot_model.h"
#include "verify/check_result.h"
#include "verify/controller_checks.h"

namespace rlfj::verify {

// The Lyapunov function V5 (94) of the output-feedback controller at one
// closed-loop point, with the true plant (docs/ofb.md, section 5).
struct LyapunovPoint {
  double V = 0;         // V5 (94)
  double V_dot = 0;     // dV5/dt along the closed-loop vector field, by complex step
  double V_dot_terms = 0;  // the right-hand side (V̇5) of docs/ofb.md: the analysis' terms after cancellation
  double terms_scale = 0;  // largest |term| of that sum
  double flow_scale = 0;   // Σ_j |∂V5/∂X_j Ẋ_j| (RateScales): the scale of the complex step's rounding
  double z2 = 0;        // ‖z‖², z = (η, Tanh(e), Tanh(e_f), η_L, η_a)
  double chi = 0, x = 0;  // ‖χ‖ of (31') and ‖x‖ = ‖(η, Tanh(e), Tanh(e_f))‖ (27)
  double m = 0;         // λ_min(M(q))
  // Every error signal (Tanh e, y, η, η_L, η_a, x̃) within kRestUlps ulps of
  // the states it is a difference of: the closed loop at rest to rounding,
  // where V5 and its terms are rounding too and the identity is not judged.
  bool at_rest = false;
};
inline constexpr double kRestUlps = 1e4;

// The sufficient condition (97) with ζ1 and m1 estimated on a set of points:
// ζ1 = max ‖χ‖/‖x‖ (26), m1 = min λ_min(M), k_n1 = (k m1 − 1)/ζ1² from (29)
// (k must be one scalar), β = min{α1 Ψ λ_min(K_m), α3 Ψ λ_min(K_m), α2, k_s}
// − 1/(α2 k_n1) − 1/k_n7 − 1/k_n8; (97) holds when β > 0 (and k_n1 > 0,
// Γ positive definite, k scalar).
struct Condition97 {
  double zeta1 = 0, m1 = 0, k_n1 = 0, lhs = 0, rhs = 0, beta = 0;
  bool scalar_k = true, gamma_positive = true, holds = false;
};

struct LyapunovCheck {
  std::vector<LyapunovPoint> points;
  Condition97 condition;
  VerifyReport report;  // identity (V̇5), and V̇5 ≤ −β‖z‖² where (97) holds
};

// Evaluates V5 at `points` (ofb points: gains, plant and controller states,
// jet), checks the exact identity V̇5 = (terms of the analysis) at each
// (residual relative to the larger of the terms and of the flow's components
// of V̇5, so that stiff gains whose huge components cancel are judged by their
// rounding; points at rest to rounding are counted, not judged), and — when
// (97) holds for these points — V̇5 ≤ −β‖z‖² with V̇5
// from the terms (exact by the identity, and free of that cancellation). Points in time order (from
// a run) also get "V5 non-increasing between consecutive points" when (97)
// holds and `ordered` is set. `identity` = false skips the complex-step
// identity: with gains as stiff as (97) demands, the flow's components of V̇5
// reach 1e7 times V̇5 and their imaginary parts cancel beyond what double
// precision resolves (the identity is algebraic in the gains, so checking it
// at moderate gains covers these). Throws std::invalid_argument for non-ofb
// points.
LyapunovCheck CheckOfbLyapunov(const RobotModel& robot, const std::vector<ClosedLoopPoint>& points,
                               bool ordered = false, bool identity = true);

// `pt` with its gains replaced by `gains` (ofb layout, packed) and its tanh-filter
// state p moved so that y = p − k e is unchanged: the same plant and filter
// state under other gains.
ClosedLoopPoint WithGains(const RobotModel& robot, const ClosedLoopPoint& pt, const std::vector<double>& gains);

// Report lines for a check: the table of VerifyReport plus ζ1, m1, k_n1, β.
std::string FormatLyapunovCheck(const LyapunovCheck& check);

}  // namespace rlfj::verify

#endif  // RLFJ_VERIFY_OFB_LYAPUNOV_H_
