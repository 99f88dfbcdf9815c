// The source paper's staggered scheme: each subsystem advanced by Newmark-β, iterating
// within each step until displacements and interaction forces stop changing.

#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "solvers/integrator_factories.hpp"
#include "solvers/klu_solver.hpp"
#include "solvers/newmark_family.hpp"

namespace monovbi {
namespace {

/// The paper's convergence test on a quantity x (displacements, interaction forces) between
/// two coupling iterates: ‖x^i − x^{i−1}‖ ≤ E‖x^{i−1}‖ in 2-norms. The smallest normal
/// double is added on the right so that a quantity that is zero up to underflow (no contact,
/// no motion) settles instead of stalling the iteration.
[[nodiscard]] bool settled(const Vector& current, const Vector& previous, double tolerance) {
  return current.size() == previous.size() &&
         (current - previous).norm() <=
             tolerance * previous.norm() + std::numeric_limits<double>::min();
}

/// One subsystem of the partition with the factorization of its constant tangent block.
struct Block {
  Subsystem part;
  KluSolver solver;
  Vector correction;
};

/// Staggered Newmark-β after the source paper (a straddle-monorail vehicle–bridge
/// study): every subsystem is advanced by Newmark's (1959) method with its own constant
/// tangent, and within each step the subsystems are iterated until the displacements and
/// the interaction forces settle,
///
///   ‖u^i − u^{i−1}‖ ≤ E‖u^{i−1}‖  and  ‖F^i − F^{i−1}‖ ≤ E‖F^{i−1}‖.
///
/// The state at t_n is the prediction at t_{n+1} (here: a_{n+1} = a_n, with u and v from
/// Newmark's relations). Each coupling iteration is one block Gauss–Seidel sweep: for each
/// subsystem s in order, the full residual at t_{n+1} with the latest iterate of every
/// subsystem gives the correction G_ss Δa_s = −r_s, and s's a, u, v are updated at once.
/// G_ss is the subsystem's own tangent without the moving coupling, factored once per step
/// size; since the residual carries the full coupling, the fixed point is the monolithic
/// Newmark solution, reached to within E.
class StaggeredNewmark final : public newmark::FixedStepIntegrator {
 public:
  StaggeredNewmark(double beta, double gamma, double tolerance, int max_iterations, double max_dt)
      : FixedStepIntegrator(max_dt),
        update_(beta, gamma),
        tolerance_(tolerance),
        max_iterations_(max_iterations) {
    if (!(tolerance > 0.0))
      throw std::invalid_argument(
          fmt::format("coupling_tolerance must be positive, got {}", tolerance));
    if (max_iterations < 2)
      throw std::invalid_argument(fmt::format(
          "max_coupling_iterations must be at least 2 (convergence compares two sweeps), got {}",
          max_iterations));
  }

 private:
  void start(const SecondOrderSystem& system) override {
    const std::span<const Subsystem> parts = system.subsystems();
    blocks_.clear();
    Index next = 0;
    for (const Subsystem& part : parts) {
      if (part.begin != next || part.end <= part.begin)
        throw std::invalid_argument(
            fmt::format("subsystem '{}' [{}, {}) does not continue the partition at {}", part.name,
                        part.begin, part.end, next));
      blocks_.push_back(Block{part, KluSolver{}, Vector(part.size())});
      next = part.end;
    }
    if (next != system.size())
      throw std::invalid_argument(
          fmt::format("the subsystems cover {} of the {} unknowns", next, system.size()));
    factored_dt_ = 0.0;
    const Index n = system.size();
    for (Vector* x : {&a_next_, &u_next_, &v_next_, &u_previous_, &r_}) x->resize(n);
  }

  void step(const SecondOrderSystem& system, double, double dt, double t_next,
            newmark::State& state, SolverCounters& counters) override {
    // The blocks are a constant approximation of the tangent (the iteration converges to the
    // same step whatever they are), so a step that differs from the factored one by rounding
    // only keeps them: the output times k/rate drift in their last bits as t grows, and past
    // t ≈ 8 s at 1 kHz almost every step would refactor.
    if (std::abs(dt - factored_dt_) > kSameStep * dt) factor_blocks(system, dt, t_next);
    update_.begin_step(state.u, state.v, state.a, dt);
    a_next_ = state.a;
    update_.end_state(a_next_, u_next_, v_next_);

    // The prediction is not compared: a first sweep that hardly changes it shows only that
    // the step changed the state little, not that the subsystems agree.
    for (int iteration = 1; iteration <= max_iterations_; ++iteration) {
      ++counters.nonlinear_iterations;
      u_previous_ = u_next_;
      for (std::size_t s = 0; s < blocks_.size(); ++s) {
        Block& block = blocks_[s];
        const Index begin = block.part.begin, count = block.part.size();
        system.subsystem_residual(s, t_next, u_next_, v_next_, a_next_, r_);
        ++counters.residual_evaluations;
        block.correction = -r_.segment(begin, count);
        block.solver.solve(block.correction);
        a_next_.segment(begin, count) += block.correction;
        update_.end_state(a_next_, u_next_, v_next_, begin, count);
      }
      if (!u_next_.allFinite())
        throw SolverError(
            t_next, "", "COUPLING_DIVERGED",
            fmt::format("t = {} s: non-finite state in the coupling iteration", t_next));
      F_previous_.swap(F_);
      system.interaction_forces(t_next, u_next_, v_next_, F_);
      if (iteration >= 2 && settled(u_next_, u_previous_, tolerance_) &&
          settled(F_, F_previous_, tolerance_)) {
        state.u = u_next_;
        state.v = v_next_;
        state.a = a_next_;
        return;
      }
    }
    throw_not_converged(t_next);
  }

  /// Factors every subsystem's tangent block for step size dt.
  void factor_blocks(const SecondOrderSystem& system, double dt, double t) {
    const TangentCoefficients c = update_.tangent_coefficients(dt);
    for (std::size_t s = 0; s < blocks_.size(); ++s) {
      Block& block = blocks_[s];
      system.subsystem_tangent(s, c, G_);
      if (G_.rows() != block.part.size() || G_.cols() != block.part.size())
        throw std::invalid_argument(fmt::format("subsystem_tangent({}) is {}x{}, expected {}x{}", s,
                                                G_.rows(), G_.cols(), block.part.size(),
                                                block.part.size()));
      // Rare (the step size changes only with the output grid), and the seam promises no
      // fixed pattern across coefficients: analyze afresh.
      block.solver.analyze(G_);
      newmark::factor_or_throw(block.solver, G_, system, t, block.part.begin);
    }
    factored_dt_ = dt;
  }

  /// The subsystem whose displacements changed most, relative to their size, in the last sweep.
  [[noreturn]] void throw_not_converged(double t) const {
    double worst_change = -1.0;
    std::string worst;
    for (const Block& block : blocks_) {
      const auto current = u_next_.segment(block.part.begin, block.part.size());
      const auto previous = u_previous_.segment(block.part.begin, block.part.size());
      const double change =
          (current - previous).norm() / (previous.norm() + std::numeric_limits<double>::min());
      if (change > worst_change) {
        worst_change = change;
        worst = block.part.name;
      }
    }
    throw SolverError(t, worst, "COUPLING_NOT_CONVERGED",
                      fmt::format("t = {} s: the staggered iteration did not settle to {:.1e} "
                                  "in {} iterations (subsystem '{}' changed by {:.3e} relative)",
                                  t, tolerance_, max_iterations_, worst, worst_change));
  }

  void finish(SolverCounters& counters) override {
    for (const Block& block : blocks_) {
      counters.factorizations += block.solver.factorizations();
      counters.symbolic_analyses += block.solver.symbolic_analyses();
    }
  }

  static constexpr double kSameStep = 1e-9;  // relative: step sizes this close share the factors
  newmark::NewmarkUpdate update_;
  double tolerance_;
  int max_iterations_;
  std::vector<Block> blocks_;
  double factored_dt_ = 0.0;
  SparseMatrix G_;
  Vector a_next_, u_next_, v_next_;  // the iterate at t_{n+1}
  Vector u_previous_;                // displacements before the current sweep
  Vector F_, F_previous_;            // interaction forces after the current and the last sweep
  Vector r_;
};

}  // namespace

std::unique_ptr<Integrator> make_staggered_newmark(const IntegratorOptions& options) {
  return std::make_unique<StaggeredNewmark>(options.beta, options.gamma, options.coupling_tolerance,
                                            options.max_coupling_iterations, options.dt);
}

}  // namespace monovbi
