// The closed-loop simulator against closed forms and independent
// recursions: a linear flexible joint under a linear controller (matrix
// exponential), the sampled-data loop (ZOH plant map, Euler or exact
// controller step, quantisation, saturation), convergence on imi2 as the
// tolerances tighten, exactness of the desired motion under the exact
// feedforward, and failures that stop a run.
#include "runtime/simulator.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "runtime/plant.h"
#include "runtime/rigid_pd.h"
#include "runtime/robot_model.h"
#include "runtime/scenario.h"
#include "runtime/trajectory.h"
#include "tests/failing_controller.h"
#include "tests/linear_joint.h"

namespace rlfj {
namespace {

// Keeps the log in memory.
class Recorder final : public SimulationObserver {
 public:
  void Begin(const std::vector<std::string>& columns) override { this->columns = columns; }
  void Row(const std::vector<double>& values) override { rows.push_back(values); }
  int Col(const std::string& name) const {
    for (size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

// Tolerances well below the 1e-9 the linear tests ask for: the global error
// measured there is about 2000 rtol with a restart every sample period.
SimulationOptions TightContinuous(double t_final, double dt) {
  SimulationOptions o;
  o.t_final = t_final;
  o.output_interval = dt;
  o.rtol = 1e-13;
  o.atol = {1e-15};
  return o;
}

InitialState AtRest(int n) {
  return InitialState{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
                      std::vector<double>(n, 0.0)};
}

// Compares each logged row of the linear joint with x(t) from `exact`.
template <typename Exact>
double WorstLinearError(const Recorder& rec, const LinearJoint& lj, Exact exact) {
  const char* names[] = {"q1", "qdot1", "q_m1", "q_mdot1", "xi1"};
  double worst = 0;
  for (const auto& row : rec.rows) {
    const double t = row[0];
    const Eigen::Matrix<double, 5, 1> x = exact(t);
    for (int s = 0; s < 5; ++s) worst = std::max(worst, std::abs(row[rec.Col(names[s])] - x(s)) / (1 + std::abs(x(s))));
    const double delta = x(2) - row[rec.Col("q_d1")];
    const double u = -lj.Kp * delta - lj.Kd * (delta - x(4)) / lj.tau;
    worst = std::max(worst, std::abs(row[rec.Col("u1")] - u) / (1 + std::abs(u)));
  }
  return worst;
}

// (a) Step reference: x(t) = x_eq + e^{At} (x0 − x_eq), x_eq = (q_d, 0, q_d, 0, 0).
TEST(SimulatorTest, LinearJointStepMatchesMatrixExponential) {
  LinearJoint lj;
  const Plant plant(lj.robot, lj.p);
  const RigidPdController controller(lj.robot, lj.gains);
  const double qd = 0.5;
  const FourierTrajectory step(1.0, {{qd, {}, {}}});
  Recorder rec;
  const SimulationResult r = Simulate(plant, controller, step, AtRest(1), TightContinuous(5.0, 0.05), &rec);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(rec.rows.size(), 101u);
  Eigen::Matrix<double, 5, 1> x_eq, x0;
  x_eq << qd, 0, qd, 0, 0;
  x0 << 0, 0, 0, 0, -qd;  // ξ(0) = δ(0) = q_m(0) − q_d
  const Eigen::Matrix<double, 5, 5> A = lj.A();
  const double worst = WorstLinearError(
      rec, lj, [&](double t) -> Eigen::Matrix<double, 5, 1> { return x_eq + (A * t).exp() * (x0 - x_eq); });
  RecordProperty("worst_abs_error", ::testing::PrintToString(worst));
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(rec.rows.back()[0], 5.0, 1e-15);
}

// (a) Sinusoidal reference q_d = a sin(ωt): x = Im(X̂ e^{iωt}) + e^{At}(x0 − Im X̂),
// (iω − A) X̂ = b a.
TEST(SimulatorTest, LinearJointSinusoidMatchesClosedForm) {
  LinearJoint lj;
  const Plant plant(lj.robot, lj.p);
  const RigidPdController controller(lj.robot, lj.gains);
  const double a = 0.4, w = 3.0;
  const FourierTrajectory sine(w, {{0.0, {a}, {0.0}}});
  Recorder rec;
  const SimulationResult r = Simulate(plant, controller, sine, AtRest(1), TightContinuous(5.0, 0.05), &rec);
  ASSERT_TRUE(r.ok) << r.message;
  using C = std::complex<double>;
  const Eigen::Matrix<double, 5, 5> A = lj.A();
  const Eigen::Matrix<C, 5, 1> X =
      (C(0, w) * Eigen::Matrix<C, 5, 5>::Identity() - A.cast<C>()).partialPivLu().solve(lj.b().cast<C>() * a);
  Eigen::Matrix<double, 5, 1> x0 = Eigen::Matrix<double, 5, 1>::Zero();  // ξ(0) = δ(0) = 0
  const Eigen::Matrix<double, 5, 1> xp0 = X.imag();
  const double worst = WorstLinearError(rec, lj, [&](double t) -> Eigen::Matrix<double, 5, 1> {
    const Eigen::Matrix<double, 5, 1> xp = (X * std::exp(C(0, w * t))).imag();
    return xp + (A * t).exp() * (x0 - xp0);
  });
  RecordProperty("worst_abs_error", ::testing::PrintToString(worst));
  EXPECT_LT(worst, 1e-9);
}

// (c) Sampled data on the linear joint against an independent recursion: the
// plant over one period with u held is x+ = Φ x + Γ u with
// [Φ Γ; 0 1] = exp([A_p B_u; 0 0] T); the controller samples quantised
// q, q_m; u is saturated; ξ is advanced by forward Euler or exactly
// (ξ+ = δ + (ξ − δ) e^{−T/τ} for δ held, with q_d constant).
void CheckSampledLinear(ControllerDiscretisation disc, InterSampleMethod method, const Trajectory& traj,
                        double limit) {
  LinearJoint lj;
  const Plant plant(lj.robot, lj.p);
  const RigidPdController controller(lj.robot, lj.gains);
  SimulationOptions o = TightContinuous(2.0, 0.002);
  o.mode = SimulationMode::kSampledData;
  o.sample_rate = 500;
  o.discretisation = disc;
  o.inter_sample_method = method;
  o.measurement.link_counts_per_rev = 2000;
  o.measurement.motor_counts_per_rev = 1000;
  o.torque_limit = {limit};
  Recorder rec;
  const SimulationResult r = Simulate(plant, controller, traj, AtRest(1), o, &rec);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(rec.rows.size(), 1001u);
  EXPECT_EQ(r.samples, 1001);

  const double T = 1.0 / o.sample_rate;
  Eigen::Matrix<double, 5, 5> aug = Eigen::Matrix<double, 5, 5>::Zero();  // [A_p B_u; 0 0]
  aug(0, 1) = 1;
  aug(1, 0) = -lj.K / lj.I, aug(1, 1) = -lj.fv / lj.I, aug(1, 2) = lj.K / lj.I;
  aug(2, 3) = 1;
  aug(3, 0) = lj.K / lj.J, aug(3, 2) = -lj.K / lj.J, aug(3, 3) = -lj.B / lj.J, aug(3, 4) = 1 / lj.J;
  const Eigen::Matrix<double, 5, 5> E = (aug * T).exp();
  const Eigen::Matrix4d Phi = E.block<4, 4>(0, 0);
  const Eigen::Vector4d Gamma = E.block<4, 1>(0, 4);
  const double dl = 2 * std::numbers::pi / 2000, dm = 2 * std::numbers::pi / 1000;

  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  double xi = 0;
  double worst_state = 0, worst_u = 0;
  int saturated = 0;
  for (size_t k = 0; k < rec.rows.size(); ++k) {
    const auto& row = rec.rows[k];
    const double t = static_cast<double>(k) * T;
    ASSERT_NEAR(row[0], t, 1e-12);
    const double q_meas = dl * std::round(x(0) / dl), qm_meas = dm * std::round(x(2) / dm);
    const double qd = traj.At(t)[0][0];
    const double delta = qm_meas - qd;
    if (k == 0) xi = delta;  // InitialState: ξ(0) = δ(0)
    const double u_cmd = -lj.Kp * delta - lj.Kd * (delta - xi) / lj.tau;
    const double u = std::clamp(u_cmd, -limit, limit);
    saturated += u != u_cmd;
    EXPECT_NEAR(row[rec.Col("q_meas1")], q_meas, 1e-12) << "k=" << k;
    EXPECT_NEAR(row[rec.Col("q_m_meas1")], qm_meas, 1e-12) << "k=" << k;
    const char* names[] = {"q1", "qdot1", "q_m1", "q_mdot1"};
    for (int s = 0; s < 4; ++s)
      worst_state = std::max(worst_state, std::abs(row[rec.Col(names[s])] - x(s)) / (1 + std::abs(x(s))));
    worst_state = std::max(worst_state, std::abs(row[rec.Col("xi1")] - xi) / (1 + std::abs(xi)));
    worst_u = std::max({worst_u, std::abs(row[rec.Col("u1")] - u), std::abs(row[rec.Col("u_cmd1")] - u_cmd)});
    if (disc == ControllerDiscretisation::kForwardEuler)
      xi += T * (delta - xi) / lj.tau;
    else
      xi = delta + (xi - delta) * std::exp(-T / lj.tau);
    x = Phi * x + Gamma * u;
  }
  EXPECT_GT(saturated, 0) << "the torque limit must be hit for this test to mean anything";
  EXPECT_LT(worst_state, 1e-9);
  EXPECT_LT(worst_u, 1e-7);
  ::testing::Test::RecordProperty("worst_state_error", ::testing::PrintToString(worst_state));
  ::testing::Test::RecordProperty("saturated_samples", saturated);
}

TEST(SimulatorTest, SampledLinearEulerMatchesZohRecursion) {
  CheckSampledLinear(ControllerDiscretisation::kForwardEuler, InterSampleMethod::kAdamsFixedPoint,
                     FourierTrajectory(3.0, {{0.5, {0.4}, {0.0}}}), 8.0);
}

TEST(SimulatorTest, SampledLinearExactMatchesZohRecursion) {
  CheckSampledLinear(ControllerDiscretisation::kExact, InterSampleMethod::kAdamsFixedPoint,
                     FourierTrajectory(1.0, {{0.5, {}, {}}}), 8.0);
}

TEST(SimulatorTest, SampledLinearBdfMatchesZohRecursion) {
  CheckSampledLinear(ControllerDiscretisation::kForwardEuler, InterSampleMethod::kBdfNewton,
                     FourierTrajectory(3.0, {{0.5, {0.4}, {0.0}}}), 8.0);
  CheckSampledLinear(ControllerDiscretisation::kExact, InterSampleMethod::kBdfNewton,
                     FourierTrajectory(1.0, {{0.5, {}, {}}}), 8.0);
}

TEST(SimulatorTest, SampledLinearErkMatchesZohRecursion) {
  CheckSampledLinear(ControllerDiscretisation::kForwardEuler, InterSampleMethod::kExplicitRungeKutta,
                     FourierTrajectory(3.0, {{0.5, {0.4}, {0.0}}}), 8.0);
  CheckSampledLinear(ControllerDiscretisation::kExact, InterSampleMethod::kExplicitRungeKutta,
                     FourierTrajectory(1.0, {{0.5, {}, {}}}), 8.0);
}

// inter_sample_method auto: ρ T at t0 is the spectral radius of the held
// field's Jacobian times T. For the linear joint that field is known: with
// u held (Euler step) it is the plant's A_p, with the exact step the filter
// ξ̇ = (δ_k − ξ)/τ is added, decoupled (δ_k is held), eigenvalue −1/τ.
TEST(SimulatorTest, AutoInterSampleMethodMeasuresStiffnessPerPeriod) {
  LinearJoint lj;
  const Plant plant(lj.robot, lj.p);
  const double T = 1.0 / 500;
  Eigen::Matrix4d Ap = Eigen::Matrix4d::Zero();
  Ap(0, 1) = 1;
  Ap(1, 0) = -lj.K / lj.I, Ap(1, 1) = -lj.fv / lj.I, Ap(1, 2) = lj.K / lj.I;
  Ap(2, 3) = 1;
  Ap(3, 0) = lj.K / lj.J, Ap(3, 2) = -lj.K / lj.J, Ap(3, 3) = -lj.B / lj.J;
  const double rho_plant = Ap.eigenvalues().cwiseAbs().maxCoeff();
  ASSERT_LT(rho_plant * T, 1.0) << "the plant must be non-stiff at this rate for the test to mean anything";
  const FourierTrajectory traj(1.0, {{0.5, {0.4}, {0.0}}});
  auto run = [&](ControllerDiscretisation disc, InterSampleMethod method, double tau, Recorder* rec) {
    RigidPdGains g = lj.gains;
    g.tau = {tau};
    const RigidPdController controller(lj.robot, g);
    SimulationOptions o = TightContinuous(0.2, 0.002);
    o.mode = SimulationMode::kSampledData;
    o.sample_rate = 1 / T;
    o.discretisation = disc;
    o.inter_sample_method = method;
    const SimulationResult r = Simulate(plant, controller, traj, AtRest(1), o, rec);
    EXPECT_TRUE(r.ok) << r.message;
    return r;
  };
  Recorder auto_rec, erk_rec, bdf_rec;
  const SimulationResult euler = run(ControllerDiscretisation::kForwardEuler, InterSampleMethod::kAuto, 0.01, &auto_rec);
  EXPECT_NEAR(euler.inter_sample_stiffness, rho_plant * T, 1e-9 * rho_plant * T);
  EXPECT_EQ(euler.inter_sample_method, InterSampleMethod::kExplicitRungeKutta);
  run(ControllerDiscretisation::kForwardEuler, InterSampleMethod::kExplicitRungeKutta, 0.01, &erk_rec);
  EXPECT_EQ(auto_rec.rows, erk_rec.rows) << "auto runs the method it picked";

  const double tau = 1e-4;  // 1/τ = 1e4 1/s: ρ T = 20
  Recorder auto_exact_rec;
  const SimulationResult exact = run(ControllerDiscretisation::kExact, InterSampleMethod::kAuto, tau, &auto_exact_rec);
  EXPECT_NEAR(exact.inter_sample_stiffness, std::max(rho_plant, 1 / tau) * T, 1e-9 / tau * T);
  EXPECT_EQ(exact.inter_sample_method, InterSampleMethod::kBdfNewton);
  EXPECT_GT(exact.stats.jac_evals, 0);
  run(ControllerDiscretisation::kExact, InterSampleMethod::kBdfNewton, tau, &bdf_rec);
  EXPECT_EQ(auto_exact_rec.rows, bdf_rec.rows);
}

Scenario ShippedRigidPd(double duration) {
  Scenario s = LoadScenario("scenarios/rigid_pd_imi2.yaml");
  s.options.t_final = s.options.t0 + duration;
  return s;
}

// (c) On imi2: logged measurements are whole encoder/resolver counts, within
// half a count of the truth; the applied torque never exceeds the limit and
// equals the commanded one when that is inside.
TEST(SimulatorTest, SampledImi2QuantisesAndSaturates) {
  Scenario s = ShippedRigidPd(2.0);
  SimulationOptions& o = s.options;
  o.mode = SimulationMode::kSampledData;
  o.rtol = 1e-8;
  o.atol = {1e-8};
  o.measurement.link_counts_per_rev = 20000;
  o.measurement.motor_counts_per_rev = 4096;
  o.torque_limit = {25.0, 4.0};
  const Plant plant(*s.robot, s.plant);
  Recorder rec;
  const SimulationResult r = Simulate(plant, *s.controller, *s.trajectory, s.initial, o, &rec);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.samples, 5001);
  EXPECT_EQ(r.stats.reinits, 4999);  // one per sample period after the first
  const double quantum[2] = {2 * std::numbers::pi / 20000, 2 * std::numbers::pi / 4096};
  int saturated = 0;
  for (const auto& row : rec.rows)
    for (int i = 1; i <= 2; ++i) {
      const std::string k = std::to_string(i);
      const double counts = row[rec.Col("q_meas" + k)] / quantum[0];
      const double motor_counts = row[rec.Col("q_m_meas" + k)] / quantum[1];
      EXPECT_NEAR(counts, std::round(counts), 1e-6);
      EXPECT_NEAR(motor_counts, std::round(motor_counts), 1e-6);
      EXPECT_LE(std::abs(row[rec.Col("q_meas" + k)] - row[rec.Col("q" + k)]), quantum[0] / 2 + 1e-12);
      const double u = row[rec.Col("u" + k)], u_cmd = row[rec.Col("u_cmd" + k)], limit = o.torque_limit[i - 1];
      EXPECT_LE(std::abs(u), limit);
      if (std::abs(u_cmd) <= limit) {
        EXPECT_EQ(u, u_cmd);
      } else {
        ++saturated;
        EXPECT_EQ(u, std::copysign(limit, u_cmd));
      }
    }
  EXPECT_GT(saturated, 0);
}

// (c) The inter-sample integration on imi2 (nonlinear plant, rigid_pd over the
// chirp's transient at 2.5 kHz) against a reference with far tighter
// tolerances (BDF/Newton at rtol = atol = 1e-13): with the default
// Adams/fixed-point method the logged plant (and, for the exact step,
// controller) states converge as rtol tightens 1e-8 → 1e-10 → 1e-12, and at
// the shipped scenarios' rtol 1e-10 they are no further from the reference
// than BDF/Newton's. Encoders exact: a quantised sample that lands on the
// other side of a count boundary would change u by a whole count's worth and
// measure the quantiser, not the integrator.
void CheckSampledImi2AgainstTightReference(ControllerDiscretisation disc) {
  const Scenario s0 = ShippedRigidPd(2.0);
  auto run = [&](InterSampleMethod method, double tol, SimulationResult* result) {
    Scenario s = s0;
    SimulationOptions& o = s.options;
    o.mode = SimulationMode::kSampledData;
    o.discretisation = disc;
    o.measurement.link_counts_per_rev = 0;
    o.inter_sample_method = method;
    o.rtol = tol;
    o.atol = {tol};
    Recorder rec;
    *result = Simulate(Plant(*s.robot, s.plant), *s.controller, *s.trajectory, s.initial, o, &rec);
    EXPECT_TRUE(result->ok) << result->message;
    return rec;
  };
  std::vector<std::string> columns = {"q1", "q2", "q_m1", "q_m2", "qdot1", "qdot2", "q_mdot1", "q_mdot2"};
  if (disc == ControllerDiscretisation::kExact) columns.insert(columns.end(), {"xi1", "xi2"});
  SimulationResult r;
  const Recorder ref = run(InterSampleMethod::kBdfNewton, 1e-13, &r);
  auto difference = [&](const Recorder& rec) {
    EXPECT_EQ(rec.rows.size(), ref.rows.size());
    double worst = 0;
    for (size_t k = 0; k < std::min(rec.rows.size(), ref.rows.size()); ++k)
      for (const std::string& c : columns)
        worst = std::max(worst, std::abs(rec.rows[k][rec.Col(c)] - ref.rows[k][ref.Col(c)]));
    return worst;
  };
  double previous = 1e300, adams_at_1e10 = 0;
  for (double tol : {1e-8, 1e-10, 1e-12}) {
    const double worst = difference(run(InterSampleMethod::kAdamsFixedPoint, tol, &r));
    EXPECT_EQ(r.stats.jac_evals, 0) << "the fixed-point iteration needs no Jacobian";
    EXPECT_EQ(r.stats.lin_setups, 0);
    ::testing::Test::RecordProperty("adams_max_difference_rtol_" + std::to_string(static_cast<int>(-std::log10(tol))),
                                    ::testing::PrintToString(worst));
    EXPECT_LT(worst, previous / 10) << "rtol " << tol;
    previous = worst;
    if (tol == 1e-10) adams_at_1e10 = worst;
  }
  EXPECT_LT(previous, 1e-8);
  const double bdf_at_1e10 = difference(run(InterSampleMethod::kBdfNewton, 1e-10, &r));
  EXPECT_GE(r.stats.jac_evals, r.stats.reinits) << "BDF/Newton forms a Jacobian after every CVodeReInit";
  ::testing::Test::RecordProperty("bdf_max_difference_rtol_10", ::testing::PrintToString(bdf_at_1e10));
  EXPECT_LE(adams_at_1e10, bdf_at_1e10);

  // The explicit Runge-Kutta method with its step carried across samples, at
  // the shipped rtol 1e-10: within the issue's 1e-7 of the reference, no
  // further from it than Adams, with no restart (the Euler step: one step per
  // period, seven right-hand sides: the first stage at the new u and six).
  // (Measured: 1.3e-9 (Euler step), 8.1e-9 (exact), at the level where Adams
  // at 1e-12 meets the reference, i.e. the reference's own error.)
  const double erk_at_1e10 = difference(run(InterSampleMethod::kExplicitRungeKutta, 1e-10, &r));
  ::testing::Test::RecordProperty("erk_max_difference_rtol_10", ::testing::PrintToString(erk_at_1e10));
  ::testing::Test::RecordProperty("erk_steps", ::testing::PrintToString(r.stats.steps));
  EXPECT_EQ(r.stats.jac_evals, 0);
  EXPECT_LT(erk_at_1e10, 1e-7);
  EXPECT_LE(erk_at_1e10, adams_at_1e10);
  if (disc == ControllerDiscretisation::kForwardEuler) {
    EXPECT_LE(r.stats.steps, r.samples + 10) << "the step size is carried across samples";
    EXPECT_LE(r.stats.rhs_evals, 7 * r.samples + 20);
  }
}

TEST(SimulatorTest, SampledImi2EulerConvergesToTightReference) {
  CheckSampledImi2AgainstTightReference(ControllerDiscretisation::kForwardEuler);
}

TEST(SimulatorTest, SampledImi2ExactConvergesToTightReference) {
  CheckSampledImi2AgainstTightReference(ControllerDiscretisation::kExact);
}

TEST(SimulatorTest, MeasurementNoiseIsSeededAndDeterministic) {
  auto run = [](std::uint64_t seed) {
    Scenario s = ShippedRigidPd(0.1);
    s.options.mode = SimulationMode::kSampledData;
    s.options.rtol = 1e-8;
    s.options.atol = {1e-8};
    s.options.measurement.link_noise_std = 1e-3;
    s.options.measurement.motor_noise_std = 1e-3;
    s.options.measurement.noise_seed = seed;
    s.options.output_interval = 1.0 / 2500;
    Recorder rec;
    EXPECT_TRUE(Simulate(Plant(*s.robot, s.plant), *s.controller, *s.trajectory, s.initial, s.options, &rec).ok);
    return rec;
  };
  const Recorder a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_NE(a.rows, c.rows);
  // The noise is there: q_meas − q spreads well beyond the 1/2-count quantisation error.
  double sum_sq = 0;
  for (const auto& row : a.rows) sum_sq += std::pow(row[a.Col("q_meas1")] - row[a.Col("q1")], 2);
  EXPECT_NEAR(std::sqrt(sum_sq / static_cast<double>(a.rows.size())), 1e-3, 2.5e-4);
}

// (b) Continuous mode on imi2 with rigid_pd over the chirp's transient: the
// logged states approach a reference run (rtol 1e-12) as rtol tightens
// 1e-6 → 1e-8 → 1e-10.
TEST(SimulatorTest, ContinuousImi2ConvergesAsTolerancesTighten) {
  auto run = [](double tol) {
    Scenario s = ShippedRigidPd(8.0);
    s.options.rtol = tol;
    s.options.atol = {tol};
    Recorder rec;
    const SimulationResult r =
        Simulate(Plant(*s.robot, s.plant), *s.controller, *s.trajectory, s.initial, s.options, &rec);
    EXPECT_TRUE(r.ok) << r.message;
    return rec;
  };
  const Recorder ref = run(1e-12);
  double previous = 1e300;
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    const Recorder rec = run(tol);
    ASSERT_EQ(rec.rows.size(), ref.rows.size());
    double worst = 0;
    for (size_t k = 0; k < rec.rows.size(); ++k)
      for (const char* c : {"q1", "q2", "q_m1", "q_m2"})
        worst = std::max(worst, std::abs(rec.rows[k][rec.Col(c)] - ref.rows[k][ref.Col(c)]));
    RecordProperty("max_difference_rtol_" + std::to_string(static_cast<int>(-std::log10(tol))),
                   ::testing::PrintToString(worst));
    EXPECT_LT(worst, previous / 10) << "rtol " << tol;
    previous = worst;
  }
  EXPECT_LT(previous, 1e-6);
}

// With the exact flexible-joint feedforward and the reference q_md, the
// desired motion (q_d, q_md, ξ = 0) solves the closed loop exactly, so from
// the default initial state the simulated error stays at integration-error
// level through the whole chirp.
TEST(SimulatorTest, ExactFeedforwardTracksToIntegrationAccuracy) {
  const RobotModel& robot = FindRobot("imi2");
  const RigidPdController controller(robot, {{400, 40}, {60, 4}, {0.002, 0.002}, RigidPdFeedforward::kFlexible});
  const SmoothStartChirp traj({{1.0, 1.0}, {2.5, 2.5}, {0.01, 0.01}});
  SimulationOptions o;
  o.t_final = 20;
  o.output_interval = 0.01;
  Recorder rec;
  const SimulationResult r = Simulate(Plant(robot, TrueParameters(robot)), controller, traj, {}, o, &rec);
  ASSERT_TRUE(r.ok) << r.message;
  double worst = 0;
  for (const auto& row : rec.rows)
    worst = std::max({worst, std::abs(row[rec.Col("e1")]), std::abs(row[rec.Col("e2")])});
  RecordProperty("max_abs_error_rad", ::testing::PrintToString(worst));
  EXPECT_LT(worst, 1e-7);
}

// (d) The run stops at the failure with a message naming time and cause; every
// row before it has been logged.
TEST(SimulatorTest, ControllerErrorStopsTheRun) {
  const RobotModel& robot = FindRobot("imi2");
  const testing::FailsAtOneSecond controller;
  const SmoothStartEnvelope traj({{1.0, 1.0}, {2.5, 2.5}, {0.01, 0.01}});
  for (SimulationMode mode : {SimulationMode::kContinuous, SimulationMode::kSampledData}) {
    SimulationOptions o;
    o.mode = mode;
    o.t_final = 3;
    o.output_interval = 0.01;
    o.rtol = 1e-8;
    o.atol = {1e-8};
    Recorder rec;
    const SimulationResult r = Simulate(Plant(robot, TrueParameters(robot)), controller, traj, {}, o, &rec);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.message.find("deliberate failure"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("fails_at_1"), std::string::npos) << r.message;
    ASSERT_FALSE(rec.rows.empty());
    EXPECT_LT(rec.rows.back()[0], 1.0);
    EXPECT_GE(rec.rows.back()[0], 0.99 - 1e-12);
    EXPECT_LE(r.t_reached, 1.0);
    EXPECT_GE(r.t_reached, 0.99 - 1e-12);
    // Stopped where the controller failed, not after max_steps null steps.
    EXPECT_LT(r.stats.steps, 20000);
  }
}

TEST(SimulatorTest, TooManyStepsIsACvodeFailure) {
  Scenario s = ShippedRigidPd(1.0);
  s.options.max_steps = 3;
  Recorder rec;
  const SimulationResult r =
      Simulate(Plant(*s.robot, s.plant), *s.controller, *s.trajectory, s.initial, s.options, &rec);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("CV_TOO_MUCH_WORK"), std::string::npos) << r.message;
  EXPECT_EQ(rec.rows.size(), 1u);  // the initial state only
}

// initial_state: held_equilibrium on a gravity-loaded joint held at q = 0.5:
// the plant starts deflected by the static load, K_m (q_m − q) = m g l sin q,
// and with the controller's states settled the loop stays there: u = m g l
// sin q and e = 0 for the whole run (to the integrator's tolerance). The
// default start, the same plant state with the filters at the paper's zero
// initial state, leaves that equilibrium (the start transient this option
// removes).
TEST(SimulatorTest, HeldEquilibriumStartStaysAtTheStaticDeflection) {
  const std::string base = R"(robot: spong1
controller:
  name: psfb
  gains: {k: 2, Psi: 1, k_L: 10, k_m: 10, alpha1: 1, alpha2: 1, alpha3: 1, k_f1: 2, k_f2: 4,
          k_n2: 1e-3, k_n3: 1e-3, k_n4: 1e-3, k_n5: 1e-3, k_n6: 1e-3, Gamma: 0, Gamma_L: 0, Gamma_f: 0,
          Phi_v_hat0: nominal, theta_L_hat0: nominal, theta_f_hat0: nominal}
trajectory: {type: fourier, omega_f: 1, joints: [{offset: 0.5, a: [], b: []}]}
duration: 1
outputs: {log_rate: 100}
)";
  const double mgl = 10, K_m = 100, held = mgl * std::sin(0.5);
  double worst_u[2] = {0, 0}, worst_e[2] = {0, 0};
  for (int held_start = 0; held_start < 2; ++held_start) {
    const Scenario s = ParseScenario(base + (held_start ? "initial_state: held_equilibrium\n" : ""), "held.yaml");
    EXPECT_EQ(s.initial.held_equilibrium, held_start == 1);
    Recorder rec;
    const SimulationResult r =
        Simulate(Plant(*s.robot, s.plant), *s.controller, *s.trajectory, s.initial, s.options, &rec);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_NEAR(rec.rows[0][rec.Col("deflection1")], held / K_m, 1e-15);
    for (const auto& row : rec.rows) {
      worst_u[held_start] = std::max(worst_u[held_start], std::abs(row[rec.Col("u1")] - held));
      worst_e[held_start] = std::max(worst_e[held_start], std::abs(row[rec.Col("e1")]));
    }
  }
  EXPECT_LT(worst_u[1], 1e-6 * held);
  EXPECT_LT(worst_e[1], 1e-9);
  EXPECT_GT(worst_u[0], 0.1 * held);  // the default start does leave it
}

TEST(SimulatorTest, RejectsInconsistentOptions) {
  Scenario s = ShippedRigidPd(1.0);
  const Plant plant(*s.robot, s.plant);
  SimulationOptions o = s.options;
  o.atol = {1e-8, 1e-8};
  EXPECT_THROW(Simulate(plant, *s.controller, *s.trajectory, s.initial, o, nullptr), std::invalid_argument);
  o = s.options;
  o.t_final = o.t0;
  EXPECT_THROW(Simulate(plant, *s.controller, *s.trajectory, s.initial, o, nullptr), std::invalid_argument);
  InitialState bad;
  bad.q = {0.0};
  EXPECT_THROW(Simulate(plant, *s.controller, *s.trajectory, bad, s.options, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace rlfj
