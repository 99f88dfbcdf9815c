#pragma once
// From a scenario to results: builds the model, runs the chosen integrator, and samples
// the output contract's probes at uniform times.

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "app/run/bridge_forces.hpp"
#include "app/scenario/model_from_scenario.hpp"
#include "app/scenario/scenario.hpp"
#include "model/coupled_system.hpp"
#include "model/vehicle/monorail.hpp"
#include "solvers/integrator.hpp"

namespace monovbi {

/// Sampled time histories, one column per probe; columns[0] is "t" (s).
struct History {
  std::vector<std::string> columns;
  std::vector<std::string> units;  ///< each column's SI unit (si_units.hpp), for summary.json's column_units
  std::vector<std::vector<double>> rows;

  [[nodiscard]] std::size_t column(const std::string& name) const;
  /// Largest |value| of a column.
  [[nodiscard]] double max_abs(const std::string& name) const;
};

/// The largest |value| over the run of a quantity read at every output time but written to
/// no file, with its sign and time.
struct Peak {
  std::string name;
  std::string unit;   ///< SI (si_units.hpp)
  double value = 0.0; ///< the reading of largest |value|
  double time = 0.0;  ///< s, when it was read (the first time, on a tie)
};

struct RunResult {
  History history;
  /// Contact (tyre) forces, N, compression positive: columns "t" and one per named contact;
  /// empty for the validation vehicles.
  History tyres;
  /// Monorail: per bogie, its secondary suspension's lateral travel and relative roll
  /// ("car1.bogie1.lateral_travel", ".roll_travel"); empty for the validation vehicles.
  std::vector<Peak> suspension_travel;
  SolverCounters counters;
  std::string solver_name;
  /// run --sensitivities: t, then ∂(column)/∂p per parameter and column (sensitivities.csv;
  /// empty: none asked for).
  History sensitivities;
};

class Simulation {
 public:
  explicit Simulation(const Scenario& scenario) : Simulation(scenario, nullptr) {}
  /// The model of `scenario`, a neighbour of `reference`'s (one parameter changed a little):
  /// a reduced bridge keeps the reference's coordinates' signs (ReducedBridge's neighbour
  /// constructor), so that the two models' states can be differenced. Throws ScenarioError
  /// when the two models' unknowns differ.
  Simulation(const Scenario& scenario, const Simulation& reference) : Simulation(scenario, &reference) {}

  [[nodiscard]] const CoupledSystem& system() const { return *system_; }
  /// The track irregularity the contacts read (null: smooth).
  [[nodiscard]] const TrackIrregularity* irregularity() const { return irregularity_.get(); }
  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  /// Spans 1 … this count have history columns: all of them when the model holds the whole
  /// bridge; else those the run reaches (SpanWindow), not the buffer of spans beyond them.
  [[nodiscard]] int reported_spans() const { return reported_spans_; }
  /// s: the output duration (default: until the last contact leaves the last span).
  [[nodiscard]] double duration() const;
  /// Uniform times 0, 1/rate, … up to the duration (its end included).
  [[nodiscard]] std::vector<double> output_times() const;

  /// The static equilibrium at t = 0 the run starts from (at rest).
  [[nodiscard]] Vector initial_state() const;
  /// The static equilibrium with the train where it is at time t (at rest there).
  [[nodiscard]] Vector static_state(double t) const;
  /// history.csv's columns: t, the probes, the tyre-force sums, the bridge forces.
  [[nodiscard]] std::vector<std::string> history_columns() const;
  /// Their SI units, one per column: each read where its column is defined.
  [[nodiscard]] std::vector<std::string> history_units() const;
  /// The bearings' and pier bases' forces; null unless output.bridge_forces.
  [[nodiscard]] const BridgeForces* bridge_forces() const { return bridge_forces_.get(); }

  /// The history's columns after t, and their values in one state (u, v, a): what run()
  /// writes at each output time, without the tyre-force sums, and with a reduced bridge's
  /// displacements read from its coordinates B q, where run() reads them from the
  /// mode-acceleration state (output.recovery).
  [[nodiscard]] std::vector<std::string> probe_columns() const;
  [[nodiscard]] std::vector<double> read_probes(const Vector& u, const Vector& v, const Vector& a) const;

  /// Runs the scenario's integrator; throws SolverError when it fails. `also`, when set,
  /// sees every output state after its history row is taken (progress, pictures); the
  /// results do not depend on it.
  [[nodiscard]] RunResult run(const Observer& also = {}) const { return run(scenario_.solver, also); }
  /// The same model with other integrator settings (the error estimate's reruns).
  [[nodiscard]] RunResult run(const IntegratorOptions& solver, const Observer& also = {}) const;
  /// run() with forward sensitivities (docs/theory.md, "Sensitivities"): neighbours[i] is this
  /// scenario with one parameter p changed to p(1 + step). derivatives[i] receives, per output
  /// time, ∂(history column)/∂ε with p = p₀(1 + ε) (its column's unit), "t" first as it is.
  /// Throws std::invalid_argument when the scenario's integrator has no sensitivities.
  [[nodiscard]] RunResult run_with_sensitivities(const std::vector<const Simulation*>& neighbours, double step,
                                                 std::vector<History>& derivatives) const;
  /// The quasi-static reference at the run's output times: the train crawling (every speed
  /// term zero) through the same stations, each row the static equilibrium there, with
  /// zero velocities and accelerations. Its solver is "quasi-static"; `also` sees each
  /// state at the run's time, as in run().
  [[nodiscard]] RunResult crawl(const Observer& also = {}) const;

  /// A bridge reading (a row of Bridge::interpolate or Bridge::support_reading) as weights
  /// over the system's unknowns: the row itself on the finite-element bridge, its recovery
  /// from the coordinates on a reduced one. For pictures of the deformed structure.
  [[nodiscard]] std::vector<std::pair<Index, double>> bridge_reading(const AxisInterpolation& row) const;

 private:
  /// Both constructors: reference, when set, the model whose reduced basis to align with.
  Simulation(const Scenario& scenario, const Simulation* reference);
  /// One history column: a displacement or acceleration of the bridge axis at a station,
  /// of one unknown (a vehicle body's motion), or of nothing (a body without that motion).
  struct Probe {
    std::string column;
    /// rotation: an angle of the displacement state (a body's roll or pitch).
    enum class Quantity { displacement, rotation, velocity, acceleration } quantity;
    /// recovered: a finite-element row on the recovered bridge's displacement (mode
    /// acceleration on a reduced bridge), read by record(); read() gives the kept modes' B q.
    enum class Source { bridge_axis, unknown, combination, recovered, none } source;
    AxisInterpolation axis{};
    Index unknown = -1;
    std::vector<std::pair<Index, double>> weights{};  // combination (and recovered: B q), system indices
    [[nodiscard]] double read(const Vector& u, const Vector& v, const Vector& a) const;
    /// The reading in a row: a recovered probe from `bridge`, the others as read().
    [[nodiscard]] double read(const Vector& u, const Vector& v, const Vector& a, const RecoveredBridge* bridge) const;
    [[nodiscard]] std::string_view unit() const;  ///< SI, of the quantity
  };
  /// history.csv's columns with their units, in order: the one list both are read from.
  [[nodiscard]] std::vector<std::pair<std::string, std::string_view>> history_layout() const;
  void add_probes();
  void add_travel_probes();
  void add_force_sums();
  [[nodiscard]] RunResult start_result(std::string solver_name) const;
  /// An interval of the run in which the train stands (below the tyres' fade speed), s.
  struct StandingInterval {
    double begin, end, slowest;
  };
  [[nodiscard]] static std::vector<StandingInterval> standing_intervals(const MotionLaw& motion, double end);
  /// Where the patches stick in each interval, from the static states of `rolling`, the same
  /// train without carcass springs, at its slowest time.
  [[nodiscard]] static std::vector<CoupledSystem::StandingReference> standing_references(
      CoupledSystem rolling, const std::vector<StandingInterval>& intervals);
  /// The static equilibrium at t = 0 of `system`, whose contact modes it leaves set for a run.
  [[nodiscard]] static Vector initial_state(CoupledSystem& system);
  /// One history row (and tyres row) of `system` (this one's, or the crawl's) at time t.
  void record(const CoupledSystem& system, double t, const Vector& u, const Vector& v, const Vector& a,
              RunResult& result) const;
  /// A probe reading the bridge axis through a finite-element row (recovered from the
  /// coordinates when the bridge is reduced).
  [[nodiscard]] Probe axis_probe(std::string column, Probe::Quantity quantity, const AxisInterpolation& row) const;

  Scenario scenario_;
  std::shared_ptr<const Bridge> bridge_;
  std::shared_ptr<const ReducedBridge> reduced_;  // null: the full model
  std::shared_ptr<const TrackIrregularity> irregularity_;
  /// The model as built, never changed: each run, static solve and crawl works on a copy (or
  /// a system of its own), so that a const Simulation may be shared between threads.
  std::unique_ptr<const CoupledSystem> system_;
  std::vector<Probe> probes_;
  /// RunResult::suspension_travel's readings, in its order.
  std::vector<Probe> travel_probes_;
  /// A history column summing tyre forces: (interaction force index, sign) terms.
  struct ForceSum {
    std::string column;
    std::vector<std::pair<std::size_t, double>> terms;
  };
  std::vector<ForceSum> force_sums_;
  /// output.suspension: the history's columns of CoupledSystem::suspension_forces, after the
  /// travel probes' (empty: none).
  std::vector<std::string> suspension_columns_;
  void add_suspension_columns();
  /// The bridge's state for its forces and sensor displacements (null on a rigid track).
  std::shared_ptr<const ForceRecovery> recovery_;
  bool recovered_probes_ = false;  // a probe reads the recovered displacement
  std::unique_ptr<const BridgeForces> bridge_forces_;
  int reported_spans_ = 0;
};

/// The direction of a girder sensor at station s, at the centroid (its offset added by the
/// caller), in the section frame: the global vertical and the level lateral through the
/// element's frame, the section's own axes as they are.
SectionPoint sensor_reading(const Bridge& bridge, double s, SensorDirection direction);

}  // namespace monovbi
