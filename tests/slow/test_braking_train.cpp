// The braking train on the Jiao-Xin viaduct (scenarios/jiaoxin-braking.toml: 4 cars from
// 50 km/h at -1.2 m/s², reached and left at a jerk of 1 m/s³, to a stop on span 2, 16 s,
// bridge forces on) with every integrator, against the source paper's scheme,
// newmark-staggered (docs/validation.md, "A braking train").
//
// The criterion is 1 %: the five integrators solve the same discrete model (the same
// reduced bridge, vehicles and contacts), so their peaks may differ only by their own time
// discretisation errors, and 1 % is the accuracy at which the scenario's solver settings
// were chosen (docs/benchmarks.md). Compared: the four peak accelerations (span 2 mid-span
// vertical and lateral, car-body vertical and lateral, worst of the four cars at their
// centres of gravity) and the largest longitudinal bearing reaction |fx|, all sampled at
// the scenario's 1 kHz output.
//
// Every integrator runs at the scenario's settings but generalized-α, at Δt = 0.5 ms: its
// numerical damping (ρ∞ = 0.8) at 1 ms takes 1.9 % off span 2's VVA, a small peak (0.12
// m/s², at 5.4 m/s) whose content is mostly the reduced bridge's stiff correction shapes;
// at 0.5 ms it is 0.4 % above newmark-staggered, as IDA and ARKODE are (measured 2026-12-17,
// docs/validation.md). With an infinite jerk (the brake on and off at once) the load jumps at
// the stop and the sampled VVA just after it is method-dependent: docs/validation.md.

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

struct Peaks {
  double span_vva, span_lva, car_vva, car_lva, bearing_fx;
};

double column_peak(const History& h, const std::string& column) { return max_abs(column_until(h, column, 1e9)); }

Peaks peaks_of(const History& h) {
  Peaks p{column_peak(h, "span2.mid.az"), column_peak(h, "span2.mid.ay"), 0.0, 0.0, 0.0};
  for (int k = 1; k <= 4; ++k) {
    p.car_vva = std::max(p.car_vva, column_peak(h, "car" + std::to_string(k) + ".az"));
    p.car_lva = std::max(p.car_lva, column_peak(h, "car" + std::to_string(k) + ".ay"));
  }
  for (int span = 1; span <= 3; ++span)
    for (const char* end : {"bearing_start", "bearing_end"})
      p.bearing_fx = std::max(p.bearing_fx, column_peak(h, "span" + std::to_string(span) + "." + end + ".fx"));
  return p;
}

// Each integrator runs once for the whole test program.
const Peaks& braking_peaks(const std::string& integrator) {
  static std::map<std::string, Peaks> cache;
  auto found = cache.find(integrator);
  if (found != cache.end()) return found->second;
  std::vector<std::string> sets{"solver.name=\"" + integrator + "\""};
  if (integrator == "generalized-alpha") sets.push_back("solver.dt=5e-4");
  return cache.emplace(integrator, peaks_of(run_scenario("jiaoxin-braking.toml", sets).history)).first->second;
}

// One test, so that the five runs share the cache (ctest runs each test in its own process).
TEST(BrakingTrain, EveryIntegratorAgreesWithTheStaggeredSchemeWithinOnePercent) {
  const Peaks& reference = braking_peaks("newmark-staggered");
  for (const char* integrator : {"newmark", "generalized-alpha", "ida", "arkode"}) {
    SCOPED_TRACE(integrator);
    const Peaks& p = braking_peaks(integrator);
    EXPECT_NEAR(p.span_vva / reference.span_vva, 1.0, 0.01) << "span 2 mid-span VVA " << p.span_vva << " m/s²";
    EXPECT_NEAR(p.span_lva / reference.span_lva, 1.0, 0.01) << "span 2 mid-span LVA " << p.span_lva << " m/s²";
    EXPECT_NEAR(p.car_vva / reference.car_vva, 1.0, 0.01) << "car-body VVA " << p.car_vva << " m/s²";
    EXPECT_NEAR(p.car_lva / reference.car_lva, 1.0, 0.01) << "car-body LVA " << p.car_lva << " m/s²";
    EXPECT_NEAR(p.bearing_fx / reference.bearing_fx, 1.0, 0.01) << "bearing |fx| " << p.bearing_fx << " N";
  }
}

}  // namespace
}  // namespace monovbi
