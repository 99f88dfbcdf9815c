// The car within its limits on the Jiao-Xin viaduct with every integrator (docs/vehicle.md,
// "Limits of the suspension"): the main job's car with the estimated anti-roll bar at the
// default curve's highest studied speed (65 km/h, cant deficiency: the bodies within their
// stops' clearance), on R = 50 m at 30 km/h (the highest speed at which no tyre pulls there),
// and on R = 50 m at 45 km/h, where a_u ≈ 1.9 m/s² puts every body on its
// lateral bump stops (beyond what the tyres allow there, 30 km/h, where the bilateral
// stabilising tyres start to pull: a numerical check of the stops, not a design case).
//
// The criterion is 1 %, as in tests/slow/test_braking_train.cpp: the five integrators solve
// the same discrete model, so their peaks differ only by their time discretisation, and the
// stops' C¹ law must not make any of them step over it. Compared: span 2's mid-span VVA and
// LVA, the worst car body's VVA and LVA, the largest stop force and the largest travel.
// Generalized-α runs at Δt = 0.5 ms, as in the braking check.

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

using testing::column_until;
using testing::max_abs;
using testing::run_scenario;

struct LimitPeaks {
  double span_vva = 0, span_lva = 0, car_vva = 0, car_lva = 0, stop_force = 0, travel = 0;
};

double limit_column_peak(const History& h, const std::string& column) { return max_abs(column_until(h, column, 1e9)); }

LimitPeaks limit_peaks_of(const History& h) {
  LimitPeaks p{limit_column_peak(h, "span2.mid.az"), limit_column_peak(h, "span2.mid.ay")};
  for (int k = 1; k <= 4; ++k) {
    p.car_vva = std::max(p.car_vva, limit_column_peak(h, "car" + std::to_string(k) + ".az"));
    p.car_lva = std::max(p.car_lva, limit_column_peak(h, "car" + std::to_string(k) + ".ay"));
    for (int j = 1; j <= 2; ++j) {
      const std::string bogie = "car" + std::to_string(k) + ".bogie" + std::to_string(j);
      p.stop_force = std::max(p.stop_force, limit_column_peak(h, bogie + ".lateral_stop_fy"));
      p.travel = std::max(p.travel, limit_column_peak(h, bogie + ".lateral_travel"));
    }
  }
  return p;
}

const LimitPeaks& limit_run_peaks(const std::vector<std::string>& case_sets, const std::string& integrator) {
  static std::map<std::string, LimitPeaks> cache;
  std::string key = integrator;
  for (const std::string& s : case_sets) key += " " + s;
  if (auto found = cache.find(key); found != cache.end()) return found->second;
  std::vector<std::string> sets = case_sets;
  sets.insert(sets.end(), {"vehicle.parameters.anti_roll_stiffness=1.5e6", "output.suspension=true",
                           "solver.name=\"" + integrator + "\""});
  if (integrator == "generalized-alpha") sets.push_back("solver.dt=5e-4");
  return cache.emplace(key, limit_peaks_of(run_scenario("jiaoxin.toml", sets).history)).first->second;
}

void expect_every_integrator_agrees(const std::vector<std::string>& case_sets, bool on_the_stops) {
  const LimitPeaks& reference = limit_run_peaks(case_sets, "newmark-staggered");
  EXPECT_EQ(reference.stop_force > 0.0, on_the_stops) << "stop force " << reference.stop_force << " N";
  for (const char* integrator : {"newmark", "generalized-alpha", "ida", "arkode"}) {
    SCOPED_TRACE(integrator);
    const LimitPeaks& p = limit_run_peaks(case_sets, integrator);
    EXPECT_NEAR(p.span_vva / reference.span_vva, 1.0, 0.01) << "span 2 mid-span VVA " << p.span_vva << " m/s²";
    EXPECT_NEAR(p.span_lva / reference.span_lva, 1.0, 0.01) << "span 2 mid-span LVA " << p.span_lva << " m/s²";
    EXPECT_NEAR(p.car_vva / reference.car_vva, 1.0, 0.01) << "car-body VVA " << p.car_vva << " m/s²";
    EXPECT_NEAR(p.car_lva / reference.car_lva, 1.0, 0.01) << "car-body LVA " << p.car_lva << " m/s²";
    EXPECT_NEAR(p.travel / reference.travel, 1.0, 0.01) << "lateral travel " << p.travel << " m";
    if (on_the_stops) EXPECT_NEAR(p.stop_force / reference.stop_force, 1.0, 0.01) << "stop force " << p.stop_force << " N";
  }
}

TEST(CarLimitsRuns, AtCantDeficiencyEveryIntegratorAgreesWithinOnePercent) {
  expect_every_integrator_agrees({"vehicle.speed_kmh=65"}, /*on_the_stops=*/false);
}

TEST(CarLimitsRuns, OnTheTightestCurveAtItsTyresLimitEveryIntegratorAgreesWithinOnePercent) {
  expect_every_integrator_agrees({"alignment.radius=50", "vehicle.speed_kmh=30"}, /*on_the_stops=*/false);
}

TEST(CarLimitsRuns, OnTheBumpStopsEveryIntegratorAgreesWithinOnePercent) {
  expect_every_integrator_agrees({"alignment.radius=50", "vehicle.speed_kmh=45"}, /*on_the_stops=*/true);
}

}  // namespace
}  // namespace monovbi
