#pragma once
// Time integrators of a SecondOrderSystem, selectable by name.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/parameter_neighbour.hpp"
#include "core/second_order_system.hpp"

namespace monovbi {

/// Every knob of every integrator, with its default. Each integrator reads the ones it uses.
struct IntegratorOptions {
  std::string name = "newmark";       ///< newmark-staggered | newmark | generalized-alpha | ida | arkode
  double dt = 1e-4;                   ///< s, fixed step of the Newmark family (shortened to divide the output interval)
  double rtol = 1e-4;                 ///< relative tolerance of ida and arkode
  double atol = 1e-10;                ///< m or rad, absolute tolerance on displacements (ida, arkode)
  double atol_velocity = 1e-8;        ///< m/s or rad/s, absolute tolerance on velocities (ida, arkode)
  double coupling_tolerance = 1e-4;   ///< relative change ending the staggered iteration (paper: 0.01 %)
  int max_coupling_iterations = 100;  ///< staggered iterations per step before failing
  double beta = 0.25;                 ///< Newmark β (newmark)
  double gamma = 0.5;                 ///< Newmark γ (newmark)
  double rho_inf = 0.8;               ///< spectral radius at infinite frequency (generalized-alpha)
  std::string table = "ARKODE_ARK436L2SA_DIRK_6_3_4";  ///< Butcher table (arkode), or "trapezoid"
  double fixed_step = 0.0;            ///< s; > 0 makes arkode take fixed steps of this size
  long max_steps = 100000000;         ///< adaptive steps allowed over the whole run
  int max_order = 5;                  ///< highest BDF order IDA may use, 1–5
  std::string linear_solver = "schur";  ///< ida, arkode: Newton systems on n unknowns (schur) or 2n (full)
  /// ida, arkode at a breakpoint of the forcing: "restart" (discard the history, start again
  /// at order 1) or "continue" (stop there, keep the history; the error test takes the jump).
  std::string at_breakpoints = "continue";
  /// ida with forward sensitivities: IDAS' "staggered" corrector (the sensitivities solved
  /// after the state converges, with its Newton matrix) or "simultaneous" (state and
  /// sensitivities in one Newton iteration).
  std::string sensitivity_corrector = "staggered";
  /// ida with forward sensitivities: whether they take part in the error test (IDASetSensErrCon).
  bool sensitivity_error_control = true;
};

/// The absolute tolerances a scenario gets when it gives only rtol: atol = max(kAtolPerRtol·rtol,
/// kAtolFloor) m and atol_velocity = max(kAtolVelocityPerRtol·rtol, kAtolVelocityFloor) m/s, the
/// scaling of the work–precision studies; at the default rtol they are the defaults above.
inline constexpr double kAtolPerRtol = 1e-6, kAtolFloor = 1e-12;
inline constexpr double kAtolVelocityPerRtol = 1e-4, kAtolVelocityFloor = 1e-10;

/// The step the Newmark family takes between two output times `interval` apart when asked
/// for steps of at most max_dt: the interval split into ⌈interval/max_dt⌉ equal steps.
[[nodiscard]] double fixed_step_in_interval(double interval, double max_dt);

/// Work done by an integrator, reported in summary.json.
struct SolverCounters {
  long steps = 0;
  long residual_evaluations = 0;   ///< residual or right-hand-side evaluations
  long jacobian_evaluations = 0;
  long factorizations = 0;         ///< numeric LU factorizations
  long symbolic_analyses = 0;      ///< symbolic (re-)analyses of the pattern
  long linear_solves = 0;          ///< Newton-matrix solves (ida, arkode)
  long jacobian_reuses = 0;        ///< factorizations of a saved Jacobian for a new step size (arkode)
  long nonlinear_iterations = 0;   ///< Newton iterations, or coupling iterations (staggered)
  long failures = 0;               ///< error-test and convergence failures
  long mode_switches = 0;          ///< mode changes found (a unilateral tyre lifting off or landing)
  long sensitivity_residuals = 0;  ///< neighbours' residual evaluations for the sensitivities (ida)
  double wall_s = 0.0;             ///< solve-phase wall time
};

/// Receives the state at each requested output time; a holds accelerations from the
/// equations of motion at (t, u, v).
using Observer =
    std::function<void(double t, const Vector& u, const Vector& v, const Vector& a)>;

/// Receives, beside the state as an Observer does, the sensitivities ∂u/∂ε and ∂v/∂ε at the
/// output time, one per ParameterNeighbour in its order.
using SensitivityObserver =
    std::function<void(double t, const Vector& u, const Vector& v, const Vector& a,
                       const std::vector<Vector>& du, const std::vector<Vector>& dv)>;

/// A failure inside an integrator: when, where and why.
class SolverError : public std::runtime_error {
 public:
  SolverError(double at, std::string where, std::string why, const std::string& what)
      : std::runtime_error(what), time(at), component(std::move(where)), flag(std::move(why)) {}
  double time;
  std::string component;  ///< unknown_name() of the worst component, or "" when unknown
  std::string flag;       ///< e.g. "IDA_CONV_FAIL", "COUPLING_NOT_CONVERGED"
  /// "solver failure at t = T s in COMPONENT [FLAG]: message": the one line every front end
  /// (the command, a sweep's case, the Python module) reports it in.
  [[nodiscard]] std::string report() const;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Advances from (u0, v0) at output_times.front() and calls observe at every output
  /// time (strictly increasing, uniform or not), the first included.
  virtual SolverCounters integrate(SecondOrderSystem& system, const Vector& u0,
                                   const Vector& v0, const std::vector<double>& output_times,
                                   const Observer& observe) = 0;
  /// Whether integrate_with_sensitivities() is more than a refusal.
  [[nodiscard]] virtual bool has_sensitivities() const { return false; }
  /// integrate() and the forward sensitivities to each neighbour's parameter, integrated
  /// with the state under the same error control (core/parameter_neighbour.hpp). Modes
  /// switched on the system are switched on every neighbour too. Throws std::logic_error for
  /// an integrator without sensitivities.
  virtual SolverCounters integrate_with_sensitivities(SecondOrderSystem& system,
                                                      std::vector<ParameterNeighbour>& neighbours,
                                                      const Vector& u0, const Vector& v0,
                                                      const std::vector<double>& output_times,
                                                      const SensitivityObserver& observe);
};

/// The integrator called options.name; throws std::invalid_argument for an unknown name.
std::unique_ptr<Integrator> make_integrator(const IntegratorOptions& options);

/// Names accepted by make_integrator.
const std::vector<std::string>& integrator_names();

/// a = M⁻¹ (f − C v − K u) = −M⁻¹ r(t, u, v, 0): the accelerations every integrator reports.
void accelerations_from_equations_of_motion(const SecondOrderSystem& system, double t,
                                            const Vector& u, const Vector& v, Vector& a);

/// Which modes a sign test sets: where a switching function is exactly zero, `changed`
/// leaves the mode as it is (a step ending on the switch), `all` turns it on (the start of
/// a run: nothing is left over from an earlier run on the same system).
enum class ModeUpdate { changed, all };

/// Scratch space for mode updates, so that a step loop does not allocate.
struct ModeScratch {
  std::vector<double> values;
  std::vector<int> directions;
};

/// Sets the system's modes from the signs of its switching functions at (t, u, v): on where
/// positive, off where negative. Returns whether any mode changed.
bool modes_from_signs(SecondOrderSystem& system, double t, const Vector& u, const Vector& v,
                      ModeUpdate update, ModeScratch& scratch);
bool modes_from_signs(SecondOrderSystem& system, double t, const Vector& u, const Vector& v,
                      ModeUpdate update = ModeUpdate::changed);

}  // namespace monovbi
