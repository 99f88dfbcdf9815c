// SUNDIALS ARKODE's ARKStep with a diagonally implicit Runge–Kutta table, fully implicit
// (Hindmarsh et al. 2005, ACM TOMS 31(3); Reynolds et al., ARKODE; tables of Kennedy &
// Carpenter 2003, 2019), applied to the first-order form with y = [u; v] and identity mass:
//
//     y' = f_i(t, y) = [ v ; −M⁻¹ r(t, u, v, 0) ].
//
// The lumped M⁻¹ is folded into f_i: ARKStep's own mass-matrix support costs O(N²) per setup in
// 6.4 (SUNMatScaleAdd). Jacobian ∂f_i/∂y = [[0, I], [−M⁻¹ ∂r/∂u, −M⁻¹ ∂r/∂v]]. By default
// ARKStep's I − γJ is solved through its Schur complement M + γ ∂r/∂v + γ² ∂r/∂u on n unknowns
// (second_order_newton.hpp), which keeps ∂r/∂u and ∂r/∂v, not M⁻¹ times them, so that a saved
// Jacobian serves any γ; with linear_solver = "full" the 2n matrix is stored, the zero
// diagonal of its upper-left block included, so that I − γJ needs no new entries.
// ARKStepSetLinear is not called: it would refactor at every stage of a time-varying system.

#include <memory>
#include <stdexcept>
#include <string>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher_dirk.h>
#include <fmt/format.h>

#include "solvers/integrator_factories.hpp"
#include "solvers/sundials_support.hpp"

namespace monovbi {
namespace {

using namespace sundials_support;

struct ButcherTableDeleter {
  void operator()(ARKodeButcherTable table) const noexcept { ARKodeButcherTable_Free(table); }
};
using OwnedTable = std::unique_ptr<ARKodeButcherTableMem, ButcherTableDeleter>;

/// The trapezoidal rule as a two-stage explicit-first-stage DIRK: c = (0, 1),
/// A = (0, 0; ½, ½), b = (½, ½), order 2, no embedding (fixed steps only). At a fixed step it
/// equals Newmark with β = ¼, γ = ½.
OwnedTable trapezoid_table() {
  double c[] = {0.0, 1.0};
  double A[] = {0.0, 0.0, 0.5, 0.5};  // row-major
  double b[] = {0.5, 0.5};
  return OwnedTable(
      require(ARKodeButcherTable_Create(2, 2, 0, c, A, b, nullptr), "ARKodeButcherTable_Create"));
}

/// An ARKODE DIRK table by its name ("ARKODE_ARK436L2SA_DIRK_6_3_4", ...), or "trapezoid".
OwnedTable load_table(const std::string& name) {
  if (name == "trapezoid") return trapezoid_table();
  OwnedTable table(ARKodeButcherTable_LoadDIRKByName(name.c_str()));
  if (!table) throw std::invalid_argument(fmt::format("unknown ARKODE DIRK table '{}'", name));
  return table;
}

/// A ← diag(scale) · A, keeping A's pattern (explicit zeros included).
void scale_rows(SparseMatrix& A, const Vector& scale) {
  for (Index j = 0; j < A.outerSize(); ++j)
    for (SparseMatrix::InnerIterator entry(A, j); entry; ++entry)
      entry.valueRef() *= scale[entry.row()];
}

int arkode_rhs(double t, N_Vector y, N_Vector ydot, void* user_data) {
  auto& state = *static_cast<CallbackState*>(user_data);
  return state.guard.run([&] {
    const double te = state.load(t, y);
    const Index n = state.n;
    state.w.setZero();  // r(t, u, v, 0) = C v + K u − f
    state.system.residual(te, state.u, state.v, state.w, state.r);
    view(ydot).head(n) = state.v;
    view(ydot).tail(n) = -state.r.cwiseQuotient(state.system.mass_diagonal());
    ++state.residual_evaluations;
  });
}

int arkode_jacobian(double t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user_data, N_Vector,
                    N_Vector, N_Vector) {
  auto& state = *static_cast<CallbackState*>(user_data);
  return state.guard.run([&] {
    const double te = state.load(t, y);
    ++state.jacobian_evaluations;
    if (state.second_order) {
      state.second_order->write(J, te, state.u, state.v, BlockForm::arkode_jacobian());
      return;
    }
    state.evaluate_tangents(te, {.stiffness = 1.0}, {.damping = 1.0});
    const Vector minus_inverse_mass = -state.system.mass_diagonal().cwiseInverse();
    scale_rows(state.by_u, minus_inverse_mass);
    scale_rows(state.by_v, minus_inverse_mass);
    state.newton->write(J, state.system.pattern_epoch(te), Block::identity(0.0),
                        Block::identity(1.0), Block::sparse(state.by_u), Block::sparse(state.by_v));
  });
}

int arkode_switching(double t, N_Vector y, double* g, void* user_data) {
  auto& state = *static_cast<CallbackState*>(user_data);
  return state.guard.run([&] { state.switching_functions(t, y, g); });
}

const SundialsStepper::Getters arkode_getters{
    .module = Module::arkode,
    .linear_solver_module = Module::arkode_linear_solver,
    .steps = {ARKStepGetNumSteps, "ARKStepGetNumSteps"},
    .nonlinear_iterations = {ARKStepGetNumNonlinSolvIters, "ARKStepGetNumNonlinSolvIters"},
    .error_test_failures = {ARKStepGetNumErrTestFails, "ARKStepGetNumErrTestFails"},
    .solve_failures = {ARKStepGetNumStepSolveFails, "ARKStepGetNumStepSolveFails"},
    .current_time = ARKStepGetCurrentTime,
    .local_errors = ARKStepGetEstLocalErrors,
    .error_weights = ARKStepGetErrWeights,
};

class ArkodeStepper final : public SundialsStepper {
 public:
  ArkodeStepper(CallbackState& state, const IntegratorOptions& options, ARKodeButcherTable table,
                const InitialState& start)
      : SundialsStepper(
            state, start.u, start.v,
            [&](N_Vector y) {
              return ARKStepCreate(nullptr, arkode_rhs, start.t, y, state.context);
            },
            ARKStepFree, arkode_getters),
        tolerances_(absolute_tolerances(state, options)) {
    check(ARKStepSetErrHandlerFn(memory(), MessageLog::handler, log()), "ARKStepSetErrHandlerFn");
    check(ARKStepSetUserData(memory(), &state), "ARKStepSetUserData");
    use_lagrange_interpolant();
    check(ARKStepSetTables(memory(), table->q, table->p, table, nullptr), "ARKStepSetTables");
    check(ARKStepSVtolerances(memory(), options.rtol, tolerances_.get()), "ARKStepSVtolerances");
    attach_linear_solver();
    if (const auto modes = static_cast<int>(state.system.mode_count()); modes > 0) {
      check(ARKStepRootInit(memory(), modes, arkode_switching), "ARKStepRootInit");
      check(ARKStepSetNoInactiveRootWarn(memory()), "ARKStepSetNoInactiveRootWarn");
    }
    keep_newton_test_honest();
    predict_stages_from_the_interpolant();
    refactor_when_gamma_moves();
    if (options.fixed_step > 0.0) use_fixed_step(options.fixed_step);
  }

  void set_stop_time(double t) override {
    check(ARKStepSetStopTime(memory(), t), "ARKStepSetStopTime");
  }

  void set_step_budget(long steps) override {
    check(ARKStepSetMaxNumSteps(memory(), steps), "ARKStepSetMaxNumSteps");
  }

  std::optional<double> advance_to(double t, Vector& u, Vector& v) override {
    double reached = t;
    const int flag = ARKStepEvolve(memory(), t, y(), &reached, ARK_NORMAL);
    if (flag < 0) throw_solve_failure(flag, "ARKStepEvolve");
    split(y(), u, v);
    if (flag == ARK_ROOT_RETURN) return reached;
    return std::nullopt;
  }

  void crossing_directions(std::vector<int>& direction) const override {
    direction.resize(state().system.mode_count());
    check(ARKStepGetRootInfo(memory(), direction.data()), "ARKStepGetRootInfo");
  }

  /// ARKStepReset keeps ARKStep's counters (unlike IDAReInit), so nothing is banked.
  void restart(double t, const Vector& u, const Vector& v, const Vector& /*a*/) override {
    join(u, v, y());
    check(ARKStepReset(memory(), t, y()), "ARKStepReset");
  }

 private:
  void attach_linear_solver() {
    check_linear(ARKStepSetLinearSolver(memory(), state().newton_solver(), state().newton_matrix()),
                 "ARKStepSetLinearSolver");
    check_linear(ARKStepSetJacFn(memory(), arkode_jacobian), "ARKStepSetJacFn");
  }

  /// The output between steps comes from ARKStep's dense output, and the accelerations from the
  /// equations of motion at that state, a = −M⁻¹ r(t, u, v, 0): an interpolation error δu in a
  /// stiff component comes back multiplied by K/M. The default Hermite interpolant is built from
  /// f at the step ends, which carries the stiff components' errors; on jiaoxin.toml at rtol 1e-3
  /// it put a 1.4 m/s² bump (a 6 ms hump inside one step, with δu ~ 1e-8 m) on a 0.4 m/s² mid-span
  /// VVA. The Lagrange interpolant through the last solution values, which SUNDIALS recommends
  /// for stiff problems, leaves 1 % (the steps are the same).
  void use_lagrange_interpolant() {
    check(ARKStepSetInterpolantType(memory(), ARK_INTERP_LAGRANGE), "ARKStepSetInterpolantType");
  }

  /// ARKStep accepts a stage when min(1, rate)·‖update‖ < 0.1, where the rate estimate lives
  /// from one Newton-matrix setup to the next and by default shrinks ×0.3 per iteration. On a
  /// (nearly) linear system the observed rates are ~0, so after a few stages the first update
  /// is accepted whatever its size, and a Newton matrix built for an older γ (up to 20 % off)
  /// then leaves stage errors that the embedded estimate does not see: on TwoMassChain the error
  /// at rtol 1e-9 came out 100× that at 1e-7. With the shrink factor 1 the estimate stays at 1
  /// between setups, so a stage is accepted only when its own last update is small.
  void keep_newton_test_honest() {
    check(ARKStepSetNonlinCRDown(memory(), 1.0), "ARKStepSetNonlinCRDown");
  }

  /// Each stage's Newton iteration starts from the dense output of the last step extrapolated
  /// to the stage time (ARKStep's "maximum order" predictor) instead of the last solution. On
  /// this nearly linear system a good guess is most of the solve: on jiaoxin.toml at rtol 1e-4
  /// it cut the residual evaluations by 18 % (93 800 → 77 400) at the same steps. After a
  /// restart, with no history, ARKStep falls back to the last solution.
  void predict_stages_from_the_interpolant() {
    check(ARKStepSetPredictorMethod(memory(), 1), "ARKStepSetPredictorMethod");
  }

  /// ARKStep sets up its Newton matrix afresh when γ = h·a_ii has moved by more than this
  /// fraction since the last setup (SUNDIALS' default 0.2). A Newton matrix for a γ that is off
  /// by δ converges at a rate of about δ per iteration, and the honest test above needs the
  /// last update below a tenth of the tolerance within three iterations: at 20 % that failed
  /// 634 times on jiaoxin.toml at rtol 1e-4, each failure costing a new Jacobian and the stage
  /// again. With the Schur solver a setup for a new γ reuses the saved Jacobian and is one
  /// refactorization of S, so at 5 % the failures all but vanish (9) for cheap setups.
  void refactor_when_gamma_moves() {
    check(ARKStepSetDeltaGammaMax(memory(), 0.05), "ARKStepSetDeltaGammaMax");
  }

  /// With a fixed step no error test checks the stages, so the Newton iteration must solve
  /// them, not merely to a tenth of the tolerances: the convergence coefficient is 1e-6 instead
  /// of 0.1, with room for ten iterations, and the honest test above applies it to each stage's
  /// own last update. For constant matrices (and γ is constant at a fixed step) the first
  /// update, which ARKStep always takes, solves a linear stage equation to round-off and a
  /// second one of round-off size confirms it; otherwise the iteration goes on until its update
  /// is below 1e-6 of the tolerances.
  void use_fixed_step(double h) {
    check(ARKStepSetFixedStep(memory(), h), "ARKStepSetFixedStep");
    check(ARKStepSetNonlinConvCoef(memory(), 1e-6), "ARKStepSetNonlinConvCoef");
    check(ARKStepSetMaxNonlinIters(memory(), 10), "ARKStepSetMaxNonlinIters");
  }

  OwnedVector tolerances_;
};

class ArkodeIntegrator final : public Integrator {
 public:
  explicit ArkodeIntegrator(const IntegratorOptions& options)
      : options_(options), form_(newton_form(options.linear_solver)), table_(load_table(options.table)) {
    if (table_->d == nullptr && !(options.fixed_step > 0.0))
      throw std::invalid_argument(fmt::format(
          "ARKODE table '{}' has no embedded error estimate: set a fixed step", options.table));
  }

  SolverCounters integrate(SecondOrderSystem& system, const Vector& u0, const Vector& v0,
                           const std::vector<double>& output_times,
                           const Observer& observe) override {
    return integrate_in_segments(
        system, u0, v0, output_times, observe, options_.max_steps, form_,
        [this](CallbackState& state, const InitialState& start) -> std::unique_ptr<Stepper> {
          return std::make_unique<ArkodeStepper>(state, options_, table_.get(), start);
        },
        options_.at_breakpoints == "restart");
  }

 private:
  IntegratorOptions options_;
  NewtonForm form_;
  OwnedTable table_;
};

}  // namespace

int arkode_table_order(const std::string& table) {
  const int order = load_table(table)->q;
  if (order < 1) throw std::logic_error(fmt::format("ARKODE table '{}' states no order of accuracy", table));
  return order;
}

std::unique_ptr<Integrator> make_arkode(const IntegratorOptions& options) {
  return std::make_unique<ArkodeIntegrator>(options);
}

}  // namespace monovbi
