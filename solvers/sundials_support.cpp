#include "solvers/sundials_support.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace monovbi::sundials_support {

// ---------------------------------------------------------------------------------------------
// State shared by the callbacks

std::string CallbackGuard::take_message() {
  if (!pending_) return {};
  std::string message;
  try {
    std::rethrow_exception(std::exchange(pending_, nullptr));
  } catch (const std::exception& e) {
    message = e.what();
  } catch (...) {
    message = "unknown exception";
  }
  return "a callback threw: " + message;
}

NewtonForm newton_form(const std::string& linear_solver) {
  if (linear_solver == "schur") return NewtonForm::second_order;
  if (linear_solver == "full") return NewtonForm::first_order;
  throw std::invalid_argument(
      fmt::format("unknown linear solver '{}' (expected schur or full)", linear_solver));
}

CallbackState::CallbackState(SecondOrderSystem& model, SUNContext sundials_context,
                             NewtonForm form)
    : system(model), context(sundials_context), n(model.size()), u(n), v(n), w(n), r(n) {
  if (form == NewtonForm::first_order)
    newton = std::make_unique<NewtonMatrix>(2 * n, sundials_context);
  else
    second_order = std::make_unique<SecondOrderNewton>(model, sundials_context, guard);
}

SUNMatrix CallbackState::newton_matrix() const {
  return newton ? newton->matrix() : second_order->matrix();
}

SUNLinearSolver CallbackState::newton_solver() const {
  return newton ? newton->solver() : second_order->solver();
}

void CallbackState::add_linear_counters(SolverCounters& counters) const {
  counters.factorizations = newton ? newton->factorizations() : second_order->factorizations();
  counters.symbolic_analyses = newton ? newton->symbolic_analyses() : second_order->symbolic_analyses();
  counters.linear_solves = newton ? newton->solves() : second_order->solves();
  // A setup without a Jacobian evaluation refactors the saved Jacobian for a new step size
  // (ARKStep); IDA evaluates one at every setup.
  counters.jacobian_reuses = std::max(0L, counters.factorizations - jacobian_evaluations);
}

double CallbackState::load(double t, N_Vector y) {
  split(y, u, v);
  return segment.evaluation_time(t);
}

void CallbackState::switching_functions(double t, N_Vector y, double* g) {
  const double te = load(t, y);
  system.switching_functions(te, u, v, std::span<double>(g, system.mode_count()));
}

void CallbackState::evaluate_tangents(double te, TangentCoefficients for_u,
                                      TangentCoefficients for_v) {
  system.tangent(te, u, v, for_u, by_u);
  system.tangent(te, u, v, for_v, by_v);
}

OwnedVector absolute_tolerances(const CallbackState& state, const IntegratorOptions& options) {
  OwnedVector tolerances = make_vector(2 * state.n, state.context);
  view(tolerances.get()).head(state.n).setConstant(options.atol);
  view(tolerances.get()).tail(state.n).setConstant(options.atol_velocity);
  return tolerances;
}

std::string worst_component(const SecondOrderSystem& system, N_Vector errors, N_Vector weights) {
  const auto e = view(errors);
  const auto w = view(weights);
  Index worst = -1;
  double largest = 0.0;
  for (Index i = 0; i < e.size(); ++i) {
    const double weighted = std::abs(e[i] * w[i]);
    if (std::isnan(weighted)) {
      worst = i;
      break;
    }
    if (weighted > largest) {
      largest = weighted;
      worst = i;
    }
  }
  if (worst < 0) return {};
  const Index n = system.size();
  return worst < n ? system.unknown_name(worst) + " displacement"
                   : system.unknown_name(worst - n) + " velocity";
}

// ---------------------------------------------------------------------------------------------
// The steppers

SundialsStepper::SundialsStepper(CallbackState& state, const Vector& u0, const Vector& v0,
                                 const std::function<void*(N_Vector y)>& create, MemoryFree free,
                                 const Getters& getters)
    : state_(state),
      getters_(getters),
      y_(make_vector(2 * state.n, state.context)),
      errors_(make_vector(2 * state.n, state.context)),
      weights_(make_vector(2 * state.n, state.context)),
      memory_(nullptr, MemoryDeleter{free}) {
  join(u0, v0, y_.get());
  memory_.reset(require(create(y_.get()), "the integrator's Create"));
}

void SundialsStepper::set_segment(const Segment& segment) { state_.segment = segment; }

int SundialsStepper::check(int flag, const char* call) const {
  return sundials_support::check(flag, call, getters_.module);
}

int SundialsStepper::check_linear(int flag, const char* call) const {
  return sundials_support::check(flag, call, getters_.linear_solver_module);
}

long SundialsStepper::read(const NamedCount& count) const {
  long value = 0;
  check(count.get(memory(), &value), count.name);
  return value;
}

SolverCounters SundialsStepper::counters() const {
  SolverCounters counters = banked_;
  counters.steps += read(getters_.steps);
  counters.nonlinear_iterations += read(getters_.nonlinear_iterations);
  counters.failures += read(getters_.error_test_failures) + read(getters_.solve_failures);
  return counters;
}

FailureSite SundialsStepper::failure_site() const {
  // Best effort: a getter that fails here leaves its part of the site unknown.
  FailureSite site;
  double t = 0.0;
  if (getters_.current_time(memory(), &t) >= 0) site.time = t;
  if (getters_.local_errors(memory(), errors_.get()) >= 0 &&
      getters_.error_weights(memory(), weights_.get()) >= 0)
    site.component = worst_component(state_.system, errors_.get(), weights_.get());
  site.detail = state_.guard.take_message();
  if (site.detail.empty()) site.detail = log_.last_error();
  return site;
}

void SundialsStepper::throw_solve_failure(int flag, const char* call) const {
  throw_failure(flag, call, getters_.module, failure_site());
}

namespace {

/// What one run needs beside its Stepper: the SUNDIALS context and the callbacks' state,
/// created with it when the output loop first needs to step and freed with it.
class SundialsRun final : public Stepper {
 public:
  SundialsRun(SecondOrderSystem& system, NewtonForm form,
              const SundialsStepperFactory& make_stepper, const InitialState& start)
      : state_(system, context_.get(), form), stepper_(make_stepper(state_, start)) {}

  void set_segment(const Segment& segment) override { stepper_->set_segment(segment); }
  void set_stop_time(double t) override { stepper_->set_stop_time(t); }
  void set_step_budget(long steps) override { stepper_->set_step_budget(steps); }
  std::optional<double> advance_to(double t, Vector& u, Vector& v) override {
    return stepper_->advance_to(t, u, v);
  }
  void crossing_directions(std::vector<int>& direction) const override {
    stepper_->crossing_directions(direction);
  }
  void restart(double t, const Vector& u, const Vector& v, const Vector& a) override {
    stepper_->restart(t, u, v, a);
  }
  /// The stepper's counters with the callbacks' and the linear solver's.
  [[nodiscard]] SolverCounters counters() const override {
    SolverCounters counters = stepper_->counters();
    counters.residual_evaluations = state_.residual_evaluations;
    counters.jacobian_evaluations = state_.jacobian_evaluations;
    counters.sensitivity_residuals = state_.sensitivity_residuals;
    state_.add_linear_counters(counters);
    return counters;
  }

 private:
  Context context_;  // outlives everything below
  CallbackState state_;
  std::unique_ptr<Stepper> stepper_;
};

}  // namespace

SolverCounters integrate_in_segments(SecondOrderSystem& system, const Vector& u0,
                                     const Vector& v0, const std::vector<double>& output_times,
                                     const Observer& observe, long max_steps, NewtonForm form,
                                     const SundialsStepperFactory& make_stepper,
                                     bool restart_at_breakpoints) {
  return segmented::integrate_in_segments(
      system, u0, v0, output_times, observe, max_steps,
      [&](const InitialState& start) -> std::unique_ptr<Stepper> {
        return std::make_unique<SundialsRun>(system, form, make_stepper, start);
      },
      restart_at_breakpoints);
}

}  // namespace monovbi::sundials_support
