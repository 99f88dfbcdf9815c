// SUNDIALS IDA: variable-order (1–5), variable-step BDF in fixed-leading-coefficient form
// (Hindmarsh et al. 2005, ACM TOMS 31(3); Brenan, Campbell & Petzold 1996) applied to the
// first-order form of r(t, u, v, a) = 0 with y = [u; v], y' = [v; a]:
//
//     F(t, y, y') = [ y'_u − v ; r(t, u, v, y'_v) ] = 0,
//
// Newton matrix ∂F/∂y + cj ∂F/∂y' = [[cj I, −I], [∂r/∂u, ∂r/∂v + cj M]], solved through its
// Schur complement cj²M + cj ∂r/∂v + ∂r/∂u on n unknowns (second_order_newton.hpp) or, with
// linear_solver = "full", factored whole by KLU.
//
// Linked from IDAS, which is IDA with forward sensitivities added (the same solver, the same
// calls): IDA and IDAS define the same symbols, so one binary holds only one of them.

#include <idas/idas.h>
#include <idas/idas_ls.h>

#include "solvers/integrator_factories.hpp"
#include "solvers/sundials_support.hpp"

namespace monovbi {
namespace {

using namespace sundials_support;

int ida_residual(double t, N_Vector y, N_Vector yp, N_Vector F, void* user_data) {
  auto& state = *static_cast<CallbackState*>(user_data);
  return state.guard.run([&] {
    const double te = state.load(t, y);
    const Index n = state.n;
    view(F).head(n) = view(yp).head(n) - state.v;
    state.w = view(yp).tail(n);  // accelerations
    state.system.residual(te, state.u, state.v, state.w, state.r);
    view(F).tail(n) = state.r;
    ++state.residual_evaluations;
  });
}

int ida_jacobian(double t, double cj, N_Vector y, N_Vector /*yp*/, N_Vector /*F*/, SUNMatrix J,
                 void* user_data, N_Vector, N_Vector, N_Vector) {
  auto& state = *static_cast<CallbackState*>(user_data);
  return state.guard.run([&] {
    const double te = state.load(t, y);
    if (state.second_order) {
      state.second_order->write(J, te, state.u, state.v, BlockForm::ida(cj));
    } else {
      state.evaluate_tangents(te, {.stiffness = 1.0}, {.mass = cj, .damping = 1.0});
      state.newton->write(J, state.system.pattern_epoch(te), Block::identity(cj),
                          Block::identity(-1.0), Block::sparse(state.by_u),
                          Block::sparse(state.by_v));
    }
    ++state.jacobian_evaluations;
  });
}

int ida_switching(double t, N_Vector y, N_Vector /*yp*/, double* g, void* user_data) {
  auto& state = *static_cast<CallbackState*>(user_data);
  return state.guard.run([&] { state.switching_functions(t, y, g); });
}

const SundialsStepper::Getters ida_getters{
    .module = Module::ida,
    .linear_solver_module = Module::ida_linear_solver,
    .steps = {IDAGetNumSteps, "IDAGetNumSteps"},
    .nonlinear_iterations = {IDAGetNumNonlinSolvIters, "IDAGetNumNonlinSolvIters"},
    .error_test_failures = {IDAGetNumErrTestFails, "IDAGetNumErrTestFails"},
    .solve_failures = {IDAGetNumStepSolveFails, "IDAGetNumStepSolveFails"},
    .current_time = IDAGetCurrentTime,
    .local_errors = IDAGetEstLocalErrors,
    .error_weights = IDAGetErrWeights,
};

class IdaStepper final : public SundialsStepper {
 public:
  IdaStepper(CallbackState& state, const IntegratorOptions& options, const InitialState& start)
      : SundialsStepper(
            state, start.u, start.v, [&](N_Vector) { return IDACreate(state.context); }, IDAFree,
            ida_getters),
        yp_(make_vector(2 * state.n, state.context)),
        tolerances_(absolute_tolerances(state, options)) {
    join(start.v, start.a, yp_.get());  // consistent: a from the equations of motion
    check(IDASetErrHandlerFn(memory(), MessageLog::handler, log()), "IDASetErrHandlerFn");
    check(IDAInit(memory(), ida_residual, start.t, y(), yp_.get()), "IDAInit");
    check(IDASVtolerances(memory(), options.rtol, tolerances_.get()), "IDASVtolerances");
    check(IDASetUserData(memory(), &state), "IDASetUserData");
    check(IDASetMaxOrd(memory(), options.max_order), "IDASetMaxOrd");
    attach_linear_solver();
    if (const auto modes = static_cast<int>(state.system.mode_count()); modes > 0) {
      check(IDARootInit(memory(), modes, ida_switching), "IDARootInit");
      // A switching function may stay at zero (a tyre off the bridge with no load change).
      check(IDASetNoInactiveRootWarn(memory()), "IDASetNoInactiveRootWarn");
    }
  }

  void set_stop_time(double t) override { check(IDASetStopTime(memory(), t), "IDASetStopTime"); }

  void set_step_budget(long steps) override {
    check(IDASetMaxNumSteps(memory(), steps), "IDASetMaxNumSteps");
  }

  std::optional<double> advance_to(double t, Vector& u, Vector& v) override {
    double reached = t;
    const int flag = IDASolve(memory(), t, &reached, y(), yp_.get(), IDA_NORMAL);
    if (flag < 0) throw_solve_failure(flag, "IDASolve");
    split(y(), u, v);
    if (flag == IDA_ROOT_RETURN) return reached;
    return std::nullopt;
  }

  void crossing_directions(std::vector<int>& direction) const override {
    direction.resize(state().system.mode_count());
    check(IDAGetRootInfo(memory(), direction.data()), "IDAGetRootInfo");
  }

  void restart(double t, const Vector& u, const Vector& v, const Vector& a) override {
    bank_counters();  // IDAReInit zeroes IDA's counters
    join(u, v, y());
    join(v, a, yp_.get());
    check(IDAReInit(memory(), t, y(), yp_.get()), "IDAReInit");
  }

 private:
  /// IDASetJacFn only after IDASetLinearSolver, which resets the Jacobian to difference quotients.
  void attach_linear_solver() {
    check_linear(IDASetLinearSolver(memory(), state().newton_solver(), state().newton_matrix()),
                 "IDASetLinearSolver");
    check_linear(IDASetJacFn(memory(), ida_jacobian), "IDASetJacFn");
  }

  OwnedVector yp_, tolerances_;
};

class IdaIntegrator final : public Integrator {
 public:
  explicit IdaIntegrator(const IntegratorOptions& options)
      : options_(options), form_(newton_form(options.linear_solver)) {}

  SolverCounters integrate(SecondOrderSystem& system, const Vector& u0, const Vector& v0,
                           const std::vector<double>& output_times,
                           const Observer& observe) override {
    return integrate_in_segments(
        system, u0, v0, output_times, observe, options_.max_steps, form_,
        [this](CallbackState& state, const InitialState& start) -> std::unique_ptr<Stepper> {
          return std::make_unique<IdaStepper>(state, options_, start);
        },
        options_.at_breakpoints == "restart");
  }

 private:
  IntegratorOptions options_;
  NewtonForm form_;
};

}  // namespace

std::unique_ptr<Integrator> make_ida(const IntegratorOptions& options) {
  return std::make_unique<IdaIntegrator>(options);
}

}  // namespace monovbi
