#ifndef RLFJ_VERIFY_CLOSED_LOOP_H_
#define RLFJ_VERIFY_CLOSED_LOOP_H_

#include <Eigen/Dense>
#include <complex>
#include <type_traits>
#include <vector>

#include "runtime/robot_model.h"

namespace rlfj {

// Everything the checks need at one closed-loop point: the controller's
// intermediates, u and ẋ, and the plant accelerations of eq. (1).
template <typename S>
struct ClosedLoopEval {
  std::vector<S> inter, u, x_dot;
  std::vector<S> q_ddot, q_m_ddot;
  int status = 0;
};

// The generated PSFB controller closed around the true plant of eq. (1), for
// double or std::complex<double> (complex-step derivatives).
template <typename S>
class ClosedLoop {
 public:
  explicit ClosedLoop(const RobotModel& r) : r_(r), n_(r.dof) {}

  ClosedLoopEval<S> operator()(const std::vector<S>& q, const std::vector<S>& qdot, const std::vector<S>& qm,
                     const std::vector<S>& qmdot, const std::vector<S>& x, const std::vector<S>& jet,
                     const std::vector<S>& gains) const {
    const auto& psfb = Fns();
    ClosedLoopEval<S> ev;
    ev.inter.resize(r_.psfb.num_intermediates);
    ev.u.resize(n_);
    ev.x_dot.resize(r_.psfb.num_states);
    ev.status = psfb.intermediates(jet.data(), q.data(), qm.data(), x.data(), gains.data(), ev.inter.data());
    if (ev.status) return ev;
    ev.status = psfb.derivative(jet.data(), q.data(), qm.data(), x.data(), gains.data(), ev.u.data(), ev.x_dot.data());
    // Plant, eq. (1).
    std::vector<S> theta(r_.theta_true.begin(), r_.theta_true.end()), M(n_ * n_), h(n_), f(n_);
    const auto& mf = Model();
    mf.mass_matrix(q.data(), theta.data(), M.data());
    mf.coriolis_gravity(q.data(), qdot.data(), theta.data(), h.data());
    mf.friction(qdot.data(), theta.data(), f.data());
    using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
    using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
    Mat Mm(n_, n_);
    Vec rhs(n_);
    ev.q_m_ddot.resize(n_);
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) Mm(i, j) = M[i * n_ + j];
      const S spring = r_.K_m[i] * (qm[i] - q[i]);
      rhs[i] = spring - h[i] - f[i];
      ev.q_m_ddot[i] = (ev.u[i] - r_.B[i] * qmdot[i] - spring) / r_.J[i];
    }
    const Vec qdd = Mm.partialPivLu().solve(rhs);
    ev.q_ddot.assign(qdd.data(), qdd.data() + n_);
    return ev;
  }

 private:
  const PsfbFunctions<S>& Fns() const {
    if constexpr (std::is_same_v<S, double>) return r_.psfb.f; else return r_.psfb.c;
  }
  const ModelFunctions<S>& Model() const {
    if constexpr (std::is_same_v<S, double>) return r_.f; else return r_.c;
  }
  const RobotModel& r_;
  int n_;
};

}  // namespace rlfj

#endif  // RLFJ_VERIFY_CLOSED_LOOP_H_
