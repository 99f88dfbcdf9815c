// The default monorail run (scenarios/jiaoxin.toml: 4 cars at 50 km/h on the curved
// viaduct on piers, irregularity-2) against the same run on a smooth track: the
// irregularity raises the peak accelerations of the beam and the car bodies (a sanity
// check, not a tuned number), and the dynamic part of the response scales with the
// irregularity's amplitude as a linear model's must.

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

using testing::column_until;
using testing::max_abs;
using testing::run_scenario;

TEST(MonorailRun, IrregularityRaisesThePeakAccelerations) {
  const std::vector<std::string> fast{"solver.name=newmark-staggered", "solver.dt=2e-4", "output.duration=4.0"};
  auto smooth_sets = fast;
  smooth_sets.push_back("irregularity.vertical=none");
  smooth_sets.push_back("irregularity.lateral=none");
  const RunResult rough = run_scenario("jiaoxin.toml", fast), smooth = run_scenario("jiaoxin.toml", smooth_sets);
  for (const char* column : {"span2.mid.az", "span2.mid.ay", "car1.az", "car1.ay"})
    EXPECT_GT(max_abs(column_until(rough.history, column, 1e9)), max_abs(column_until(smooth.history, column, 1e9)))
        << column;
}

// Superposition: with bilateral tyres (they may pull, never lift off) every force of the
// model is linear in the state and in the irregularity — the stations each tyre reads move
// with time, not with the state, so the model is linear time-varying and its response is
// the smooth run's plus a part linear in the profile r(x). A profile twice as large (the
// PSD × 4 at the same seed: the same phases, every amplitude √(2 S ΔΩ) doubled) must
// therefore double the dynamic part, response − smooth response, of every column. The
// spectra are rational (S = α/(Ω⁴ + β⁴), FRA class 6's high-wavenumber form, α from its
// k·A·Ω_c² and β = Ω_c), so that α alone scales the amplitude.
//
// Integrator: monolithic Newmark, whose Newton iteration on a linear residual meets its
// tolerance in one correction; the staggered scheme's coupling tolerance (1e-4 of the total
// displacement and tyre force, the static preload included) would blur the small dynamic
// part. What is left is round-off: measured ≤ 1.8e-13 relative over these columns; 1e-9
// fails any amplitude-dependent term (a tyre law's nonlinearity, a lift-off, a profile not
// scaled by √S) while keeping far above round-off.
TEST(MonorailRun, DynamicResponseScalesWithTheIrregularityAmplitude) {
  const double alpha = 0.25 * 3.39e-6 * 0.8245 * 0.8245, beta = 0.8245;  // FRA 6: k·A_v·Ω_c², Ω_c
  const auto sets = [&](double scale) {
    std::vector<std::string> s{"solver.name=newmark", "solver.dt=1e-3", "output.duration=4.0",
                               "vehicle.unilateral_tyres=false"};
    if (scale == 0.0) {
      s.push_back("irregularity.vertical=none");
      s.push_back("irregularity.lateral=none");
      return s;
    }
    const auto rational = [&](double a) {
      std::ostringstream text;
      text << std::setprecision(17) << "[" << a * scale << ", " << beta << ", 4.0]";
      return text.str();
    };
    s.push_back("irregularity.vertical=rational");
    s.push_back("irregularity.vertical_rational=" + rational(alpha));
    s.push_back("irregularity.lateral=rational");
    s.push_back("irregularity.lateral_rational=" + rational(0.25 * alpha));  // the stand-in's PSD × 0.25
    return s;
  };
  const RunResult smooth = run_scenario("jiaoxin.toml", sets(0.0)), single = run_scenario("jiaoxin.toml", sets(1.0)),
                  doubled = run_scenario("jiaoxin.toml", sets(4.0));
  for (const char* column : {"span2.mid.uz", "span2.mid.az", "span2.mid.ay", "car1.az", "car1.ay", "car4.az"}) {
    const std::vector<double> s = column_until(smooth.history, column, 1e9), a = column_until(single.history, column, 1e9),
                              b = column_until(doubled.history, column, 1e9);
    ASSERT_EQ(a.size(), s.size());
    ASSERT_EQ(b.size(), s.size());
    std::vector<double> twice(s.size()), measured(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      twice[i] = 2.0 * (a[i] - s[i]);
      measured[i] = b[i] - s[i];
    }
    ASSERT_GT(max_abs(twice), 1e-3 * max_abs(s) + 1e-12) << column << ": the irregularity does move it";
    EXPECT_LT(testing::normalised_rms(measured, twice), 1e-9) << column;
  }
}

}  // namespace
}  // namespace monovbi
