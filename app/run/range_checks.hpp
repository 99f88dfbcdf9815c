#pragma once
// Where a run leaves the range in which the model, or the studies that chose its defaults,
// hold: tyres in tension or lifted off, the secondary suspension beyond its stops, a speed
// outside the studied ones. Read from the run's results after it; the model is not asked.
// Each kind is reported once per run: summary.json's `warnings` and one line on stderr
// (docs/output.md, "Warnings").

#include <ostream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "app/run/simulation.hpp"

namespace monovbi {

/// The limits the checks compare with, each with its source (docs/output.md, "Warnings";
/// docs/provenance.md tags the estimates).
struct RangeLimits {
  /// N: a tyre's radial force below this pulls the beam. The contact is a spring–damper in
  /// compression (docs/theory.md §4.2): with bilateral tyres a negative force is outside
  /// the model's range; with unilateral tyres the tyre lifts off instead.
  static constexpr double radial_force_N = 0.0;
  /// m, estimated: the body's lateral travel over a bogie at the air springs before the
  /// lateral stops take it, the upper end of the 20–40 mm free play of air-spring bogies
  /// (rail-vehicle practice; the preset's bogie is not published). The model has no stops.
  static constexpr double lateral_travel_m = 0.040;
  /// rad, estimated: the body's roll over a bogie at which an air spring has gone through an
  /// estimated 40 mm of stroke to its emergency rubber, at the preset's half-spacing
  /// b₃ = 0.9 m (0.040 / 0.9 = 0.044, rounded up).
  static constexpr double roll_travel_rad = 0.045;
  /// m/s: the speeds of the studies that chose the defaults (the reduced bridge's cutoff
  /// over 10–65 km/h, the speed sweeps of docs/validation.md; the source paper's measured
  /// range): a monorail run whose top speed is outside them is outside what was checked.
  static constexpr double studied_speed_min_m_per_s = 10.0 / 3.6;
  static constexpr double studied_speed_max_m_per_s = 65.0 / 3.6;
};

/// summary.json's `warnings`: one object per kind of limit the run left — its `kind`, a
/// one-line `message` and the numbers (SI, the unit in each key's name); an empty array when
/// the run stayed within them all.
nlohmann::ordered_json range_warnings(const Simulation& simulation, const RunResult& result);

/// Each warning as one line "PREFIXwarning: MESSAGE" (prefix: a sweep's "case 0003: ").
void print_warnings(std::ostream& out, const nlohmann::ordered_json& warnings, std::string_view prefix = {});

}  // namespace monovbi
