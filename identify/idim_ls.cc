#include "identify/idim_ls.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "identify/estimate_summary.h"

namespace rlfj::identify {
namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The stacked equations A x = b, two blocks of n rows per sample (link
// equations, then actuator equations); equation(r) = row r mod 2n.
struct LinearSystem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  int equations_per_sample = 0;
  int equation(long row) const { return static_cast<int>(row % equations_per_sample); }
};

LinearSystem Assemble(const RobotModel& robot, const ParameterLayout& l, const ProcessedSignals& s) {
  const int n = robot.dof, p_b = robot.num_base_params, K = s.samples();
  LinearSystem sys;
  sys.equations_per_sample = 2 * n;
  sys.A.setZero(2L * n * K, l.size());
  sys.b.setZero(2L * n * K);
  RowMajorMatrix Y(n, p_b);
  Eigen::VectorXd q(n), qd(n), qdd(n);
  for (int k = 0; k < K; ++k) {
    q = s.q.row(k).transpose(), qd = s.qd.row(k).transpose(), qdd = s.qdd.row(k).transpose();
    robot.f.regressor(q.data(), qd.data(), qdd.data(), Y.data());
    const long row = 2L * n * k;
    for (int i = 0; i < n; ++i) {
      const double deflection = s.q_m(k, i) - s.q(k, i);
      // Link: Y θ_b − K_m (q_m − q) = 0.
      sys.A.row(row + i).head(p_b) = Y.row(i);
      sys.A(row + i, l.K_m(i)) = -deflection;
      // Actuator: J q̈_m + B q̇_m + K_m (q_m − q) = u.
      sys.A(row + n + i, l.J(i)) = s.q_mdd(k, i);
      sys.A(row + n + i, l.B(i)) = s.q_md(k, i);
      sys.A(row + n + i, l.K_m(i)) = deflection;
      sys.b[row + n + i] = s.u(k, i);
    }
  }
  return sys;
}

// Least squares on the column-scaled system A D⁻¹ (D = column norms; 1 for a
// zero column, whose singular value then is 0): Householder QR, then the SVD
// of the small triangular factor, whose singular values and right singular
// vectors are those of A D⁻¹.
struct ScaledSolution {
  Eigen::VectorXd x;         // unscaled solution
  Eigen::VectorXd D;         // column scales
  Eigen::VectorXd singular;  // descending
  Eigen::MatrixXd V;         // right singular vectors (scaled coordinates)
};

ScaledSolution SolveScaled(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  ScaledSolution s;
  s.D = A.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < s.D.size(); ++j)
    if (!(s.D[j] > 0)) s.D[j] = 1;
  const Eigen::MatrixXd As = A * s.D.cwiseInverse().asDiagonal();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(As);
  const Eigen::Index P = A.cols();
  const Eigen::MatrixXd R = qr.matrixQR().topRows(P).triangularView<Eigen::Upper>();
  const Eigen::VectorXd Qtb = (qr.householderQ().adjoint() * b).head(P);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  s.singular = svd.singularValues();
  s.V = svd.matrixV();
  Eigen::VectorXd inv(P);
  for (Eigen::Index i = 0; i < P; ++i) inv[i] = s.singular[i] > 0 ? 1 / s.singular[i] : 0;
  const Eigen::VectorXd xs = s.V * inv.asDiagonal() * svd.matrixU().transpose() * Qtb;
  s.x = xs.cwiseQuotient(s.D);
  return s;
}

// Singular vector i of the scaled regressor as a combination of the named
// unknowns: the entries that matter are chosen in scaled coordinates (their
// share of the direction), their coefficients given in physical units
// (v_j / D_j: the combination of the parameters themselves).
WeakDirection Direction(const ScaledSolution& s, const ParameterLayout& l, Eigen::Index i) {
  const Eigen::Index P = s.singular.size();
  const Eigen::VectorXd v = s.V.col(i);
  const Eigen::VectorXd d = v.cwiseQuotient(s.D);
  const double v_max = v.cwiseAbs().maxCoeff();
  double d_max = 0;
  for (Eigen::Index j = 0; j < P; ++j)
    if (std::abs(v[j]) >= 0.1 * v_max) d_max = std::max(d_max, std::abs(d[j]));
  WeakDirection w;
  w.relative_singular_value = s.singular[i] / s.singular[0];
  for (Eigen::Index j = 0; j < P; ++j) {
    if (std::abs(v[j]) < 0.1 * v_max) continue;
    w.names.push_back(l.names[static_cast<size_t>(j)]);
    w.coefficients.push_back(d[j] / d_max);
  }
  return w;
}

// The `count` directions of the smallest singular values, smallest first.
std::vector<WeakDirection> WeakestDirections(const ScaledSolution& s, const ParameterLayout& l, int count) {
  std::vector<WeakDirection> out;
  const Eigen::Index P = s.singular.size();
  for (Eigen::Index i = P - 1; i >= 0 && static_cast<int>(out.size()) < count; --i) out.push_back(Direction(s, l, i));
  return out;
}

// Throws NotIdentifiableError when the scaled regressor has singular values
// below tolerance × the largest.
void CheckRank(const ScaledSolution& s, const ParameterLayout& l, double tolerance, const std::string& file) {
  const Eigen::Index P = s.singular.size();
  std::vector<std::string> names, directions;
  std::vector<bool> named(static_cast<size_t>(P), false);
  for (Eigen::Index i = 0; i < P; ++i) {
    if (s.singular[i] >= tolerance * s.singular[0]) continue;
    const WeakDirection w = Direction(s, l, i);
    for (const std::string& name : w.names) {
      const size_t j = static_cast<size_t>(std::find(l.names.begin(), l.names.end(), name) - l.names.begin());
      if (named[j]) continue;
      named[j] = true;
      const std::string& expr = l.expressions[j];
      names.push_back(expr.empty() || expr == name ? name : name + " (" + expr + ")");
    }
    directions.push_back(FormatDirection(w));
  }
  if (names.empty()) return;
  std::string list, dirs;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  for (const std::string& d : directions) dirs += (dirs.empty() ? "" : "; ") + d;
  std::vector<std::string> plain;
  for (Eigen::Index j = 0; j < P; ++j)
    if (named[static_cast<size_t>(j)]) plain.push_back(l.names[static_cast<size_t>(j)]);
  throw NotIdentifiableError(
      file,
      fmt::format("parameters not identifiable from this log: {}. The column-scaled regressor has {} singular "
                  "value(s) below {:.1e} x the largest; moving the parameters along {} changes no equation. The "
                  "log does not excite them: use an excitation that moves every joint over several frequencies.",
                  list, directions.size(), tolerance, dirs),
      plain);
}

// One scalar equation a·x − b of the scaled, weighted system.
class RowCost final : public ceres::CostFunction {
 public:
  RowCost(const double* a, double b, int size) : a_(a), b_(b), size_(size) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(size);
  }
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    double r = -b_;
    for (int j = 0; j < size_; ++j) r += a_[j] * x[0][j];
    residual[0] = r;
    if (jacobians && jacobians[0]) std::copy(a_, a_ + size_, jacobians[0]);
    return true;
  }

 private:
  const double* a_;
  double b_;
  int size_;
};

double Median(std::vector<double>* v) {
  const size_t mid = v->size() / 2;
  std::nth_element(v->begin(), v->begin() + static_cast<long>(mid), v->end());
  return (*v)[mid];
}

// Of the values in *v (reordered).
double MedianAbsoluteDeviation(std::vector<double>* v) {
  const double median = Median(v);
  for (double& x : *v) x = std::abs(x - median);
  return Median(v);
}

// The joint count matches and there are at least MinIdimSamples samples.
void CheckSignals(const RobotModel& robot, const ProcessedSignals& signals) {
  if (signals.dof() != robot.dof)
    throw std::invalid_argument("IDIM-LS: the signals have " + std::to_string(signals.dof()) + " joints, robot '" +
                                robot.name + "' has " + std::to_string(robot.dof));
  if (signals.samples() < MinIdimSamples(robot))
    throw InputError(signals.file, 0, "",
                     "too few samples for IDIM-LS: " + std::to_string(signals.samples()) + ", at least " +
                         std::to_string(MinIdimSamples(robot)) + " are needed");
}

// The system with each row divided by its equation's residual scale σ_e.
struct WeightedSystem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
};

// σ_e = 1.4826 × the median absolute deviation of equation e's residuals at
// the unweighted solution x: equal to the standard deviation for Gaussian
// residuals, and robust, so that outliers set neither the weights nor the
// Huber threshold.
WeightedSystem Weigh(const LinearSystem& sys, const Eigen::VectorXd& x) {
  const long m = sys.A.rows();
  const int E = sys.equations_per_sample;
  const Eigen::VectorXd r1 = sys.b - sys.A * x;
  std::vector<std::vector<double>> by_equation(static_cast<size_t>(E));
  for (long r = 0; r < m; ++r) by_equation[static_cast<size_t>(sys.equation(r))].push_back(r1[r]);
  // A floor far below any physical torque, so that exact data cannot divide by zero.
  const double floor = 1e-12 * std::max(1.0, sys.b.cwiseAbs().maxCoeff());
  std::vector<double> sigma;
  for (std::vector<double>& v : by_equation) sigma.push_back(std::max(1.4826 * MedianAbsoluteDeviation(&v), floor));
  Eigen::VectorXd w(m);
  for (long r = 0; r < m; ++r) w[r] = 1 / sigma[static_cast<size_t>(sys.equation(r))];
  return {w.asDiagonal() * sys.A, w.cwiseProduct(sys.b)};
}

// The weighted problem for Ceres in the scaled coordinates x_s = D x: its
// Jacobian is the column-scaled regressor, whose conditioning was checked
// (the covariance's SVD then works on that matrix, not on the raw one).
// Warm-started at the unconstrained solution projected on the bounds.
struct BoundedProblem {
  RowMajorMatrix As;
  Eigen::VectorXd xs;
  std::unique_ptr<ceres::LossFunction> loss;
  ceres::Problem problem;

  BoundedProblem(const WeightedSystem& w, const ScaledSolution& s, const ParameterLayout& l, double huber_delta)
      : As(w.A * s.D.cwiseInverse().asDiagonal()), xs(s.D.cwiseProduct(s.x)), problem(Options()) {
    const int P = l.size();
    const Eigen::VectorXd& D = s.D;
    for (int j = 0; j < P; ++j) xs[j] = std::max(xs[j], D[j] * l.lower_bounds[static_cast<size_t>(j)]);
    if (huber_delta > 0) loss = std::make_unique<ceres::HuberLoss>(huber_delta);
    for (long r = 0; r < As.rows(); ++r)
      problem.AddResidualBlock(new RowCost(As.row(r).data(), w.b[r], P), loss.get(), xs.data());
    for (int j = 0; j < P; ++j)
      if (std::isfinite(l.lower_bounds[static_cast<size_t>(j)]))
        problem.SetParameterLowerBound(xs.data(), j, D[j] * l.lower_bounds[static_cast<size_t>(j)]);
  }

  ceres::Solver::Summary Solve(int max_iterations) {
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = max_iterations;
    so.function_tolerance = 1e-14;
    so.gradient_tolerance = 1e-14;
    so.parameter_tolerance = 1e-12;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable())
      throw std::runtime_error("IDIM-LS: Ceres did not converge: " + summary.BriefReport());
    return summary;
  }

 private:
  static ceres::Problem::Options Options() {
    ceres::Problem::Options o;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }
};

}  // namespace

int MinIdimSamples(const RobotModel& robot) {
  const int unknowns = robot.num_base_params + 3 * robot.dof;
  return std::max(50, (10 * unknowns + 2 * robot.dof - 1) / (2 * robot.dof));
}

Identification IdentifyIdimLs(const RobotModel& robot, const ProcessedSignals& signals, const IdimOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckSignals(robot, signals);
  Identification id;
  id.method = "idim-ls";
  id.layout = MakeLayout(robot);
  const ParameterLayout& l = id.layout;
  const LinearSystem sys = Assemble(robot, l, signals);

  // Pass 1, unweighted: the residual level of each equation.
  const ScaledSolution first = SolveScaled(sys.A, sys.b);
  CheckRank(first, l, options.rank_tolerance, signals.file);
  const WeightedSystem w = Weigh(sys, first.x);
  // Pass 2, weighted.
  const ScaledSolution second = SolveScaled(w.A, w.b);
  CheckRank(second, l, options.rank_tolerance, signals.file);
  id.condition_number = second.singular[0] / second.singular[l.size() - 1];
  id.weakest = WeakestDirections(second, l, options.weak_directions);

  BoundedProblem bounded(w, second, l, options.huber_delta);
  const ceres::Solver::Summary summary = bounded.Solve(options.max_iterations);
  id.solver_report = summary.BriefReport();
  id.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;

  EstimateInput in;
  in.robot = &robot;
  in.problem = &bounded.problem;
  in.x_s = bounded.xs.data();
  in.scaling = Scaling::ColumnNorms(second.D);
  const Eigen::VectorXd x = in.scaling.ToPhysical(in.x_s);
  in.weighted_square_sum = (w.b - w.A * x).squaredNorm();  // s² from the weighted residuals
  in.unknowns = l.size();
  in.residuals = sys.b - sys.A * x;
  in.equations_per_sample = sys.equations_per_sample;
  in.q = &signals.q;
  in.mass_matrix_samples = options.mass_matrix_samples;
  SummariseEstimate(in, l, &id);
  for (int i = 0; i < robot.dof; ++i) id.residual_names.push_back("link " + std::to_string(i + 1));
  for (int i = 0; i < robot.dof; ++i) id.residual_names.push_back("actuator " + std::to_string(i + 1));
  id.samples = signals.samples();
  id.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return id;
}

}  // namespace rlfj::identify
