#pragma once
// Internal to solvers/: what the monolithic (generalized-α, Newmark) and the staggered
// Newmark schemes share — Newmark's update formulas, the fixed-step loop over the output
// times, and the translation of a singular tangent into a SolverError.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "solvers/integrator.hpp"
#include "solvers/klu_solver.hpp"

namespace monovbi::newmark {

/// Newmark's (1959) relations between the acceleration at the end of a step and the
/// displacement and velocity there,
///
///   u_{n+1} = u_n + Δt v_n + Δt² ((½ − β) a_n + β a_{n+1}),
///   v_{n+1} = v_n + Δt ((1 − γ) a_n + γ a_{n+1}),
///
/// split into the part fixed at the step's start and the part that the unknown a_{n+1}
/// adds, so that an iteration on a_{n+1} (all of it, or one subsystem's block) costs one
/// axpy per update.
class NewmarkUpdate {
 public:
  NewmarkUpdate(double beta, double gamma) : beta_(beta), gamma_(gamma) {
    if (!(beta > 0.0) || !(gamma > 0.0))
      throw std::invalid_argument(
          fmt::format("Newmark needs β > 0 and γ > 0 (implicit), got β = {}, γ = {}", beta, gamma));
  }

  /// ∂(a_{n+1}, v_{n+1}, u_{n+1})/∂a_{n+1} = (1, γΔt, βΔt²): the tangent's coefficients
  /// (mass, damping, stiffness) for a Newton iteration on a_{n+1}.
  [[nodiscard]] TangentCoefficients tangent_coefficients(double dt) const {
    return {1.0, gamma_ * dt, beta_ * dt * dt};
  }

  /// Fixes the start of the step, (u_n, v_n, a_n), and its size Δt.
  void begin_step(const Vector& u, const Vector& v, const Vector& a, double dt) {
    u_known_ = u + dt * v + ((0.5 - beta_) * dt * dt) * a;
    v_known_ = v + ((1.0 - gamma_) * dt) * a;
    u_weight_ = beta_ * dt * dt;
    v_weight_ = gamma_ * dt;
  }

  /// u_{n+1}, v_{n+1} from a_{n+1} on the unknowns [begin, begin + count).
  void end_state(const Vector& a_next, Vector& u_next, Vector& v_next, Index begin,
                 Index count) const {
    const auto a = a_next.segment(begin, count);
    u_next.segment(begin, count) = u_known_.segment(begin, count) + u_weight_ * a;
    v_next.segment(begin, count) = v_known_.segment(begin, count) + v_weight_ * a;
  }

  /// u_{n+1}, v_{n+1} from a_{n+1} on all unknowns.
  void end_state(const Vector& a_next, Vector& u_next, Vector& v_next) const {
    u_next = u_known_ + u_weight_ * a_next;
    v_next = v_known_ + v_weight_ * a_next;
  }

 private:
  double beta_;
  double gamma_;
  double u_weight_ = 0.0;  // βΔt²
  double v_weight_ = 0.0;  // γΔt
  Vector u_known_;         // u_n + Δt v_n + Δt² (½ − β) a_n
  Vector v_known_;         // v_n + Δt (1 − γ) a_n
};

/// The state a Newmark-family scheme carries between steps; a is the scheme's own
/// acceleration, which for generalized-α is not the physical one.
struct State {
  Vector u, v, a;
};

/// Steps of equal size inside each output interval [t_k, t_{k+1}]:
///   n = ⌈(t_{k+1} − t_k)/Δt_max⌉, Δt = (t_{k+1} − t_k)/n,
/// so that every output time is a step point and the state there needs no interpolation.
/// A ratio within 1e-9 of an integer counts as that integer, so that 0.01/1e-4 takes 100
/// steps, not 101.
[[nodiscard]] inline long steps_in_interval(double interval, double max_dt) {
  const double ratio = interval / max_dt;
  if (!(ratio < 1e15))
    throw std::invalid_argument(
        fmt::format("an output interval of {} s needs too many steps of {} s", interval, max_dt));
  const double nearest = std::round(ratio);
  if (nearest >= 1.0 && std::abs(ratio - nearest) <= 1e-9 * ratio)
    return static_cast<long>(nearest);
  return static_cast<long>(std::ceil(ratio));
}

/// Factors G, turning a singular matrix into a SolverError that names the unknown where
/// the zero pivot appeared (column_offset maps the matrix's columns to unknowns).
inline void factor_or_throw(KluSolver& solver, const SparseMatrix& G,
                            const SecondOrderSystem& system, double t, Index column_offset) {
  try {
    solver.factor(G);
  } catch (const KluError& e) {
    const std::string component =
        e.singular_column >= 0 ? system.unknown_name(column_offset + e.singular_column) : "";
    throw SolverError(t, component, "SINGULAR_TANGENT",
                      fmt::format("t = {} s: tangent matrix not invertible ({})", t, e.what()));
  }
}

/// The fixed-step loop every Newmark-family scheme runs: validation, the initial
/// acceleration, the step sizes above, output at each output time with accelerations
/// recomputed from the equations of motion, and the wall time of the solve, which leaves
/// out the time spent in the observer (writing output is not the integrator's work).
class FixedStepIntegrator : public Integrator {
 public:
  explicit FixedStepIntegrator(double max_dt) : max_dt_(max_dt) {
    if (!(max_dt > 0.0) || !std::isfinite(max_dt))
      throw std::invalid_argument(fmt::format("the step dt must be positive, got {}", max_dt));
  }

  SolverCounters integrate(SecondOrderSystem& system, const Vector& u0, const Vector& v0,
                           const std::vector<double>& output_times, const Observer& observe) final {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point started = Clock::now();
    Clock::duration observing{0};
    check_arguments(system, u0, v0, output_times);

    SolverCounters counters;
    State state{u0, v0, Vector(system.size())};
    modes_from_signs(system, output_times.front(), u0, v0, ModeUpdate::all, modes_);
    accelerations_from_equations_of_motion(system, output_times.front(), u0, v0, state.a);
    ++counters.residual_evaluations;
    start(system);

    const auto report = [&](double t, const Vector& a) {
      const Clock::time_point before = Clock::now();
      observe(t, state.u, state.v, a);
      observing += Clock::now() - before;
    };
    report(output_times.front(), state.a);

    Vector physical_a(system.size());
    double dt_previous = 0.0;
    const std::vector<double> jumps = system.discontinuities(output_times.front(), output_times.back());
    auto next_jump = jumps.begin();
    std::vector<double> piece_ends;
    for (std::size_t k = 0; k + 1 < output_times.size(); ++k) {
      const double t_begin = output_times[k], t_end = output_times[k + 1];
      // The interval in pieces that end at the forcing's jumps inside it (a jump within
      // rounding of an output time is taken as at it), each piece in equal steps.
      const double resolution = 1e-12 * std::max(1.0, std::abs(t_end));
      piece_ends.clear();
      bool ends_at_jump = false;
      for (; next_jump != jumps.end() && *next_jump <= t_end + resolution; ++next_jump) {
        if (*next_jump >= t_end - resolution) ends_at_jump = true;
        else if (*next_jump > t_begin + resolution) piece_ends.push_back(*next_jump);
      }
      piece_ends.push_back(t_end);
      double a = t_begin;
      for (std::size_t p = 0; p < piece_ends.size(); ++p) {
        const double b = piece_ends[p];
        const bool at_jump = p + 1 < piece_ends.size() || ends_at_jump;
        const long n = steps_in_interval(b - a, max_dt_);
        double dt = (b - a) / static_cast<double>(n);
        // Intervals of a uniform grid differ in their last bits; one Δt lets a scheme keep its
        // factorizations.
        if (std::abs(dt - dt_previous) <= 1e-12 * dt) dt = dt_previous;
        dt_previous = dt;
        for (long i = 0; i < n; ++i) {
          const double t = a + static_cast<double>(i) * dt;
          double t_next = i + 1 == n ? b : a + static_cast<double>(i + 1) * dt;
          // The step that ends at a jump sees the forcing from before it (its left limit).
          if (i + 1 == n && at_jump) t_next = std::nextafter(b, -std::numeric_limits<double>::infinity());
          step_in_consistent_modes(system, t, dt, t_next, state, counters);
        }
        a = b;
      }
      accelerations_from_equations_of_motion(system, t_end, state.u, state.v, physical_a);
      ++counters.residual_evaluations;
      report(t_end, physical_a);
    }
    finish(counters);
    counters.wall_s = std::chrono::duration<double>(Clock::now() - started - observing).count();
    return counters;
  }

 protected:
  /// Redos of one step in new modes before its modes are taken as they come (a tyre that
  /// would switch back and forth within one step).
  static constexpr int kMaxModeRedos = 3;

  /// A step whose modes agree with the signs of the switching functions at its end: Newmark
  /// evaluates the residual there (generalized-α at t_{n+1−αf}, between the step's ends, for
  /// which the end's modes are the implicit choice). A step that ends in other modes than it
  /// began in is taken again from its start.
  void step_in_consistent_modes(SecondOrderSystem& system, double t, double dt, double t_next,
                                State& state, SolverCounters& counters) {
    const bool switching = system.mode_count() > 0;
    if (switching) start_of_step_ = state;
    step(system, t, dt, t_next, state, counters);
    ++counters.steps;
    for (int redo = 0; switching && redo < kMaxModeRedos && modes_from_signs(system, t_next, state.u, state.v, ModeUpdate::changed, modes_);
         ++redo) {
      ++counters.mode_switches;
      state = start_of_step_;
      step(system, t, dt, t_next, state, counters);
      ++counters.steps;
    }
  }

  /// Prepares a run on system (fresh factorizations: the system may differ from the last).
  virtual void start(const SecondOrderSystem& system) = 0;

  /// Advances state from t to t_next = t + dt. dt changes only where the output grid does;
  /// t_next is passed so that output times are hit exactly, not up to round-off.
  virtual void step(const SecondOrderSystem& system, double t, double dt, double t_next,
                    State& state, SolverCounters& counters) = 0;

  /// Adds counters kept elsewhere (by the linear solvers) at the end of a run.
  virtual void finish(SolverCounters& counters) = 0;

 private:
  static void check_arguments(const SecondOrderSystem& system, const Vector& u0, const Vector& v0,
                              const std::vector<double>& output_times) {
    if (u0.size() != system.size() || v0.size() != system.size())
      throw std::invalid_argument(fmt::format("initial state of sizes {} and {} for {} unknowns",
                                              u0.size(), v0.size(), system.size()));
    if (output_times.empty()) throw std::invalid_argument("no output times");
    for (std::size_t k = 0; k < output_times.size(); ++k) {
      if (!std::isfinite(output_times[k]) || (k > 0 && !(output_times[k] > output_times[k - 1])))
        throw std::invalid_argument("output times must be finite and strictly increasing");
    }
  }

  double max_dt_;
  State start_of_step_;
  ModeScratch modes_;
};

}  // namespace monovbi::newmark
