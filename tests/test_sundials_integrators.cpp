// The SUNDIALS integrators (IDA and ARKStep) through the SecondOrderSystem seam: convergence
// against exact solutions, the trapezoidal rule at a fixed step, failure reports, counters, and
// sparsity patterns that change at and between breakpoints.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "solvers/integrator.hpp"
#include "solvers/second_order_newton.hpp"
#include "solvers/sundials_support.hpp"
#include "tests/support/two_mass_chain.hpp"

namespace monovbi {
namespace {

using monovbi::testing::TwoMassChain;

struct StateHistory {
  std::vector<double> t;
  std::vector<Vector> u, v;
};

StateHistory integrate(const IntegratorOptions& options, SecondOrderSystem& system,
                       const Vector& u0, const Vector& v0, const std::vector<double>& times,
                       SolverCounters* counters = nullptr) {
  StateHistory history;
  const SolverCounters done = make_integrator(options)->integrate(
      system, u0, v0, times, [&](double t, const Vector& u, const Vector& v, const Vector&) {
        history.t.push_back(t);
        history.u.push_back(u);
        history.v.push_back(v);
      });
  if (counters) *counters = done;
  return history;
}

/// t_k = k·t_end/intervals, k = 0..intervals.
std::vector<double> times_in_intervals(double t_end, int intervals) {
  std::vector<double> times;
  for (int k = 0; k <= intervals; ++k) times.push_back(t_end * k / intervals);
  return times;
}

IntegratorOptions adaptive(const std::string& name, double rtol) {
  IntegratorOptions options;
  options.name = name;
  options.rtol = rtol;
  options.atol = 1e-2 * rtol;           // displacements of about 1 cm
  options.atol_velocity = 1e-1 * rtol;  // velocities of about 10 cm/s
  return options;
}

/// max_k ‖x_k − y_k‖∞ / max_k ‖y_k‖∞.
double relative_state_difference(const std::vector<Vector>& x, const std::vector<Vector>& y) {
  double difference = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    difference = std::max(difference, (x[k] - y[k]).lpNorm<Eigen::Infinity>());
    scale = std::max(scale, y[k].lpNorm<Eigen::Infinity>());
  }
  return difference / scale;
}

Vector chain_start_u() { return Eigen::Vector2d(0.01, -0.005); }
Vector chain_start_v() { return Eigen::Vector2d(0.0, 0.1); }

/// TwoMassChain's exact displacements at the history's times.
std::vector<Vector> exact_chain_displacements(const TwoMassChain& chain, const StateHistory& history) {
  std::vector<Vector> exact;
  for (double t : history.t) {
    Eigen::Vector2d u, v;
    chain.exact(t, chain_start_u(), chain_start_v(), u, v);
    exact.emplace_back(u);
  }
  return exact;
}

class SundialsIntegrator : public ::testing::TestWithParam<std::string> {};

// Exact solution: TwoMassChain::exact, the matrix exponential of the forced first-order system
// augmented with the forcing oscillator. The max error in u over 0–2 s must fall at every step
// of rtol = 1e-3, 1e-5, 1e-7, 1e-9 and be below 1e-6 of the peak displacement at 1e-9.
TEST_P(SundialsIntegrator, ErrorFallsAsToleranceTightens) {
  TwoMassChain chain;
  const std::vector<double> times = times_in_intervals(2.0, 200);
  std::vector<double> errors;
  for (double rtol : {1e-3, 1e-5, 1e-7, 1e-9}) {
    const StateHistory history =
        integrate(adaptive(GetParam(), rtol), chain, chain_start_u(), chain_start_v(), times);
    errors.push_back(relative_state_difference(history.u, exact_chain_displacements(chain, history)));
    std::printf("%s rtol %.0e: max relative error in u %.3e\n", GetParam().c_str(), rtol,
                errors.back());
  }
  for (std::size_t k = 1; k < errors.size(); ++k) EXPECT_LT(errors[k], errors[k - 1]) << k;
  EXPECT_LT(errors.back(), 1e-6);
}

// Exact solution: none needed; max_steps = 3 cannot reach 2 s, and the SolverError must say
// when (a finite time inside the run) and why (SUNDIALS' flag name).
TEST_P(SundialsIntegrator, ImpossibleStepBudgetThrowsSolverError) {
  IntegratorOptions options = adaptive(GetParam(), 1e-8);
  options.max_steps = 3;
  TwoMassChain chain;
  try {
    integrate(options, chain, chain_start_u(), chain_start_v(), times_in_intervals(2.0, 20));
    FAIL() << "no SolverError";
  } catch (const SolverError& error) {
    EXPECT_EQ(error.flag, GetParam() == "ida" ? "IDA_TOO_MUCH_WORK" : "ARK_TOO_MUCH_WORK");
    EXPECT_TRUE(std::isfinite(error.time));
    EXPECT_GE(error.time, 0.0);
    EXPECT_LT(error.time, 2.0);
    EXPECT_NE(std::string(error.what()).find(error.flag), std::string::npos) << error.what();
    std::printf("%s\n", error.what());
  }
}

/// TwoMassChain whose residual throws once t passes 0.3 s.
class FailingChain final : public testing::OnTwoMassChain {
 public:
  void residual(double t, const Vector& u, const Vector& v, const Vector& a,
                Vector& r) const override {
    if (t > 0.3) throw std::runtime_error("model left its domain");
    chain_.residual(t, u, v, a, r);
  }
};

// Exact solution: none needed; an exception thrown by the model inside a SUNDIALS callback must
// not unwind through SUNDIALS' C code, but come out as a SolverError carrying its message.
TEST_P(SundialsIntegrator, ModelExceptionBecomesSolverError) {
  FailingChain chain;
  try {
    integrate(adaptive(GetParam(), 1e-6), chain, chain_start_u(), chain_start_v(), times_in_intervals(1.0, 10));
    FAIL() << "no SolverError";
  } catch (const SolverError& error) {
    EXPECT_EQ(error.flag, GetParam() == "ida" ? "IDA_RES_FAIL" : "ARK_RHSFUNC_FAIL");
    EXPECT_NE(std::string(error.what()).find("model left its domain"), std::string::npos)
        << error.what();
    EXPECT_GT(error.time, 0.2);  // the last step reached or the stage being tried
    EXPECT_LT(error.time, 0.4);
    std::printf("%s\n", error.what());
  }
}

// Exact solution: none needed; the counters of a TwoMassChain run must be positive and
// consistent with each other (every Jacobian is factored, every step iterates at least once).
TEST_P(SundialsIntegrator, CountersArePositiveAndConsistent) {
  TwoMassChain chain;
  SolverCounters c;
  integrate(adaptive(GetParam(), 1e-7), chain, chain_start_u(), chain_start_v(), times_in_intervals(2.0, 200), &c);
  EXPECT_GT(c.steps, 0);
  EXPECT_GE(c.residual_evaluations, c.steps);
  EXPECT_GE(c.nonlinear_iterations, c.steps);
  EXPECT_GE(c.jacobian_evaluations, 1);
  EXPECT_GE(c.factorizations, c.jacobian_evaluations);
  EXPECT_EQ(c.symbolic_analyses, 1);  // one pattern, no restarts
  EXPECT_GE(c.failures, 0);
  EXPECT_LT(c.failures, c.steps);
  EXPECT_GT(c.wall_s, 0.0);
  if (GetParam() == "ida") {
    EXPECT_EQ(c.factorizations, c.jacobian_evaluations);  // IDA evaluates J at every setup
  }
}

INSTANTIATE_TEST_SUITE_P(IdaAndArkode, SundialsIntegrator, ::testing::Values("ida", "arkode"),
                         [](const auto& test) { return test.param; });

/// The trapezoidal rule on y' = A y + g(t), y = [u; v], with A and g taken from the system
/// through the seam (K and C from its tangent, f from its residual at rest): each step solves
/// (I − h/2 A) y₊ = (I + h/2 A) y + h/2 (g(t) + g(t + h)) densely.
std::vector<Eigen::VectorXd> trapezoidal_rule(const SecondOrderSystem& system, const Vector& u0,
                                              const Vector& v0, double h, int steps,
                                              int steps_per_output) {
  const Index n = system.size();
  const Vector zero = Vector::Zero(n);
  const auto tangent = [&](TangentCoefficients c) {
    SparseMatrix G;
    system.tangent(0.0, zero, zero, c, G);
    return Eigen::MatrixXd(G);
  };
  const Eigen::MatrixXd inverse_mass = system.mass_diagonal().cwiseInverse().asDiagonal();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -inverse_mass * tangent({.stiffness = 1.0});
  A.bottomRightCorner(n, n) = -inverse_mass * tangent({.damping = 1.0});
  const auto g = [&](double t) {
    Vector r(n);
    system.residual(t, zero, zero, zero, r);  // r = −f at rest
    Vector result = Vector::Zero(2 * n);
    result.tail(n) = -inverse_mass * r;
    return result;
  };
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2 * n, 2 * n);
  const Eigen::PartialPivLU<Eigen::MatrixXd> implicit_part(I - 0.5 * h * A);
  Vector y(2 * n);
  y << u0, v0;
  std::vector<Eigen::VectorXd> outputs{y};
  for (int step = 1; step <= steps; ++step) {
    const double t = (step - 1) * h;
    y = implicit_part.solve((I + 0.5 * h * A) * y + 0.5 * h * (g(t) + g(t + h)));
    if (step % steps_per_output == 0) outputs.push_back(y);
  }
  return outputs;
}

// Exact solution: the trapezoidal rule itself (trapezoidal_rule above). ARKStep with the
// "trapezoid" table at a fixed step h = 2⁻¹⁰ s must reproduce it at the output times (every 16
// steps, all exact binary fractions, so that outputs fall on step points) to round-off.
TEST(ArkodeTrapezoid, EqualsTheTrapezoidalRuleAtAFixedStep) {
  TwoMassChain chain;
  const double h = 1.0 / 1024.0;
  IntegratorOptions options;
  options.name = "arkode";
  options.table = "trapezoid";
  options.fixed_step = h;
  const StateHistory history =
      integrate(options, chain, chain_start_u(), chain_start_v(), times_in_intervals(2.0, 128));
  const std::vector<Eigen::VectorXd> expected =
      trapezoidal_rule(chain, chain_start_u(), chain_start_v(), h, 2048, 16);
  ASSERT_EQ(history.t.size(), expected.size());
  std::vector<Vector> states;
  for (std::size_t k = 0; k < history.t.size(); ++k) {
    Vector y(4);
    y << history.u[k], history.v[k];
    states.push_back(y);
  }
  const double difference = relative_state_difference(states, expected);
  std::printf("arkode trapezoid vs trapezoidal rule: max relative difference %.3e\n", difference);
  EXPECT_LT(difference, 1e-12);
}

// Exact solution: none needed; a table name ARKODE does not know, or a table without an error
// estimate at an adaptive step, is refused when the integrator is made.
TEST(ArkodeTables, UnknownOrUnusableTablesAreRefused) {
  IntegratorOptions options;
  options.name = "arkode";
  options.table = "NO_SUCH_TABLE";
  try {
    make_integrator(options);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("NO_SUCH_TABLE"), std::string::npos);
  }
  options.table = "trapezoid";
  EXPECT_THROW(make_integrator(options), std::invalid_argument);
  options.table = "ARKODE_ESDIRK324L2SA_4_2_3";
  EXPECT_NO_THROW(make_integrator(options));
}

/// Three grounded masses; a coupling spring–damper runs from mass 0 to mass 1 before t_switch
/// and to mass 2 after it, so the tangent's pattern changes. Jump: the attachment moves at once
/// and t_switch is a breakpoint. Smooth: it is handed over by a C² ramp over 0.2 s with no
/// breakpoint, the pattern holding both couplings during the ramp.
class SwitchingChain final : public SecondOrderSystem {
 public:
  enum class Mode { jump, smooth };
  static constexpr double t_switch = 0.5, ramp = 0.2;
  static constexpr std::array<double, 3> mass{1.0, 2.0, 1.5}, k_ground{300.0, 200.0, 250.0},
      c_ground{0.3, 0.2, 0.25};
  static constexpr double k_coupling = 150.0, c_coupling = 0.1, force = 3.0, omega = 9.0;

  explicit SwitchingChain(Mode mode) : mode_(mode) { mass_ << mass[0], mass[1], mass[2]; }

  Index size() const override { return 3; }
  const Vector& mass_diagonal() const override { return mass_; }

  void residual(double t, const Vector& u, const Vector& v, const Vector& a,
                Vector& r) const override {
    r = mass_.cwiseProduct(a) + dense(t, {.damping = 1.0}) * v + dense(t, {.stiffness = 1.0}) * u;
    r[0] -= force * std::sin(omega * t);
  }

  void tangent(double t, const Vector&, const Vector&, TangentCoefficients c,
               SparseMatrix& G) const override {
    std::vector<Triplet> entries;
    for (Index i = 0; i < 3; ++i)
      entries.emplace_back(i, i,
                           c.mass * mass[i] + c.damping * c_ground[i] + c.stiffness * k_ground[i]);
    for (Index partner : partners(pattern_epoch(t))) {
      const double value = weight(t, partner) * (c.damping * c_coupling + c.stiffness * k_coupling);
      entries.emplace_back(0, 0, value);
      entries.emplace_back(partner, partner, value);
      entries.emplace_back(0, partner, -value);  // kept when zero: the pattern is the epoch's
      entries.emplace_back(partner, 0, -value);
    }
    G.resize(3, 3);
    G.setFromTriplets(entries.begin(), entries.end());
    G.makeCompressed();
  }

  std::uint64_t pattern_epoch(double t) const override {
    if (t < t_switch) return 0;
    if (mode_ == Mode::smooth && t < t_switch + ramp) return 1;
    return 2;
  }

  std::vector<double> breakpoints(double t0, double t1) const override {
    if (mode_ == Mode::jump && t0 < t_switch && t_switch < t1) return {t_switch};
    return {};
  }

  std::span<const Subsystem> subsystems() const override { return parts_; }

  void subsystem_tangent(std::size_t, TangentCoefficients c, SparseMatrix& G) const override {
    tangent(0.0, Vector::Zero(3), Vector::Zero(3), c, G);
  }

  void interaction_forces(double t, const Vector& u, const Vector& v, Vector& F) const override {
    F.resize(2);
    for (Index partner : {1, 2})
      F[partner - 1] = weight(t, partner) *
                       (k_coupling * (u[partner] - u[0]) + c_coupling * (v[partner] - v[0]));
  }

  std::string unknown_name(Index i) const override { return "mass " + std::to_string(i) + " u"; }

  /// Jump mode only: the exact (u, v) at t from (u0, v0) at 0, the matrix exponential of each
  /// time-invariant piece, augmented with the forcing oscillator (s' = Ω c, c' = −Ω s).
  void exact(double t, const Vector& u0, const Vector& v0, Vector& u, Vector& v) const {
    Eigen::Matrix<double, 8, 1> z;
    z << u0, v0, 0.0, 1.0;
    const double first = std::min(t, t_switch);
    const Eigen::Matrix<double, 8, 8> before = first_order(0.0) * first;
    z = before.exp() * z;
    if (t > t_switch) {
      const Eigen::Matrix<double, 8, 8> after = first_order(t_switch) * (t - t_switch);
      z = after.exp() * z;
    }
    u = z.head<3>();
    v = z.segment<3>(3);
  }

 private:
  /// The partners of mass 0 whose coupling entries the pattern of this epoch stores.
  static std::vector<Index> partners(std::uint64_t epoch) {
    if (epoch == 0) return {1};
    if (epoch == 1) return {1, 2};
    return {2};
  }

  /// The share of the coupling that goes to partner at t.
  double weight(double t, Index partner) const {
    double to_second = t < t_switch ? 0.0 : 1.0;
    if (mode_ == Mode::smooth) {
      const double x = std::clamp((t - t_switch) / ramp, 0.0, 1.0);
      to_second = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
    }
    return partner == 2 ? to_second : 1.0 - to_second;
  }

  Eigen::Matrix3d dense(double t, TangentCoefficients c) const {
    SparseMatrix G;
    tangent(t, Vector::Zero(3), Vector::Zero(3), c, G);
    return Eigen::Matrix3d(G);
  }

  /// The first-order system matrix of the piece that starts at t_piece.
  Eigen::Matrix<double, 8, 8> first_order(double t_piece) const {
    const Eigen::Matrix3d inverse_mass = mass_.cwiseInverse().asDiagonal();
    Eigen::Matrix<double, 8, 8> A = Eigen::Matrix<double, 8, 8>::Zero();
    A.block<3, 3>(0, 3).setIdentity();
    A.block<3, 3>(3, 0) = -inverse_mass * dense(t_piece, {.stiffness = 1.0});
    A.block<3, 3>(3, 3) = -inverse_mass * dense(t_piece, {.damping = 1.0});
    A(3, 6) = force / mass[0];
    A(6, 7) = omega;
    A(7, 6) = -omega;
    return A;
  }

  Mode mode_;
  Vector mass_ = Vector(3);
  std::array<Subsystem, 1> parts_{Subsystem{"all", 0, 3}};
};

Vector switching_u0() { return Eigen::Vector3d(0.01, 0.0, -0.01); }
Vector switching_v0() { return Eigen::Vector3d(0.0, 0.05, 0.0); }

IntegratorOptions tight(const std::string& name) {
  IntegratorOptions options;
  options.name = name;
  options.rtol = 1e-10;
  options.atol = 1e-13;
  options.atol_velocity = 1e-12;
  return options;
}

// Exact solution: SwitchingChain::exact, the matrix exponential of each time-invariant piece
// on either side of the breakpoint t = 0.5 s, where the spring moves from mass 1 to mass 2 and
// the pattern epoch changes. Both integrators must match it and each other to 1e-6, and KLU must
// have analysed the pattern at least twice.
TEST(PatternChange, AtABreakpointBothIntegratorsMatchTheExactSolution) {
  SwitchingChain chain(SwitchingChain::Mode::jump);
  for (int intervals : {200, 30}) {  // with 0.5 s among the output times, and between two
    SCOPED_TRACE(intervals);
    const std::vector<double> times = times_in_intervals(2.0, intervals);
    SolverCounters ida_counters, arkode_counters;
    const StateHistory ida =
        integrate(tight("ida"), chain, switching_u0(), switching_v0(), times, &ida_counters);
    const StateHistory arkode =
        integrate(tight("arkode"), chain, switching_u0(), switching_v0(), times, &arkode_counters);
    std::vector<Vector> exact;
    for (double t : times) {
      Vector u, v;
      chain.exact(t, switching_u0(), switching_v0(), u, v);
      exact.push_back(u);
    }
    const double ida_error = relative_state_difference(ida.u, exact);
    const double arkode_error = relative_state_difference(arkode.u, exact);
    const double difference = relative_state_difference(ida.u, arkode.u);
    std::printf(
        "breakpoint, %d outputs: ida error %.3e, arkode error %.3e, ida vs arkode %.3e; "
        "analyses %ld and %ld\n",
        intervals, ida_error, arkode_error, difference, ida_counters.symbolic_analyses,
        arkode_counters.symbolic_analyses);
    EXPECT_LT(ida_error, 1e-6);
    EXPECT_LT(arkode_error, 1e-6);
    EXPECT_LT(difference, 1e-6);
    EXPECT_GE(ida_counters.symbolic_analyses, 2);
    EXPECT_GE(arkode_counters.symbolic_analyses, 2);
  }
}

// Exact solution: none in closed form (the coupling stiffness varies in time); IDA (BDF) and
// ARKStep (ESDIRK), which share only the model, must agree to 1e-6 at tight tolerances. The
// pattern changes twice with no breakpoint, so only the epoch check in the Jacobian callbacks
// makes KLU re-analyse: at least three analyses each.
TEST(PatternChange, BetweenBreakpointsTheIntegratorsAgree) {
  SwitchingChain chain(SwitchingChain::Mode::smooth);
  const std::vector<double> times = times_in_intervals(2.0, 200);
  SolverCounters ida_counters, arkode_counters;
  const StateHistory ida =
      integrate(tight("ida"), chain, switching_u0(), switching_v0(), times, &ida_counters);
  const StateHistory arkode =
      integrate(tight("arkode"), chain, switching_u0(), switching_v0(), times, &arkode_counters);
  const double difference = relative_state_difference(ida.u, arkode.u);
  std::printf("smooth hand-over: ida vs arkode %.3e; analyses %ld and %ld\n", difference,
              ida_counters.symbolic_analyses, arkode_counters.symbolic_analyses);
  EXPECT_LT(difference, 1e-6);
  EXPECT_GE(ida_counters.symbolic_analyses, 3);
  EXPECT_GE(arkode_counters.symbolic_analyses, 3);
}

// ---------------------------------------------------------------------------------------------
// The Newton systems on n unknowns (solvers/second_order_newton.hpp)

/// M, K and C given as dense matrices (K and C not symmetric), every entry stored.
class DenseSystem final : public SecondOrderSystem {
 public:
  DenseSystem() {
    mass_ << 2.0, 1.0, 3.0;
    K_ << 400, -150, 20, -140, 260, -90, 10, -95, 310;
    C_ << 0.8, -0.3, 0.1, -0.2, 0.5, -0.15, 0.05, -0.1, 0.6;
  }
  Index size() const override { return 3; }
  const Vector& mass_diagonal() const override { return mass_; }
  void residual(double, const Vector& u, const Vector& v, const Vector& a, Vector& r) const override {
    r = mass_.cwiseProduct(a) + C_ * v + K_ * u;
  }
  void tangent(double, const Vector&, const Vector&, TangentCoefficients c, SparseMatrix& G) const override {
    testing::store_every_entry(c.mass * Eigen::Matrix3d(mass_.asDiagonal()) + c.damping * C_ + c.stiffness * K_, G);
  }
  std::uint64_t pattern_epoch(double) const override { return 7; }
  std::vector<double> breakpoints(double, double) const override { return {}; }
  std::span<const Subsystem> subsystems() const override { return parts_; }
  void subsystem_tangent(std::size_t, TangentCoefficients c, SparseMatrix& G) const override { tangent(0, {}, {}, c, G); }
  void interaction_forces(double, const Vector&, const Vector&, Vector& F) const override { F.resize(0); }
  std::string unknown_name(Index i) const override { return "u" + std::to_string(i); }

  /// [[a I, b I], [L⁻¹ k K, L⁻¹ (c C + m M)]] as a dense 6×6 matrix, built here independently.
  Eigen::MatrixXd first_order(const sundials_support::BlockForm& f) const {
    const Eigen::Matrix3d M = mass_.asDiagonal(), I = Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d L_inverse = f.rows == sundials_support::BlockForm::RowScale::mass ? Eigen::Matrix3d(mass_.cwiseInverse().asDiagonal()) : I;
    Eigen::MatrixXd A(6, 6);
    A << f.a * I, f.b * I, L_inverse * (f.k * K_), L_inverse * (f.c * C_ + f.m * M);
    return A;
  }

 private:
  Vector mass_ = Vector(3);
  Eigen::Matrix3d K_, C_;
  std::array<Subsystem, 1> parts_{Subsystem{"all", 0, 3}};
};

/// Solves A x = b with the SecondOrderNewton's solver; returns x.
Vector newton_solve(sundials_support::SecondOrderNewton& newton, SUNMatrix A, const Vector& b, SUNContext context) {
  using namespace sundials_support;
  const OwnedVector x = make_vector(6, context), rhs = make_vector(6, context);
  view(rhs.get()) = b;
  EXPECT_EQ(SUNLinSolSetup(newton.solver(), A), 0);
  EXPECT_EQ(SUNLinSolSolve(newton.solver(), A, x.get(), rhs.get(), 0.0), 0);
  return view(x.get());
}

// Exact solution: the dense first-order Newton matrices of IDA (∂F/∂y + cj ∂F/∂y') and ARKStep
// (I − γJ, formed by SUNDIALS' own SUNMatClone, SUNMatCopy and SUNMatScaleAddI, as ARKStep
// does with its saved Jacobian), solved densely; the Schur-complement solve on n unknowns must
// give the same x to round-off (1e-12 relative), and its matrix–vector product the same A x.
TEST(SecondOrderNewton, SolvesTheFirstOrderNewtonSystemsOfIdaAndArkode) {
  using namespace sundials_support;
  const DenseSystem system;
  Context context;
  CallbackGuard guard;
  SecondOrderNewton newton(system, context.get(), guard);
  const Vector u = Vector::Zero(3), v = Vector::Zero(3);
  Vector b(6);
  b << 0.3, -1.2, 0.7, 5.0, -2.0, 1.5;

  const double cj = 850.0;
  newton.write(newton.matrix(), 0.0, u, v, BlockForm::ida(cj));
  Vector expected = system.first_order(BlockForm::ida(cj)).partialPivLu().solve(b);
  Vector x = newton_solve(newton, newton.matrix(), b, context.get());
  EXPECT_LT((x - expected).norm(), 1e-12 * expected.norm()) << x.transpose() << "\n" << expected.transpose();

  newton.write(newton.matrix(), 0.0, u, v, BlockForm::arkode_jacobian());
  SUNMatrix saved = SUNMatClone(newton.matrix());
  ASSERT_NE(saved, nullptr);
  ASSERT_EQ(SUNMatCopy(newton.matrix(), saved), 0);
  const double gamma = 2.5e-3;
  ASSERT_EQ(SUNMatScaleAddI(-gamma, newton.matrix()), 0);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(6, 6) - gamma * system.first_order(BlockForm::arkode_jacobian());
  expected = A.partialPivLu().solve(b);
  x = newton_solve(newton, newton.matrix(), b, context.get());
  EXPECT_LT((x - expected).norm(), 1e-12 * expected.norm()) << x.transpose() << "\n" << expected.transpose();
  const OwnedVector x_vector = make_vector(6, context.get()), product = make_vector(6, context.get());
  view(x_vector.get()) = x;
  ASSERT_EQ(SUNMatMatvec(newton.matrix(), x_vector.get(), product.get()), 0);
  EXPECT_LT((view(product.get()) - b).norm(), 1e-12 * b.norm());

  // The saved Jacobian serves another γ without a new tangent (ARKStep's reuse).
  ASSERT_EQ(SUNMatCopy(saved, newton.matrix()), 0);
  ASSERT_EQ(SUNMatScaleAddI(-2 * gamma, newton.matrix()), 0);
  expected = (Eigen::MatrixXd::Identity(6, 6) - 2 * gamma * system.first_order(BlockForm::arkode_jacobian())).partialPivLu().solve(b);
  x = newton_solve(newton, newton.matrix(), b, context.get());
  EXPECT_LT((x - expected).norm(), 1e-12 * expected.norm());
  EXPECT_EQ(newton.factorizations(), 3);
  EXPECT_EQ(newton.symbolic_analyses(), 1);  // one pattern epoch throughout
  EXPECT_EQ(newton.solves(), 3);

  // A matrix copied before the last tangent evaluation refers to blocks that are gone: refused.
  newton.write(newton.matrix(), 0.0, u, v, BlockForm::arkode_jacobian());
  EXPECT_LT(SUNLinSolSetup(newton.solver(), saved), 0);
  const std::string message = guard.take_message();
  EXPECT_NE(message.find("older tangent"), std::string::npos) << message;
  SUNMatDestroy(saved);
}

IntegratorOptions with_linear_solver(IntegratorOptions options, const std::string& linear_solver) {
  options.linear_solver = linear_solver;
  return options;
}

class SecondOrderNewtonRuns : public ::testing::TestWithParam<std::string> {};

// Exact solution: TwoMassChain::exact, and the first-order (2n) KLU solve as the reference.
// The Newton systems solved on n unknowns must give the same history as on 2n to well within
// the tolerance (both converge to the same discrete solution; the Newton iterates differ by
// round-off), with the same errors against the exact solution; the counters must be
// consistent: one analysis, solves at least one per Newton iteration, and for IDA a
// Jacobian at every factorization.
TEST_P(SecondOrderNewtonRuns, SameHistoryAsTheFirstOrderSolve) {
  TwoMassChain chain;
  const std::vector<double> times = times_in_intervals(2.0, 200);
  SolverCounters schur, full;
  const IntegratorOptions options = adaptive(GetParam(), 1e-8);
  const StateHistory reduced = integrate(with_linear_solver(options, "schur"), chain, chain_start_u(), chain_start_v(), times, &schur);
  const StateHistory reference = integrate(with_linear_solver(options, "full"), chain, chain_start_u(), chain_start_v(), times, &full);
  const double difference = relative_state_difference(reduced.u, reference.u);
  const std::vector<Vector> exact = exact_chain_displacements(chain, reference);
  const double error_schur = relative_state_difference(reduced.u, exact), error_full = relative_state_difference(reference.u, exact);
  std::printf("%s rtol 1e-8: schur vs full %.3e; errors %.3e and %.3e; steps %ld and %ld\n", GetParam().c_str(),
              difference, error_schur, error_full, schur.steps, full.steps);
  EXPECT_LT(difference, 1e-9);
  EXPECT_LT(std::abs(error_schur - error_full), 0.1 * error_full);
  EXPECT_EQ(schur.symbolic_analyses, 1);
  EXPECT_GE(schur.linear_solves, schur.nonlinear_iterations);
  EXPECT_EQ(schur.jacobian_reuses, schur.factorizations - schur.jacobian_evaluations);
  if (GetParam() == "ida") EXPECT_EQ(schur.jacobian_reuses, 0);
}

// Exact solution: SwitchingChain::exact across its breakpoint, where the pattern changes.
// On n unknowns KLU keeps its analysis across the restart: exactly one analysis per pattern (2),
// where the first-order solve analyses again at every restart as well.
TEST_P(SecondOrderNewtonRuns, AnalysesOncePerPatternAcrossRestarts) {
  SwitchingChain chain(SwitchingChain::Mode::jump);
  const std::vector<double> times = times_in_intervals(2.0, 200);
  SolverCounters schur, full;
  const StateHistory reduced = integrate(with_linear_solver(tight(GetParam()), "schur"), chain, switching_u0(), switching_v0(), times, &schur);
  const StateHistory reference = integrate(with_linear_solver(tight(GetParam()), "full"), chain, switching_u0(), switching_v0(), times, &full);
  std::vector<Vector> exact;
  for (double t : times) {
    Vector u, v;
    chain.exact(t, switching_u0(), switching_v0(), u, v);
    exact.push_back(u);
  }
  EXPECT_LT(relative_state_difference(reduced.u, exact), 1e-6);
  EXPECT_LT(relative_state_difference(reduced.u, reference.u), 1e-8);
  EXPECT_EQ(schur.symbolic_analyses, 2);
  EXPECT_GE(full.symbolic_analyses, 2);
}

// Exact solution: none needed; ARKStep reuses its saved Jacobian for new step sizes, and the
// counter says how often: on the chain at rtol 1e-6 it must have refactored without a new
// Jacobian at least once.
TEST(SecondOrderNewtonRuns, ArkodeReusesItsJacobianAndCountsIt) {
  TwoMassChain chain;
  SolverCounters c;
  integrate(adaptive("arkode", 1e-6), chain, chain_start_u(), chain_start_v(), times_in_intervals(2.0, 200), &c);
  std::printf("arkode: %ld factorizations, %ld Jacobians, %ld reuses, %ld solves\n", c.factorizations,
              c.jacobian_evaluations, c.jacobian_reuses, c.linear_solves);
  EXPECT_GT(c.jacobian_reuses, 0);
  EXPECT_EQ(c.jacobian_reuses, c.factorizations - c.jacobian_evaluations);
}

INSTANTIATE_TEST_SUITE_P(IdaAndArkode, SecondOrderNewtonRuns, ::testing::Values("ida", "arkode"),
                         [](const auto& test) { return test.param; });

TEST(SecondOrderNewtonRuns, UnknownLinearSolverIsRefused) {
  IntegratorOptions options;
  options.name = "ida";
  options.linear_solver = "lu";
  EXPECT_THROW(make_integrator(options), std::invalid_argument);
}

}  // namespace
}  // namespace monovbi
