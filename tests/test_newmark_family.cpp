// The Newmark family (monolithic Newmark-β, generalized-α, staggered Newmark) and the KLU
// wrapper they factor with, checked on the two-mass chain's exact solution.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "solvers/integrator.hpp"
#include "solvers/klu_solver.hpp"
#include "tests/support/two_mass_chain.hpp"

namespace monovbi {
namespace {

using testing::TwoMassChain;

std::vector<double> uniform_times(double t_end, double interval) {
  std::vector<double> times;
  const long n = std::lround(t_end / interval);
  for (long k = 0; k <= n; ++k) times.push_back(static_cast<double>(k) * interval);
  return times;
}

struct Trajectory {
  std::vector<double> t;
  std::vector<Vector> u, v, a;
  SolverCounters counters;
};

Trajectory run(const IntegratorOptions& options, SecondOrderSystem& system, const Vector& u0,
               const Vector& v0, const std::vector<double>& times) {
  Trajectory h;
  const auto integrator = make_integrator(options);
  h.counters = integrator->integrate(
      system, u0, v0, times, [&](double t, const Vector& u, const Vector& v, const Vector& a) {
        h.t.push_back(t);
        h.u.push_back(u);
        h.v.push_back(v);
        h.a.push_back(a);
      });
  return h;
}

IntegratorOptions newmark_options(const std::string& name, double dt) {
  IntegratorOptions options;
  options.name = name;
  options.dt = dt;
  return options;
}

Vector chain_u0() { return Eigen::Vector2d(0.01, -0.02); }
Vector chain_v0() { return Eigen::Vector2d(0.0, 0.1); }

/// max over the output times of ‖u − u_exact‖∞ on [0, 2] s.
double max_displacement_error(const IntegratorOptions& options) {
  TwoMassChain chain;
  const std::vector<double> times = uniform_times(2.0, 0.01);
  const Trajectory h = run(options, chain, chain_u0(), chain_v0(), times);
  double error = 0.0;
  for (std::size_t k = 0; k < h.t.size(); ++k) {
    Eigen::Vector2d u, v;
    chain.exact(h.t[k], chain_u0(), chain_v0(), u, v);
    error = std::max(error, (h.u[k] - Vector(u)).lpNorm<Eigen::Infinity>());
  }
  return error;
}

/// log2 of successive error ratios as Δt halves from 1e-2 to 1.25e-3.
std::vector<double> observed_orders(IntegratorOptions options) {
  std::vector<double> errors;
  for (double dt : {1e-2, 5e-3, 2.5e-3, 1.25e-3}) {
    options.dt = dt;
    errors.push_back(max_displacement_error(options));
  }
  std::vector<double> orders;
  for (std::size_t i = 0; i + 1 < errors.size(); ++i)
    orders.push_back(std::log2(errors[i] / errors[i + 1]));
  return orders;
}

void expect_second_order(const IntegratorOptions& options) {
  for (double order : observed_orders(options)) EXPECT_NEAR(order, 2.0, 0.1) << options.name;
}

/// max_k ‖u_k − w_k‖∞ / max_k ‖w_k‖∞ between two histories on the same output times.
double relative_difference(const Trajectory& h, const Trajectory& reference) {
  double difference = 0.0, size = 0.0;
  for (std::size_t k = 0; k < h.u.size(); ++k) {
    difference = std::max(difference, (h.u[k] - reference.u[k]).lpNorm<Eigen::Infinity>());
    size = std::max(size, reference.u[k].lpNorm<Eigen::Infinity>());
  }
  return difference / size;
}

/// ½ vᵀM v + ½ uᵀK u, with K from the tangent's stiffness part.
double mechanical_energy(const SecondOrderSystem& system, const Vector& u, const Vector& v) {
  SparseMatrix K;
  system.tangent(0.0, u, v, {0.0, 0.0, 1.0}, K);
  return 0.5 * v.dot(system.mass_diagonal().cwiseProduct(v)) + 0.5 * u.dot(K * u);
}

TwoMassChain free_undamped_chain() {
  TwoMassChain chain;
  chain.c1 = chain.c2 = 0.0;
  chain.force = 0.0;
  return chain;
}

/// The chain with one more spring, from m1 to ground, whose force s(u₁) is nonlinear, so
/// that Newton needs more than one correction per step. Its subsystem tangents stay the
/// linear chain's, as a model's constant blocks leave out what moves.
class ChainWithSpring final : public testing::OnTwoMassChain {
 public:
  using Law = std::function<double(double)>;
  ChainWithSpring(Law force, Law stiffness)
      : force_(std::move(force)), stiffness_(std::move(stiffness)) {}

  void residual(double t, const Vector& u, const Vector& v, const Vector& a,
                Vector& r) const override {
    chain_.residual(t, u, v, a, r);
    r[0] += force_(u[0]);
  }
  void tangent(double t, const Vector& u, const Vector& v, TangentCoefficients c,
               SparseMatrix& G) const override {
    chain_.tangent(t, u, v, c, G);
    G.coeffRef(0, 0) += c.stiffness * stiffness_(u[0]);
  }

 private:
  Law force_, stiffness_;
};

/// Hardening: k₃u₁³ with k₃ = 2e6 N/m³, so that k₃u² ≈ k1 at u = 1.4 cm.
ChainWithSpring cubic_chain() {
  constexpr double k3 = 2e6;
  return {[](double u) { return k3 * u * u * u; }, [](double u) { return 3.0 * k3 * u * u; }};
}

/// A one-sided stop 5 mm below m1's rest position, 1e6 N/m (2500× k1) once touched.
constexpr double stop_gap = 0.005;
ChainWithSpring chain_with_stop() {
  constexpr double k = 1e6;
  return {[](double u) { return k * std::min(u + stop_gap, 0.0); },
          [](double u) { return u + stop_gap < 0.0 ? k : 0.0; }};
}

SparseMatrix sparse(int n, const std::vector<Triplet>& entries) {
  SparseMatrix A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  A.makeCompressed();
  return A;
}

// ---------------------------------------------------------------------------------------
// KLU wrapper

TEST(KluSolver, SolvesRefactorsAndRejectsSingularMatrices) {
  // A x = b for a nonsymmetric 4×4 matrix matches a dense LU; new values on the same pattern
  // are factored without a new analysis; a numerically singular matrix throws with
  // status KLU_SINGULAR (1).
  const std::vector<Triplet> pattern{{0, 0, 4},  {1, 0, 1}, {3, 0, 2}, {0, 1, -1},
                                     {1, 1, 5},  {2, 1, 1}, {1, 2, 2}, {2, 2, 6},
                                     {3, 2, -1}, {0, 3, 3}, {3, 3, 7}};
  SparseMatrix A = sparse(4, pattern);
  const Vector b = Eigen::Vector4d(1.0, -2.0, 3.0, 0.5);

  KluSolver klu;
  klu.analyze(A);
  klu.factor(A);
  Vector x = b;
  klu.solve(x);
  EXPECT_LT((x - Eigen::MatrixXd(A).lu().solve(b)).norm(), 1e-14);

  for (Index k = 0; k < A.nonZeros(); ++k) A.valuePtr()[k] *= 1.0 + 0.1 * static_cast<double>(k);
  klu.factor(A);
  x = b;
  klu.solve(x);
  EXPECT_LT((Eigen::MatrixXd(A) * x - b).norm(), 1e-13);
  EXPECT_EQ(klu.symbolic_analyses(), 1);
  EXPECT_EQ(klu.factorizations(), 2);

  const SparseMatrix singular = sparse(2, {{0, 0, 1}, {1, 0, 2}, {0, 1, 2}, {1, 1, 4}});
  KluSolver other;
  other.analyze(singular);
  try {
    other.factor(singular);
    FAIL() << "a singular matrix was factored";
  } catch (const KluError& e) {
    EXPECT_EQ(e.status, 1);
    EXPECT_GE(e.singular_column, 0);
    EXPECT_NE(std::string(e.what()).find("KLU_SINGULAR"), std::string::npos);
  }
  EXPECT_THROW(other.factor(singular), std::runtime_error);
}

TEST(KluSolver, RefactorFallsBackToPivotingWhenReusedPivotVanishes) {
  // [[1, 1], [1, 2]] is factored with the diagonal as pivots; [[0, 1], [1, 2]] (same pattern,
  // explicit zero) makes the reused first pivot zero, so factor() must choose new pivots and
  // still solve exactly: x = (−1, 1) for b = (1, 1).
  KluSolver klu;
  const SparseMatrix first = sparse(2, {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 2}});
  klu.analyze(first);
  klu.factor(first);
  const SparseMatrix second = sparse(2, {{0, 0, 0}, {1, 0, 1}, {0, 1, 1}, {1, 1, 2}});
  ASSERT_EQ(second.nonZeros(), 4);
  klu.factor(second);
  Vector x = Eigen::Vector2d(1.0, 1.0);
  klu.solve(x);
  EXPECT_NEAR(x[0], -1.0, 1e-15);
  EXPECT_NEAR(x[1], 1.0, 1e-15);
  EXPECT_EQ(klu.symbolic_analyses(), 1);
}

TEST(KluSolver, IsMovableAndChecksItsCallOrder) {
  // A moved-to solver keeps the factorization; factoring before analysis and a matrix of
  // another pattern are refused.
  const SparseMatrix A = sparse(2, {{0, 0, 2}, {1, 1, 4}});
  KluSolver klu;
  EXPECT_THROW(klu.factor(A), std::logic_error);
  klu.analyze(A);
  klu.factor(A);
  KluSolver moved = std::move(klu);
  Vector x = Eigen::Vector2d(2.0, 2.0);
  moved.solve(x);
  EXPECT_DOUBLE_EQ(x[1], 0.5);
  EXPECT_THROW(moved.factor(sparse(2, {{0, 0, 2}, {1, 0, 1}, {1, 1, 4}})), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Order of accuracy against the chain's exact solution (matrix exponential)

TEST(NewmarkFamily, NewmarkAverageAccelerationIsSecondOrder) {
  // Newmark β = ¼, γ = ½: max error in u over [0, 2] s falls 4× per halving of Δt
  // (observed order 2 ± 0.1 for Δt = 1e-2 … 1.25e-3).
  expect_second_order(newmark_options("newmark", 0.0));
}

TEST(NewmarkFamily, GeneralizedAlphaIsSecondOrder) {
  // Chung & Hulbert's generalized-α is second-order for every ρ∞ (here 0.8 and 0.5),
  // with a₀ from the equations of motion.
  for (double rho : {0.8, 0.5}) {
    IntegratorOptions options = newmark_options("generalized-alpha", 0.0);
    options.rho_inf = rho;
    SCOPED_TRACE(rho);
    expect_second_order(options);
  }
}

TEST(NewmarkFamily, StaggeredNewmarkIsSecondOrderWhenConverged) {
  // The staggered scheme iterated to a coupling tolerance of 1e-12 is Newmark's solution,
  // hence second order too.
  IntegratorOptions options = newmark_options("newmark-staggered", 0.0);
  options.coupling_tolerance = 1e-12;
  expect_second_order(options);
}

// ---------------------------------------------------------------------------------------
// The staggered scheme converges to the monolithic one

TEST(NewmarkFamily, StaggeredConvergesToMonolithicNewmark) {
  // The staggered iteration's fixed point is the monolithic Newmark solution: their
  // relative difference in u over [0, 2] s is below 10 E for E = 1e-4 and 1e-8, and it
  // shrinks with E.
  TwoMassChain chain;
  const std::vector<double> times = uniform_times(2.0, 0.01);
  const Trajectory monolithic =
      run(newmark_options("newmark", 1e-2), chain, chain_u0(), chain_v0(), times);
  std::vector<double> differences;
  for (double tolerance : {1e-4, 1e-8}) {
    IntegratorOptions options = newmark_options("newmark-staggered", 1e-2);
    options.coupling_tolerance = tolerance;
    const Trajectory staggered = run(options, chain, chain_u0(), chain_v0(), times);
    differences.push_back(relative_difference(staggered, monolithic));
    EXPECT_LT(differences.back(), 10.0 * tolerance) << "E = " << tolerance;
  }
  EXPECT_LT(differences[1], differences[0]);
}

TEST(NewmarkFamily, StaggeredReportsCouplingThatDoesNotConverge) {
  // Two sweeps cannot bring successive iterates within 1e-15 of each other: the first step
  // fails with COUPLING_NOT_CONVERGED, at its end time, naming a subsystem.
  TwoMassChain chain;
  IntegratorOptions options = newmark_options("newmark-staggered", 1e-2);
  options.coupling_tolerance = 1e-15;
  options.max_coupling_iterations = 2;
  try {
    run(options, chain, chain_u0(), chain_v0(), uniform_times(0.1, 0.01));
    FAIL() << "the coupling iteration was reported converged";
  } catch (const SolverError& e) {
    EXPECT_EQ(e.flag, "COUPLING_NOT_CONVERGED");
    EXPECT_DOUBLE_EQ(e.time, 0.01);
    EXPECT_TRUE(e.component == "a" || e.component == "b") << e.component;
  }
}

TEST(NewmarkFamily, NewtonConvergesOnANonlinearSystem) {
  // With a cubic spring Newton takes more than two iterations per step and still gives a
  // second-order scheme: against Newmark at Δt = 1e-2/128, the max error in u over [0, 2] s
  // falls 4× per halving of Δt from 1e-2 to 2.5e-3. The staggered scheme, iterating on the
  // nonlinear residual with the linear chain's constant blocks, lands on the same solution
  // to within 10 E for E = 1e-8.
  ChainWithSpring system = cubic_chain();
  const std::vector<double> times = uniform_times(2.0, 0.01);
  const Trajectory reference =
      run(newmark_options("newmark", 1e-2 / 128), system, chain_u0(), chain_v0(), times);
  std::vector<double> errors;
  for (double dt : {1e-2, 5e-3, 2.5e-3}) {
    const Trajectory h = run(newmark_options("newmark", dt), system, chain_u0(), chain_v0(), times);
    EXPECT_GT(h.counters.nonlinear_iterations, 2 * h.counters.steps);
    errors.push_back(relative_difference(h, reference));
  }
  for (std::size_t i = 0; i + 1 < errors.size(); ++i)
    EXPECT_NEAR(std::log2(errors[i] / errors[i + 1]), 2.0, 0.1);

  IntegratorOptions options = newmark_options("newmark-staggered", 1e-2);
  options.coupling_tolerance = 1e-8;
  const Trajectory staggered = run(options, system, chain_u0(), chain_v0(), times);
  const Trajectory monolithic =
      run(newmark_options("newmark", 1e-2), system, chain_u0(), chain_v0(), times);
  EXPECT_LT(relative_difference(staggered, monolithic), 10.0 * options.coupling_tolerance);
}

TEST(NewmarkFamily, NewtonFollowsAUnilateralStop) {
  // m1 hits a stiff one-sided stop: where a step's predictor guesses the contact state
  // wrong, the tangent is re-evaluated, and every accepted step solves Newmark's equations,
  // so the reported history (a from the equations of motion) satisfies
  //   u_{n+1} = u_n + Δt v_n + ¼Δt² (a_n + a_{n+1}),  v_{n+1} = v_n + ½Δt (a_n + a_{n+1})
  // to 1e-8 of the terms βΔt²‖a‖ and γΔt‖a‖.
  ChainWithSpring system = chain_with_stop();
  const double dt = 2.5e-3;
  const Trajectory h =
      run(newmark_options("newmark", dt), system, chain_u0(), chain_v0(), uniform_times(2.0, dt));
  EXPECT_GT(h.counters.jacobian_evaluations, h.counters.steps);

  double deepest = 0.0, a_max = 0.0;
  for (std::size_t k = 0; k < h.t.size(); ++k) {
    deepest = std::min(deepest, h.u[k][0]);
    a_max = std::max(a_max, h.a[k].lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(deepest, -stop_gap);
  for (std::size_t k = 0; k + 1 < h.t.size(); ++k) {
    const Vector a_sum = h.a[k] + h.a[k + 1];
    const Vector u_defect = h.u[k + 1] - h.u[k] - dt * h.v[k] - 0.25 * dt * dt * a_sum;
    const Vector v_defect = h.v[k + 1] - h.v[k] - 0.5 * dt * a_sum;
    ASSERT_LT(u_defect.lpNorm<Eigen::Infinity>(), 1e-8 * 0.25 * dt * dt * a_max) << h.t[k];
    ASSERT_LT(v_defect.lpNorm<Eigen::Infinity>(), 1e-8 * 0.5 * dt * a_max) << h.t[k];
  }
}

// ---------------------------------------------------------------------------------------
// Energy

TEST(NewmarkFamily, AverageAccelerationConservesEnergy) {
  // Undamped and unforced, Newmark β = ¼, γ = ½ conserves ½vᵀMv + ½uᵀKu exactly in exact
  // arithmetic: over 10⁴ steps it drifts by less than 1e-12 relative.
  TwoMassChain chain = free_undamped_chain();
  const Trajectory h =
      run(newmark_options("newmark", 1e-3), chain, chain_u0(), chain_v0(), uniform_times(10.0, 0.01));
  ASSERT_EQ(h.counters.steps, 10000);
  const double initial = mechanical_energy(chain, h.u.front(), h.v.front());
  double drift = 0.0;
  for (std::size_t k = 0; k < h.t.size(); ++k)
    drift = std::max(drift, std::abs(mechanical_energy(chain, h.u[k], h.v[k]) - initial));
  EXPECT_LT(drift / initial, 1e-12);
}

TEST(NewmarkFamily, GeneralizedAlphaDissipatesEnergy) {
  // With ρ∞ < 1 generalized-α damps every mode a little: the undamped, unforced chain loses
  // energy over 10⁴ steps, more for ρ∞ = 0.5 than for ρ∞ = 0.8, and never gains any.
  TwoMassChain chain = free_undamped_chain();
  const double initial = mechanical_energy(chain, chain_u0(), chain_v0());
  std::vector<double> final_energies;
  for (double rho : {0.8, 0.5}) {
    IntegratorOptions options = newmark_options("generalized-alpha", 1e-2);
    options.rho_inf = rho;
    const Trajectory h = run(options, chain, chain_u0(), chain_v0(), uniform_times(100.0, 0.1));
    ASSERT_EQ(h.counters.steps, 10000);
    for (std::size_t k = 0; k < h.t.size(); ++k)
      EXPECT_LE(mechanical_energy(chain, h.u[k], h.v[k]), initial * (1.0 + 1e-12)) << h.t[k];
    final_energies.push_back(mechanical_energy(chain, h.u.back(), h.v.back()));
  }
  EXPECT_LT(final_energies[0], 0.99 * initial);
  EXPECT_LT(final_energies[1], final_energies[0]);
}

// ---------------------------------------------------------------------------------------
// Steps, output times and counters

TEST(NewmarkFamily, CountersOfMonolithicNewmark) {
  // 1 s at Δt = 1e-3 with outputs every 0.01 s: 1000 steps, one tangent and one numeric
  // factorization per step, a single symbolic analysis (constant pattern epoch), two
  // Newton iterations per step on a linear system (the second confirms the first), and one
  // residual per iteration plus one per output for the reported accelerations.
  TwoMassChain chain;
  const Trajectory h =
      run(newmark_options("newmark", 1e-3), chain, chain_u0(), chain_v0(), uniform_times(1.0, 0.01));
  const SolverCounters& c = h.counters;
  EXPECT_EQ(c.steps, 1000);
  EXPECT_EQ(c.symbolic_analyses, 1);
  EXPECT_EQ(c.jacobian_evaluations, c.steps);
  EXPECT_EQ(c.factorizations, c.steps);
  EXPECT_EQ(c.nonlinear_iterations, 2 * c.steps);
  EXPECT_EQ(c.residual_evaluations, c.nonlinear_iterations + static_cast<long>(h.t.size()));
  EXPECT_EQ(c.failures, 0);
  EXPECT_GT(c.wall_s, 0.0);
}

TEST(NewmarkFamily, CountersOfStaggeredNewmark) {
  // Each subsystem's constant tangent is analyzed and factored once for the single Δt;
  // every sweep evaluates the residual once per subsystem, and at least two sweeps are
  // compared per step.
  TwoMassChain chain;
  const Trajectory h = run(newmark_options("newmark-staggered", 1e-3), chain, chain_u0(), chain_v0(),
                           uniform_times(1.0, 0.01));
  const SolverCounters& c = h.counters;
  EXPECT_EQ(c.steps, 1000);
  EXPECT_EQ(c.symbolic_analyses, 2);
  EXPECT_EQ(c.factorizations, 2);
  EXPECT_GE(c.nonlinear_iterations, 2 * c.steps);
  EXPECT_EQ(c.residual_evaluations, 2 * c.nonlinear_iterations + static_cast<long>(h.t.size()));
  EXPECT_EQ(c.jacobian_evaluations, 0);
}

TEST(NewmarkFamily, EveryOutputTimeIsAStepPoint) {
  // Output intervals of 3, 7 and 2.5 ms with dt = 1 ms take ⌈interval/dt⌉ = 3, 7, 3 equal
  // steps each; the observer sees exactly the requested times, and accelerations equal to
  // those of the equations of motion at the reported (t, u, v).
  TwoMassChain chain;
  const std::vector<double> times{0.0, 0.003, 0.010, 0.0125};
  for (const char* name : {"newmark", "generalized-alpha", "newmark-staggered"}) {
    const Trajectory h = run(newmark_options(name, 1e-3), chain, chain_u0(), chain_v0(), times);
    EXPECT_EQ(h.counters.steps, 13) << name;
    ASSERT_EQ(h.t, times) << name;
    for (std::size_t k = 0; k < h.t.size(); ++k) {
      Vector a(2);
      accelerations_from_equations_of_motion(chain, h.t[k], h.u[k], h.v[k], a);
      EXPECT_EQ(h.a[k], a) << name << " at " << h.t[k];
    }
  }
}

TEST(NewmarkFamily, RejectsInvalidArguments) {
  // Non-increasing output times, a wrong initial size and ρ∞ outside [0, 1] are refused
  // before any step is taken.
  TwoMassChain chain;
  const auto newmark = make_integrator(newmark_options("newmark", 1e-3));
  const Observer ignore = [](double, const Vector&, const Vector&, const Vector&) {};
  EXPECT_THROW(newmark->integrate(chain, chain_u0(), chain_v0(), {0.0, 0.1, 0.1}, ignore),
               std::invalid_argument);
  EXPECT_THROW(newmark->integrate(chain, Vector::Zero(3), chain_v0(), {0.0, 0.1}, ignore),
               std::invalid_argument);
  IntegratorOptions options = newmark_options("generalized-alpha", 1e-3);
  options.rho_inf = 1.5;
  EXPECT_THROW(make_integrator(options), std::invalid_argument);
}

}  // namespace
}  // namespace monovbi
