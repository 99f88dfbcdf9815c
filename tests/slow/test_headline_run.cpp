// The main job as shipped (scenarios/jiaoxin.toml, its defaults): its four headline peaks
// pinned, so that a change of the physics or of the discrete model cannot pass unnoticed.
//
// The run is deterministic: a change that keeps the model and the scheme moves the peaks at
// round-off (≈ 1e-12 relative between compilers and machines); the defaults' own error
// against the tight-tolerance finite-element reference is at most 0.43 % on every acceleration (docs/validation.md). The
// tolerance, 1e-6 relative, lies between the two: far above round-off, far below the
// integrator's and the reduction's errors, so every change of the physics, the bridge model,
// the irregularity or the default settings fails here.
//
// Changing them on purpose: run `build/monovbi run scenarios/jiaoxin.toml --out out/main`,
// check the new peaks against the reference as docs/benchmarks.md does (they must stay
// within the defaults' documented error), and copy summary.json's `bridge.span2.mid` and the
// largest `vehicles.car{k}` az_max / ay_max here with the commit that changed them.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "model/vehicle/monorail.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

TEST(HeadlineRun, MainJobPeaksArePinned) {
  const RunResult run = testing::run_scenario("jiaoxin.toml", {});
  // Values of 2026-12-22: tyre loads along the curve's normal (commit cd5385c) and the
  // reduced bridge's default cutoff raised from 100 to 200 Hz (the commit after it); within
  // 0.43 % of the converged finite-element reference.
  const double mid_span_vva = 0.4052293411, mid_span_lva = 0.1584812629;  // m/s², span 2
  const double car_vva = 0.1897262042, car_lva = 0.02471237458;          // m/s², worst car
  constexpr double kTolerance = 1e-6;
  EXPECT_NEAR(run.history.max_abs("span2.mid.az") / mid_span_vva, 1.0, kTolerance);
  EXPECT_NEAR(run.history.max_abs("span2.mid.ay") / mid_span_lva, 1.0, kTolerance);
  double vva = 0.0, lva = 0.0;
  for (const char* car : {"car1", "car2", "car3", "car4"}) {
    vva = std::max(vva, run.history.max_abs(std::string(car) + ".az"));
    lva = std::max(lva, run.history.max_abs(std::string(car) + ".ay"));
  }
  EXPECT_NEAR(vva / car_vva, 1.0, kTolerance);
  EXPECT_NEAR(lva / car_lva, 1.0, kTolerance);
}

/// The train's mass (kg) as the model holds it: the vertical entries of the lumped mass of
/// every body and bogie.
double train_mass(const Simulation& simulation, int cars) {
  const Vector& m = simulation.system().mass_diagonal();
  const Index v = simulation.system().vehicle_begin();
  double total = 0.0;
  for (int c = 0; c < cars; ++c)
    total += m[v + monorail_body_dof(c, 1)] + m[v + monorail_bogie_dof(c, 0, 1)] + m[v + monorail_bogie_dof(c, 1, 1)];
  return total;
}

/// Σ of the running tyres' radial forces (N) of one tyres row.
double running_sum(const History& tyres, const std::vector<double>& row) {
  double sum = 0.0;
  for (std::size_t j = 1; j < tyres.columns.size(); ++j)
    if (const std::string& c = tyres.columns[j]; c.find(".running.") != std::string::npos && !c.ends_with(".lateral") &&
                                                 !c.ends_with(".longitudinal"))
      sum += row[j];
  return sum;
}

// Beside the pinned peaks, what the main job must satisfy whatever its numbers:
// - its mass is the preset's: per car the empty mass (head 26.3 t, middle 25.9 t, bogies
//   included) plus 9 persons/m² × 50 kg on 70 % of the floor (15.5 or 14.6 m × 2.98 m);
// - at rest (the crawl), the running tyres, whose forces act along the canted section's
//   normal, carry the weight's normal component M g cos θ₀, θ₀ = atan(0.12) (the guide and
//   stabilising tyres act in the section's plane and carry M g sin θ₀): equilibrium. The
//   linear model's contact directions are the undeformed track's, so the girder's small
//   tilt under the load does not enter: it holds to the static solve's round-off
//   (measured 7e-16), checked at 1e-9;
// - running at 50 km/h, the time-mean of the same sum is M (g cos θ₀ + v²/R sin θ₀): the
//   centrifugal force's normal component added, the inertia of the bodies' vertical motion
//   averaging to Δv/T ≈ 0 over the run. The masses' radii differ from the track's R = 150 m
//   by their height × sin θ₀ (≤ 0.25 m, 0.2 % of the 10 % centrifugal share), and the
//   start's transient (the run starts from rest's equilibrium) averages out over the run:
//   1e-3 (measured 5.7e-5).
TEST(HeadlineRun, MainJobHoldsTheTrainsWeight) {
  const Simulation simulation(load_scenario(testing::scenario_path("jiaoxin.toml"), {}));
  constexpr double g = 9.81, e = 0.12, radius = 150.0, speed = 50.0 / 3.6;
  const double cos0 = 1.0 / std::sqrt(1.0 + e * e), sin0 = e * cos0;
  const auto car = [](double empty, double length) { return empty + 9.0 * 50.0 * 0.7 * length * 2.98; };
  const double mass = 2 * car(26300.0, 15.5) + 2 * car(25900.0, 14.6);
  EXPECT_NEAR(train_mass(simulation, 4) / mass, 1.0, 1e-12);  // the same sum of the same numbers

  const RunResult crawl = simulation.crawl();
  ASSERT_GT(crawl.tyres.rows.size(), 100u);
  double worst = 0.0;
  for (const auto& row : crawl.tyres.rows)
    worst = std::max(worst, std::abs(running_sum(crawl.tyres, row) / (mass * g * cos0) - 1.0));
  EXPECT_LT(worst, 1e-9) << "at rest: the running tyres carry M g cos θ₀";

  const RunResult run = simulation.run();
  double mean = 0.0;
  for (const auto& row : run.tyres.rows) mean += running_sum(run.tyres, row);
  mean /= static_cast<double>(run.tyres.rows.size());
  EXPECT_NEAR(mean / (mass * (g * cos0 + speed * speed / radius * sin0)), 1.0, 1e-3)
      << "at speed: the weight's and the centrifugal force's normal components";
}

}  // namespace
}  // namespace monovbi
