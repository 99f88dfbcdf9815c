#pragma once
// What IDA and ARKStep share on top of SUNDIALS 6.4 (Hindmarsh et al. 2005, "SUNDIALS: Suite
// of nonlinear and differential/algebraic equation solvers", ACM TOMS 31(3)): the callbacks'
// state, the stepper base over the integrator memory, and the run that drives it through the
// output loop. The pieces below it: sundials_handles.hpp (handles and return codes),
// newton_matrix.hpp (the first-order Newton matrix and KLU), segmented_output.hpp (the output
// loop, free of SUNDIALS). A port to SUNDIALS 7 (SUNContext_Create(SUN_COMM_NULL, ...),
// SUNErrCode, sunrealtype) touches sundials_handles.* and the few module calls in
// ida_integrator.cpp and arkode_integrator.cpp.
//
// Both integrators work on the first-order state y = [u; v] of length 2n.

#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "core/second_order_system.hpp"
#include "solvers/integrator.hpp"
#include "solvers/newton_matrix.hpp"
#include "solvers/second_order_newton.hpp"
#include "solvers/segmented_output.hpp"
#include "solvers/sundials_handles.hpp"

namespace monovbi::sundials_support {

using segmented::InitialState;
using segmented::Segment;
using segmented::Stepper;

// ---------------------------------------------------------------------------------------------
// State shared by the callbacks

/// How the Newton systems are solved: on the 2n first-order unknowns (SUNDIALS' KLU on the
/// block matrix, the reference) or on the n second-order ones (SecondOrderNewton).
enum class NewtonForm { first_order, second_order };

/// IntegratorOptions::linear_solver as a NewtonForm; throws std::invalid_argument otherwise.
NewtonForm newton_form(const std::string& linear_solver);

/// Exceptions must not unwind through SUNDIALS' C frames. A callback runs its body through
/// run(), which turns an exception into SUNDIALS' "unrecoverable" return value and keeps it.
class CallbackGuard {
 public:
  template <class Body>
  int run(Body&& body) noexcept {
    try {
      body();
      return 0;
    } catch (...) {
      if (!pending_) pending_ = std::current_exception();
      return -1;
    }
  }
  /// Keeps error unless an earlier one is kept, for code that must return a flag itself.
  void keep(std::exception_ptr error) noexcept {
    if (!pending_) pending_ = std::move(error);
  }
  /// The message of the kept exception, or "" when there is none; clears it.
  std::string take_message();

 private:
  std::exception_ptr pending_;
};

/// What the callbacks of either integrator need: the system, scratch space, the segment being
/// integrated, the Newton matrix in one of its two forms, and the callback work done so far.
struct CallbackState {
  CallbackState(SecondOrderSystem& model, SUNContext sundials_context, NewtonForm form);

  SecondOrderSystem& system;
  SUNContext context;
  Index n;
  Vector u, v, w, r;        // scratch, size n
  SparseMatrix by_u, by_v;  // tangent blocks (first-order form)
  Segment segment;
  CallbackGuard guard;
  std::unique_ptr<NewtonMatrix> newton;                // NewtonForm::first_order, else null
  std::unique_ptr<SecondOrderNewton> second_order;     // NewtonForm::second_order, else null
  long residual_evaluations = 0;
  long jacobian_evaluations = 0;
  /// Forward sensitivities (IDAS): the model at each parameter's neighbouring value, or null.
  std::vector<ParameterNeighbour>* neighbours = nullptr;
  long sensitivity_residuals = 0;  ///< neighbours' residual evaluations

  /// The matrix and solver to attach, whichever form is in use.
  [[nodiscard]] SUNMatrix newton_matrix() const;
  [[nodiscard]] SUNLinearSolver newton_solver() const;
  /// The linear-solver counters of the form in use, with SolverCounters' meanings.
  void add_linear_counters(SolverCounters& counters) const;

  /// Copies y into (u, v) and returns the time at which to evaluate the model.
  double load(double t, N_Vector y);
  /// The switching functions at (t, y) into g (mode_count() entries), for root finding.
  void switching_functions(double t, N_Vector y, double* g);
  /// by_u, by_v = the system's tangent at (te, u, v) with the two sets of coefficients.
  void evaluate_tangents(double te, TangentCoefficients for_u, TangentCoefficients for_v);
};

/// The absolute tolerances on y = [u; v]: options.atol on the first half, options.atol_velocity
/// on the second (displacements and velocities differ in size and unit).
OwnedVector absolute_tolerances(const CallbackState& state, const IntegratorOptions& options);

/// The component of y = [u; v] with the largest weighted local error estimate, as
/// "<unknown_name> displacement" or "<unknown_name> velocity"; "" when no estimate is nonzero.
std::string worst_component(const SecondOrderSystem& system, N_Vector errors, N_Vector weights);

// ---------------------------------------------------------------------------------------------
// The steppers

/// Pieces common to the IDA and ARKStep steppers: the integrator memory, the state vector
/// y = [u; v], the message log, counters summed over restarts, and the SolverError for a
/// failed solve, naming the component with the largest weighted local error estimate.
class SundialsStepper : public Stepper {
 public:
  using MemoryFree = void (*)(void**);
  using CountGetter = int (*)(void*, long*);
  using TimeGetter = int (*)(void*, double*);
  using VectorGetter = int (*)(void*, N_Vector);
  struct NamedCount {
    CountGetter get;
    const char* name;
  };
  /// The module's getters behind SolverCounters and FailureSite.
  struct Getters {
    Module module, linear_solver_module;
    NamedCount steps, nonlinear_iterations, error_test_failures, solve_failures;
    TimeGetter current_time;
    VectorGetter local_errors, error_weights;
  };

  /// Hands the segment to the callbacks.
  void set_segment(const Segment& segment) override;
  /// The integrator's own counters (steps, nonlinear iterations, failures).
  [[nodiscard]] SolverCounters counters() const override;

 protected:
  /// create receives y, already holding [u0; v0], and returns the new integrator memory.
  SundialsStepper(CallbackState& state, const Vector& u0, const Vector& v0,
                  const std::function<void*(N_Vector y)>& create, MemoryFree free,
                  const Getters& getters);

  [[nodiscard]] void* memory() const { return memory_.get(); }
  [[nodiscard]] N_Vector y() const { return y_.get(); }
  [[nodiscard]] CallbackState& state() const { return state_; }
  /// For IDASetErrHandlerFn / ARKStepSetErrHandlerFn's user data.
  [[nodiscard]] MessageLog* log() { return &log_; }
  /// Throws unless flag ≥ 0, for calls into this stepper's module.
  int check(int flag, const char* call) const;
  /// The same for calls into the module's linear-solver interface (IDALS / ARKLS).
  int check_linear(int flag, const char* call) const;
  /// Throws the SolverError for a failed solve call, with time, component and detail.
  [[noreturn]] void throw_solve_failure(int flag, const char* call) const;
  /// Keeps the counts so far, before a reinitialisation that zeroes the module's counters.
  void bank_counters() { banked_ = counters(); }

 private:
  struct MemoryDeleter {
    MemoryFree free;
    void operator()(void* memory) const noexcept { free(&memory); }
  };
  [[nodiscard]] long read(const NamedCount& count) const;
  [[nodiscard]] FailureSite failure_site() const;

  CallbackState& state_;
  Getters getters_;
  OwnedVector y_, errors_, weights_;
  MessageLog log_;
  std::unique_ptr<void, MemoryDeleter> memory_;
  SolverCounters banked_;
};

/// Creates the IDA or ARKStep stepper over the callbacks' state.
using SundialsStepperFactory =
    std::function<std::unique_ptr<Stepper>(CallbackState& state, const InitialState& start)>;

/// segmented::integrate_in_segments with a SUNDIALS context and CallbackState for the run, and
/// the callbacks' and linear solver's counters added to the stepper's.
SolverCounters integrate_in_segments(SecondOrderSystem& system, const Vector& u0,
                                     const Vector& v0, const std::vector<double>& output_times,
                                     const Observer& observe, long max_steps, NewtonForm form,
                                     const SundialsStepperFactory& make_stepper,
                                     bool restart_at_breakpoints = true);

}  // namespace monovbi::sundials_support
