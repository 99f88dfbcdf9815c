// The semi-analytical moving-force reference (validation/closed_forms/moving_force_modal.hpp)
// against Frýba's constant-speed series, the static limit of a force that stops, and its own
// quadrature tolerance.

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "validation/closed_forms/fryba.hpp"
#include "validation/closed_forms/moving_force_modal.hpp"

namespace monovbi {
namespace {

namespace mfm = closed_forms::moving_force_modal;
namespace fryba = closed_forms::fryba;

// Frýba's beam and force (scenarios/fryba.toml), undamped.
const mfm::Beam beam{fryba::L, fryba::EI, fryba::m};
constexpr double kForce = 56407.5;

std::vector<double> grid(double t_end, int intervals) {
  std::vector<double> t(intervals + 1);
  for (int i = 0; i <= intervals; ++i) t[i] = t_end * i / intervals;
  return t;
}

// At constant speed the reference is Frýba's problem: its peak over the crossing, over
// P L³/(48 EI), is fryba_daf(α) (199 modes there, 50 here: the tail differs by ~1e-6; the
// 4000 samples per crossing miss a peak by ~(ω₁ Δt)²/8 < 1e-4). They agree to 3e-8.
TEST(MovingForceModal, ConstantSpeedMatchesFrybaSeries) {
  for (const double alpha : {0.1, 0.5, 1.0}) {
    const double v = alpha * 2 * fryba::f1 * fryba::L, crossing = fryba::L / v;
    const auto w = mfm::midspan_deflection(beam, kForce, [v](double t) { return mfm::uniform_station(v, 0.0, t); },
                                           grid(crossing, 4000));
    const double peak = -*std::min_element(w.begin(), w.end()) / mfm::static_midspan(beam, kForce);
    EXPECT_NEAR(peak / fryba::fryba_daf(alpha), 1.0, 1e-3) << "alpha " << alpha << ": " << peak;
  }
}

// A force braking from 20 m/s at 16 m/s² stops at mid-span (s = v0²/(2|a|) = 12.5 m, at
// t = 1.25 s) and stands. With ζ = 0.02 the vibration left by the stop decays as
// e^{−ζω₁t} (ζω₁ = 0.6 s⁻¹): from 4 % of the static deflection just after the stop to
// 2e-5 over t ∈ [14, 15] s. The 50 modes' static truncation, 16/(π⁴ N³) = 1.3e-6 of it (the
// omitted odd modes' Σ 1/n⁴), is far inside the 1e-3 asked, so −P L³/(48 EI) is the target.
TEST(MovingForceModal, ForceStoppingAtMidSpanSettlesOnStaticDeflection) {
  mfm::Beam damped = beam;
  damped.damping_ratio = 0.02;
  const double v0 = 20.0, a = -16.0;
  ASSERT_DOUBLE_EQ(mfm::uniform_station(v0, a, 100.0), 12.5);
  const auto t = grid(15.0, 15000);
  const auto w = mfm::midspan_deflection(damped, kForce, [&](double s) { return mfm::uniform_station(v0, a, s); }, t);
  const double stat = mfm::static_midspan(beam, kForce);
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 14.0) worst = std::max(worst, std::abs(w[i] / -stat - 1.0));
  EXPECT_LT(worst, 1e-3);
  // Just after the stop the force has excited the beam: the history is not yet static.
  double early = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 1.25 && t[i] <= 2.0) early = std::max(early, std::abs(w[i] / -stat - 1.0));
  EXPECT_GT(early, 1e-2);
}

// Halving the quadrature tolerance moves a braking history (crossing, not stopping) by less
// than 10 × tolerance of the static deflection. The per-interval budgets summed over 2000
// intervals and 25 modes would allow 5e4 × tolerance, but the Gauss–Kronrod difference
// overestimates the error of the Kronrod value by far: 0.16 × tolerance is what it moves.
TEST(MovingForceModal, QuadratureConverges) {
  const double v0 = 40.0, a = -20.0;  // stops at 40 m: it leaves the span at 25 m
  const auto station = [&](double s) { return mfm::uniform_station(v0, a, s); };
  const auto t = grid(1.0, 2000);
  const double tol = 1e-9;
  const auto w1 = mfm::midspan_deflection(beam, kForce, station, t, tol);
  const auto w2 = mfm::midspan_deflection(beam, kForce, station, t, tol / 2);
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) worst = std::max(worst, std::abs(w1[i] - w2[i]));
  EXPECT_LT(worst / mfm::static_midspan(beam, kForce), 10 * tol);
}

}  // namespace
}  // namespace monovbi
