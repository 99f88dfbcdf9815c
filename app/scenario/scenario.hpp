#pragma once
// Scenario files (TOML): reading, overriding (--set) and validating. Every key is
// documented in docs/scenario.md with its unit and default.

#include <filesystem>
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "model/bridge/bridge.hpp"
#include "model/vehicle/monorail.hpp"
#include "model/vehicle/motion_law.hpp"
#include "model/bridge/reduced_bridge.hpp"
#include "solvers/integrator.hpp"

namespace monovbi {

/// Bad input: says which file, which key and which value, in one line.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  /// An error about the value of an overridden key (--set, a sweep's case): that key.
  ScenarioError(const std::string& what, std::string overridden_key)
      : std::runtime_error(what), overridden_key_(std::move(overridden_key)) {}
  [[nodiscard]] const std::string& overridden_key() const { return overridden_key_; }

 private:
  std::string overridden_key_;
};

enum class VehicleType { moving_force, sprung_mass, monorail };

/// Highest speed the monorail model accepts, m/s (100 km/h): the source line's design
/// maximum is 75 km/h and the linearised tyre model was built for 10–65 km/h.
inline constexpr double kMonorailSpeedLimit = 100.0 / 3.6;

struct VehicleSpec {
  VehicleType type = VehicleType::sprung_mass;
  // monorail
  std::string preset = "chongqing-jiaoxin";
  int cars = 4;                     ///< head, middle…, head
  double passenger_density = 9.0;   ///< persons/m²
  double passenger_mass = 50.0;     ///< kg per person
  std::vector<std::pair<std::string, double>> parameters;  ///< [vehicle.parameters] overrides, all cars
  bool unilateral_tyres = false;    ///< tyres cannot pull: they lift off (docs/theory.md §4.2)
  /// [vehicle.couplers] and [vehicle.motion] failed_brakes (0-based cars here, 1-based in the file)
  TrainCoupling coupling{};
  bool coriolis = false;            ///< the curvilinear frame's Coriolis terms (docs/theory.md §6)
  double speed = 0.0;      ///< m/s, at t = 0
  /// How the train moves: vehicle.speed's constant speed, or [vehicle.motion]'s law.
  MotionLaw motion = MotionLaw::constant(0.0);
  bool motion_given = false;  ///< [vehicle.motion] is in the scenario
  std::string motion_key;     ///< the key that sets its speed change (acceleration or table)
  double mass = 0.0;       ///< kg (sprung_mass)
  double stiffness = 0.0;  ///< N/m (sprung_mass)
  double damping = 0.0;    ///< N·s/m (sprung_mass)
  double force = 0.0;      ///< N, downward (moving_force)
};

/// The direction a girder sensor reads (docs/output.md): the level lateral or the global
/// vertical, or the section's own lateral, normal (both canted with the track) and tangent.
enum class SensorDirection { lateral, vertical, section_lateral, section_normal, tangent };

/// An [[output.points]] entry: a point of the girder's cross-section at a station.
struct ObservationPoint {
  std::string name;
  int span = 1;      ///< 1-based
  double at = 0.5;   ///< fraction of the span from its start, [0, 1]
  double y = 0.0, z = 0.0;  ///< m, from the centroid in the section frame (canted with the track)
  /// Set: the point also reports its displacement, velocity and acceleration along it.
  std::optional<SensorDirection> direction;
};

/// An [[output.support_points]] entry: a point of a pier or its cap beam.
struct SupportObservationPoint {
  std::string name;
  int pier = 1;  ///< the support line, 1 = between spans 1 and 2
  SupportLocation location = SupportLocation::pier_top;
  double x = 0.0, y = 0.0, z = 0.0;  ///< m, from the node in the pier's level frame
  /// Set (lateral, vertical or tangent): also the reading along it.
  std::optional<SensorDirection> direction;
};

/// An [[output.car_points]] entry: a point of a monorail car's body (a floor position, a seat).
struct CarObservationPoint {
  std::string name;
  int car = 1;  ///< 1-based
  double x = 0.0;  ///< m, forward of the body's centre of gravity
  double y = 0.0;  ///< m, toward +y (the outside of a right-hand curve)
  double z = 0.0;  ///< m, above the running surface
};

/// The section-force components, in the order of SectionForces' force then moment.
inline constexpr std::array<std::string_view, 6> kSectionComponentNames{"N", "Vy", "Vz", "T", "My", "Mz"};

/// An [[output.sections]] entry: the stress resultants of a girder section (docs/output.md).
struct SectionObservation {
  std::string name;
  int span = 1;     ///< 1-based
  double at = 0.5;  ///< fraction of the span from its start, [0, 1]
  /// Which of N, Vy, Vz, T, My, Mz (kSectionComponents' order) it reports: all unless given.
  std::array<bool, 6> components{true, true, true, true, true, true};
};

/// What output.history writes: history.csv, or only the peaks in summary.json.
enum class HistoryFile { csv, peaks };
/// How the tables (the history, the tyre forces) are written (output.format): one CSV file
/// each, or all in one HDF5 file, results.h5 (docs/output.md).
enum class OutputFormat { csv, hdf5 };

struct OutputSpec {
  std::vector<ObservationPoint> points;
  std::vector<SupportObservationPoint> support_points;
  std::vector<CarObservationPoint> car_points;
  double rate = 1000.0;             ///< Hz, uniform output sampling
  std::optional<double> duration;   ///< s; unset: until the vehicle leaves the last span
  std::vector<SectionObservation> sections;
  /// The bearings' reactions and the pier bases' forces and moments as history columns.
  bool bridge_forces = false;
  /// A monorail's suspension as history columns (output.suspension): each bogie's secondary
  /// travel and lateral stop force, each coupler's forces. Unset: on with couplers.
  std::optional<bool> suspension;
  /// tyres.csv (output.tyres); summary.json keeps the tyres' extremes either way.
  bool tyres = true;
  HistoryFile history = HistoryFile::csv;
  OutputFormat format = OutputFormat::csv;
  /// How a reduced bridge's forces and sensor displacements are read (output.recovery):
  /// mode acceleration, exact in statics, or the kept modes' displacements, for comparison.
  ForceRecoveryMethod recovery = ForceRecoveryMethod::mode_acceleration;
};

/// [irregularity]: the surfaces' profiles (docs/irregularity.md).
struct IrregularitySpec {
  std::string vertical = "none", lateral = "none";
  std::optional<std::string> stabilising;   ///< unset: the guide faces' lateral profile
  std::uint64_t seed = 1;
  double wavelength_min = 1.0, wavelength_max = 50.0;  ///< m
  int components = 2000;
  std::optional<std::filesystem::path> measured;  ///< CSV x, vertical, lateral (m): replaces sampling
  /// Factors on the profiles' amplitudes (the PSDs times their squares), sampled or measured,
  /// the lateral one on the guide and stabilising faces alike; the joints are not scaled.
  double vertical_scale = 1.0, lateral_scale = 1.0;
  std::optional<std::filesystem::path> vertical_table, lateral_table;  ///< CSV (Ω, S) for "table"
  std::optional<std::array<double, 3>> vertical_rational, lateral_rational;  ///< α, β, n for "rational"
  /// [irregularity.joints]: the steps and kinks at the joints between spans, one value per
  /// joint (a single value in the file applies to every joint); unset: none.
  struct Joints {
    std::vector<double> vertical_step, lateral_step, kink;  ///< m, m, rad
    double length = 0.3;                                    ///< m, the blend (contact length) [E]
  };
  std::optional<Joints> joints;
  /// No random or measured profile (joints aside).
  [[nodiscard]] bool smooth() const { return !measured && vertical == "none" && lateral == "none" &&
                                             stabilising.value_or("none") == "none"; }
};

/// The spans a run models (docs/scenario.md): every span, or those the train's head
/// reaches by the end of the run and the spans of the output points, plus `beyond_reach`
/// spans after them, so that spans the train never reaches cost nothing.
struct SpanWindow {
  bool all = false;      ///< "all" (true) or "reached" (false)
  int beyond_reach = 6;  ///< spans kept after the last one reached
};

/// What a scenario gets for the solver and bridge settings it leaves out, by vehicle type:
/// the settings the studies chose (docs/scenario.md, "Built-in defaults"), so that a file
/// without `[solver]` or `bridge.reduction` runs as the shipped scenarios do.
struct BuiltInDefaults {
  std::string solver;    ///< solver.name
  double dt;             ///< s, solver.dt (the Newmark family)
  bool reduced_bridge;   ///< bridge.reduction = "modal" (with ReductionSpec's cutoff) rather than "none"
};
[[nodiscard]] BuiltInDefaults built_in_defaults(VehicleType type);

struct Scenario {
  std::filesystem::path file;
  std::string name;
  BridgeSpec bridge;
  bool rigid_bridge = false;  ///< bridge.rigid: tyres on a rigid track (vehicle-only studies)
  /// bridge.reduction = "modal": the bridge in modal coordinates with static correction
  /// (unset: "none", the finite-element model). Not given, it follows built_in_defaults.
  std::optional<ReductionSpec> reduction;
  /// bridge.spans_modelled, bridge.spans_beyond_reach: which spans the run's model holds.
  SpanWindow spans_modelled;
  VehicleSpec vehicle;
  IntegratorOptions solver;
  /// solver.error_estimate: runs in all of the error estimate (2 or 3), 0 for none
  /// (app/validate/error_estimate.hpp).
  int error_estimate_runs = 0;
  OutputSpec output;
  IrregularitySpec irregularity;
};

/// "section.key=value" from the command line; VALUE is read as a TOML value when it parses
/// as one (number, boolean, array, quoted string), else as a plain string.
struct Override {
  std::string key;
  std::string value;
};
Override parse_override(const std::string& assignment);

/// What a scenario may ask for before anything runs (docs/reliability.md): beyond these the
/// run would exhaust an ordinary machine, and is refused with an estimate of its memory.
inline constexpr double kMaxBridgeUnknowns = 1e6;        ///< bridge unknowns (≈ 2 kB each)
inline constexpr double kBytesPerBridgeUnknown = 2048;   ///< measured: matrices, factorisation, states
inline constexpr double kMaxOutputRows = 1e7;            ///< history rows, unless forced (run --force)
inline constexpr double kMaxIrregularityTerms = 1e10;    ///< profiles × grid stations × components
inline constexpr double kMaxIrregularityBytes = 4.0 * (1 << 30);  ///< the profiles' interpolation grids

/// Reads, overrides and validates; throws ScenarioError naming file, key and value.
/// `allow_large_output` lifts the limit on history rows (run --force).
Scenario load_scenario(const std::filesystem::path& file, const std::vector<Override>& overrides = {},
                       bool allow_large_output = false);

}  // namespace monovbi
