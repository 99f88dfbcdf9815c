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
//
// Forward sensitivities (integrate_with_sensitivities): per parameter, s = ∂y/∂ε obeys
// ∂F/∂y·s + ∂F/∂y'·s' + ∂F/∂ε = 0, whose residual the model's neighbour at ε = h gives as one
// directional difference (core/parameter_neighbour.hpp). IDAS integrates s beside y under the
// same error test (IDASensEEtolerances, IDASetSensErrCon) and solves for it with the state's
// Newton matrix; at a restart s is continuous and s' follows from the equations.

#include <idas/idas.h>
#include <idas/idas_ls.h>

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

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

/// The sensitivity residuals: for each parameter, [s'_u − s_v; (r_h(t, y + h·s, y' + h·s') −
/// r(t, y, y'))/h] with r_h its neighbour's residual and r(t, y, y') the tail of F, which IDAS
/// evaluates at (y, y') before it calls this.
int ida_sensitivity_residual(int count, double t, N_Vector y, N_Vector yp, N_Vector F, N_Vector* yS,
                             N_Vector* ypS, N_Vector* FS, void* user_data, N_Vector, N_Vector, N_Vector) {
  auto& state = *static_cast<CallbackState*>(user_data);
  return state.guard.run([&] {
    const double te = state.segment.evaluation_time(t);
    const Index n = state.n;
    const auto state_now = view(y), rates_now = view(yp), residual_now = view(F);
    for (int i = 0; i < count; ++i) {
      const ParameterNeighbour& neighbour = (*state.neighbours)[static_cast<std::size_t>(i)];
      const double h = neighbour.step;
      const auto s = view(yS[i]), s_rate = view(ypS[i]);
      auto out = view(FS[i]);
      out.head(n) = s_rate.head(n) - s.tail(n);
      state.u = state_now.head(n) + h * s.head(n);
      state.v = state_now.tail(n) + h * s.tail(n);
      state.w = rates_now.tail(n) + h * s_rate.tail(n);
      neighbour.system->residual(te, state.u, state.v, state.w, state.r);
      out.tail(n) = (state.r - residual_now.tail(n)) / h;
      ++state.sensitivity_residuals;
    }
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
    if (state.neighbours) start_sensitivities(options, start);
  }

  /// The sensitivities ∂u/∂ε, ∂v/∂ε at the state last reached (empty without neighbours).
  [[nodiscard]] const std::vector<Vector>& du() const { return du_; }
  [[nodiscard]] const std::vector<Vector>& dv() const { return dv_; }

  void set_stop_time(double t) override { check(IDASetStopTime(memory(), t), "IDASetStopTime"); }

  void set_step_budget(long steps) override {
    check(IDASetMaxNumSteps(memory(), steps), "IDASetMaxNumSteps");
  }

  std::optional<double> advance_to(double t, Vector& u, Vector& v) override {
    double reached = t;
    const int flag = IDASolve(memory(), t, &reached, y(), yp_.get(), IDA_NORMAL);
    if (flag < 0) throw_solve_failure(flag, "IDASolve");
    split(y(), u, v);
    if (!du_.empty()) {
      double at = reached;
      check(IDAGetSens(memory(), &at, sensitivities_->data()), "IDAGetSens");
      for (std::size_t i = 0; i < du_.size(); ++i) split(sensitivities_->data()[i], du_[i], dv_[i]);
    }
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
    if (!du_.empty()) {
      consistent_sensitivities(t, u, v, a);
      check(IDASensReInit(memory(), corrector_, sensitivities_->data(), sensitivity_rates_->data()),
            "IDASensReInit");
    }
  }

 private:
  /// IDASetJacFn only after IDASetLinearSolver, which resets the Jacobian to difference quotients.
  void attach_linear_solver() {
    check_linear(IDASetLinearSolver(memory(), state().newton_solver(), state().newton_matrix()),
                 "IDASetLinearSolver");
    check_linear(IDASetJacFn(memory(), ida_jacobian), "IDASetJacFn");
  }

  /// N_Vector arrays as IDAS takes them, freed with N_VDestroyVectorArray.
  class VectorArray {
   public:
    VectorArray(int count, N_Vector like) : data_(N_VCloneVectorArray(count, like)), count_(count) {
      if (!data_) throw std::runtime_error("N_VCloneVectorArray failed (out of memory)");
    }
    ~VectorArray() { N_VDestroyVectorArray(data_, count_); }
    VectorArray(const VectorArray&) = delete;
    VectorArray& operator=(const VectorArray&) = delete;
    [[nodiscard]] N_Vector* data() const { return data_; }

   private:
    N_Vector* data_;
    int count_;
  };

  void start_sensitivities(const IntegratorOptions& options, const InitialState& start) {
    const auto& neighbours = *state().neighbours;
    const int count = static_cast<int>(neighbours.size());
    if (options.sensitivity_corrector == "simultaneous") corrector_ = IDA_SIMULTANEOUS;
    else if (options.sensitivity_corrector != "staggered")
      throw std::invalid_argument(fmt::format("unknown sensitivity corrector '{}' (expected staggered or simultaneous)",
                                              options.sensitivity_corrector));
    sensitivities_ = std::make_unique<VectorArray>(count, y());
    sensitivity_rates_ = std::make_unique<VectorArray>(count, y());
    for (const ParameterNeighbour& neighbour : neighbours) {
      du_.push_back(neighbour.du0);
      dv_.push_back(neighbour.dv0);
    }
    consistent_sensitivities(start.t, start.u, start.v, start.a);
    check(IDASensInit(memory(), count, corrector_, ida_sensitivity_residual, sensitivities_->data(),
                      sensitivity_rates_->data()),
          "IDASensInit");
    // The sensitivities are per relative change of their parameter: the state's own scale,
    // so the state's tolerances serve them (p̄ = 1). In the error test, they set the steps
    // too; out of it, they ride on the state's steps, cheaper and less accurate.
    check(IDASensEEtolerances(memory()), "IDASensEEtolerances");
    check(IDASetSensErrCon(memory(), options.sensitivity_error_control ? SUNTRUE : SUNFALSE), "IDASetSensErrCon");
  }

  /// s = [du; dv] and s' = [dv; da] at (t, u, v, a), da from each neighbour's equations of
  /// motion at the state moved by h·s: the sensitivities' consistent rates.
  void consistent_sensitivities(double t, const Vector& u, const Vector& v, const Vector& a) {
    auto& neighbours = *state().neighbours;
    const double te = state().segment.evaluation_time(t);
    Vector moved_u, moved_v, moved_a;
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      const double h = neighbours[i].step;
      moved_u = u + h * du_[i];
      moved_v = v + h * dv_[i];
      moved_a.resize(u.size());
      accelerations_from_equations_of_motion(*neighbours[i].system, te, moved_u, moved_v, moved_a);
      join(du_[i], dv_[i], sensitivities_->data()[i]);
      const Vector da = (moved_a - a) / h;
      join(dv_[i], da, sensitivity_rates_->data()[i]);
    }
  }

  OwnedVector yp_, tolerances_;
  int corrector_ = IDA_STAGGERED;
  std::unique_ptr<VectorArray> sensitivities_, sensitivity_rates_;
  std::vector<Vector> du_, dv_;
};

/// The system as the integrator sees it while it integrates sensitivities: the model itself,
/// except that a mode switched on it is switched on every neighbour too, so that each
/// neighbour's residual is the same set of equations.
class SystemWithNeighbours final : public SecondOrderSystem {
 public:
  SystemWithNeighbours(SecondOrderSystem& system, std::vector<ParameterNeighbour>& neighbours)
      : system_(system), neighbours_(neighbours) {}

  Index size() const override { return system_.size(); }
  const Vector& mass_diagonal() const override { return system_.mass_diagonal(); }
  void residual(double t, const Vector& u, const Vector& v, const Vector& a, Vector& r) const override {
    system_.residual(t, u, v, a, r);
  }
  void tangent(double t, const Vector& u, const Vector& v, TangentCoefficients c, SparseMatrix& G) const override {
    system_.tangent(t, u, v, c, G);
  }
  void tangent_blocks(double t, const Vector& u, const Vector& v, SparseMatrix& by_u,
                      SparseMatrix& by_v) const override {
    system_.tangent_blocks(t, u, v, by_u, by_v);
  }
  std::uint64_t pattern_epoch(double t) const override { return system_.pattern_epoch(t); }
  std::vector<double> breakpoints(double t0, double t1) const override { return system_.breakpoints(t0, t1); }
  std::vector<double> discontinuities(double t0, double t1) const override {
    return system_.discontinuities(t0, t1);
  }
  std::span<const Subsystem> subsystems() const override { return system_.subsystems(); }
  void subsystem_residual(std::size_t s, double t, const Vector& u, const Vector& v, const Vector& a,
                          Vector& r) const override {
    system_.subsystem_residual(s, t, u, v, a, r);
  }
  void subsystem_tangent(std::size_t s, TangentCoefficients c, SparseMatrix& G) const override {
    system_.subsystem_tangent(s, c, G);
  }
  void interaction_forces(double t, const Vector& u, const Vector& v, Vector& F) const override {
    system_.interaction_forces(t, u, v, F);
  }
  std::size_t mode_count() const override { return system_.mode_count(); }
  void switching_functions(double t, const Vector& u, const Vector& v, std::span<double> g) const override {
    system_.switching_functions(t, u, v, g);
  }
  bool set_modes(std::span<const int> direction) override {
    for (ParameterNeighbour& neighbour : neighbours_) neighbour.system->set_modes(direction);
    return system_.set_modes(direction);
  }
  std::string unknown_name(Index i) const override { return system_.unknown_name(i); }

 private:
  SecondOrderSystem& system_;
  std::vector<ParameterNeighbour>& neighbours_;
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

  bool has_sensitivities() const override { return true; }

  SolverCounters integrate_with_sensitivities(SecondOrderSystem& system, std::vector<ParameterNeighbour>& neighbours,
                                              const Vector& u0, const Vector& v0,
                                              const std::vector<double>& output_times,
                                              const SensitivityObserver& observe) override {
    std::vector<Vector> du0, dv0;
    for (const ParameterNeighbour& neighbour : neighbours) {
      if (!neighbour.system || neighbour.system->size() != system.size() || neighbour.du0.size() != system.size() ||
          neighbour.dv0.size() != system.size() || !(neighbour.step != 0.0))
        throw std::invalid_argument("a parameter's neighbour must have the system's unknowns and a nonzero step");
      du0.push_back(neighbour.du0);
      dv0.push_back(neighbour.dv0);
    }
    SystemWithNeighbours coupled(system, neighbours);
    const IdaStepper* live = nullptr;  // the first output comes before the stepper exists
    const Observer report = [&](double t, const Vector& u, const Vector& v, const Vector& a) {
      observe(t, u, v, a, live ? live->du() : du0, live ? live->dv() : dv0);
    };
    return integrate_in_segments(
        coupled, u0, v0, output_times, report, options_.max_steps, form_,
        [&](CallbackState& state, const InitialState& start) -> std::unique_ptr<Stepper> {
          state.neighbours = &neighbours;
          auto stepper = std::make_unique<IdaStepper>(state, options_, start);
          live = stepper.get();
          return stepper;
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
