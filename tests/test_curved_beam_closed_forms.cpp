// Checks of the curved-beam closed forms themselves (validation/closed_forms/curved_beam.hpp): straight
// and ring limits, the semicircle mechanism, the static series against the exact closed form,
// reciprocity, symmetry and positivity; and the reference numbers for the PC track beam.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "validation/closed_forms/curved_beam.hpp"

namespace monovbi {
namespace {

using namespace closed_forms::curved_beam;

constexpr double infinite_radius = std::numeric_limits<double>::infinity();

// PC track beam (tests/support/sections.hpp), L = 20 m.
constexpr double E = 3.45e10, G = 1.4375e10, I_vertical = 0.2391, I_lateral = 0.0768,
                 J = 0.198, A = 1.275;
constexpr double EI = E * I_vertical, GJ = G * J, EI_lateral = E * I_lateral, EA = E * A;
constexpr double m = 3187.5, rhoIp = 2500 * (I_vertical + I_lateral), L = 20.0;

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

double straight_bending_hz(int n, double EI_, double m_) {
  const double lam = n * pi / L;
  return lam * lam * std::sqrt(EI_ / m_) / (2 * pi);
}
double straight_torsion_hz(int n) { return n * pi / L * std::sqrt(GJ / rhoIp) / (2 * pi); }

TEST(CurvedBeamClosedForms, OutOfPlaneStraightLimit) {
  for (int n = 1; n <= 6; ++n) {
    const double b = straight_bending_hz(n, EI, m), t = straight_torsion_hz(n);
    const double lo = std::min(b, t), hi = std::max(b, t);
    for (double R : {1e6, 1e9}) {
      const auto [f1, f2] = frequencies_out_of_plane(n, L, R, EI, GJ, m, rhoIp);
      EXPECT_LT(rel(f1, lo), 1e-6) << "n = " << n << ", R = " << R;
      EXPECT_LT(rel(f2, hi), 1e-6) << "n = " << n << ", R = " << R;
      EXPECT_LT(rel(frequency_out_of_plane_culver(n, L, R, EI, GJ, m), b), 1e-6);
    }
    const auto [f1, f2] = frequencies_out_of_plane(n, L, infinite_radius, EI, GJ, m, rhoIp);
    EXPECT_LT(rel(f1, lo), 1e-13);
    EXPECT_LT(rel(f2, hi), 1e-13);
  }
}

TEST(CurvedBeamClosedForms, InPlaneStraightLimit) {
  for (int n = 1; n <= 4; ++n) {
    const double lam = n * pi / L;
    const double bending = straight_bending_hz(n, EI_lateral, m);
    const double axial_free_free = lam * std::sqrt(EA / m) / (2 * pi);
    for (double R : {1e6, infinite_radius}) {
      const auto [f1, f2] = frequencies_in_plane_tangentially_free(n, L, R, EI_lateral, EA, m);
      EXPECT_LT(rel(f1, std::min(bending, axial_free_free)), 1e-6);
      EXPECT_LT(rel(f2, std::max(bending, axial_free_free)), 1e-6);
      EXPECT_LT(rel(frequency_in_plane_inextensional(n, L, R, EI_lateral, m), bending), 1e-6);
    }
    const auto [lateral, axial] = in_plane_straight_limit_hinge_roller(n, L, EI_lateral, EA, m);
    EXPECT_DOUBLE_EQ(lateral, bending);
    EXPECT_NEAR(axial, (2 * n - 1) * pi / (2 * L) * std::sqrt(EA / m) / (2 * pi), 1e-9 * axial);
  }
}

// A closed ring's harmonic j is the arc's harmonic n = 1 with L = πR/j (λ = j/R): the 2×2
// problems must reproduce the classical ring frequencies (Love 1927, ch. XVIII).
TEST(CurvedBeamClosedForms, RingLimitsOfMichellAndHoppe) {
  const double R = 7.0, EI_ = 3.0e6, GJ_ = 1.1e6, m_ = 40.0, EIlat = 5.0e6;
  for (int j = 2; j <= 6; ++j) {
    const double Lr = pi * R / j, jj = j * j, R4 = R * R * R * R;
    // Out of plane, no torsional inertia (Michell 1890): ω² = EI j²(j²−1)²/(mR⁴(j² + EI/GJ)).
    const double michell =
        std::sqrt(EI_ * jj * (jj - 1) * (jj - 1) / (m_ * R4 * (jj + EI_ / GJ_))) / (2 * pi);
    EXPECT_LT(rel(frequency_out_of_plane_culver(1, Lr, R, EI_, GJ_, m_), michell), 1e-12);
    // ... which is the lower root as the torsional inertia vanishes.
    const auto [f1, f2] = frequencies_out_of_plane(1, Lr, R, EI_, GJ_, m_, 1e-12 * m_ * R * R);
    EXPECT_LT(rel(f1, michell), 1e-9);
    EXPECT_GT(f2, 1e3 * f1);
    // In plane, inextensional (Hoppe 1871): ω² = EI j²(j²−1)²/(mR⁴(j² + 1)).
    const double hoppe =
        std::sqrt(EIlat * jj * (jj - 1) * (jj - 1) / (m_ * R4 * (jj + 1))) / (2 * pi);
    EXPECT_LT(rel(frequency_in_plane_inextensional(1, Lr, R, EIlat, m_), hoppe), 1e-12);
    // ... the limit EA → ∞ of the extensible theory.
    const double EA_huge = 1e10 * EIlat / (R * R);
    EXPECT_LT(rel(frequencies_in_plane_tangentially_free(1, Lr, R, EIlat, EA_huge, m_).first,
                  hoppe),
              1e-8);
  }
}

// Φ = π, n = 1: rigid rotation about the chord through the supports (out of plane) and rigid
// translation (in plane) have zero frequency.
TEST(CurvedBeamClosedForms, SemicircleIsAMechanism) {
  const double R = L / pi;
  const auto [f1, f2] = frequencies_out_of_plane(1, L, R, EI, GJ, m, rhoIp);
  EXPECT_LT(f1, 1e-6 * f2);
  EXPECT_LT(frequency_out_of_plane_culver(1, L, R, EI, GJ, m), 1e-6 * f2);
  const auto [g1, g2] = frequencies_in_plane_tangentially_free(1, L, R, EI_lateral, EA, m);
  EXPECT_LT(g1, 1e-6 * g2);
}

// The two roots solve det(K − ω² M) = 0, interlace the diagonal quotients, and the lower one
// lies below Culver's inertia-free value and below the straight-beam bending frequency.
TEST(CurvedBeamClosedForms, OutOfPlaneRootsAreConsistent) {
  for (double R : {30.0, 50.0, 150.0, 600.0}) {
    for (int n = 1; n <= 5; ++n) {
      const auto [f1, f2] = frequencies_out_of_plane(n, L, R, EI, GJ, m, rhoIp);
      const Sym2 K = out_of_plane_stiffness(n, L, R, EI, GJ);
      EXPECT_LT(rel(K.a11 * K.a22 - K.a12 * K.a12, out_of_plane_stiffness_det(n, L, R, EI, GJ)),
                1e-9);
      for (double f : {f1, f2}) {
        const double w2 = std::pow(2 * pi * f, 2);
        const double det = (K.a11 - w2 * m) * (K.a22 - w2 * rhoIp) - K.a12 * K.a12;
        EXPECT_LT(std::abs(det), 1e-9 * std::abs(K.a11 * K.a22)) << "R " << R << " n " << n;
      }
      const double a = std::sqrt(K.a11 / m) / (2 * pi), c = std::sqrt(K.a22 / rhoIp) / (2 * pi);
      EXPECT_GT(f1, 0.0);
      EXPECT_LE(f1, std::min(a, c) * (1 + 1e-14));
      EXPECT_GE(f2, std::max(a, c) * (1 - 1e-14));
      EXPECT_LE(f1, frequency_out_of_plane_culver(n, L, R, EI, GJ, m) * (1 + 1e-14));
      EXPECT_LT(f1, straight_bending_hz(n, EI, m));
    }
  }
  // Curvature lowers the fundamental monotonically.
  double previous = 0.0;
  for (double R : {30.0, 50.0, 150.0, 600.0, infinite_radius}) {
    const double f = frequencies_out_of_plane(1, L, R, EI, GJ, m, rhoIp).first;
    EXPECT_GT(f, previous);
    previous = f;
  }
}

TEST(CurvedBeamClosedForms, StaticSeriesMatchesClosedForm) {
  const double P = 1.0e5;
  for (double R : {8.0, 12.0, 20.0, 50.0, 150.0, 600.0, 1e4, 1e7, infinite_radius}) {
    const auto s = static_response_series(P, L / 2, L / 2, L, R, EI, GJ);
    const double d = deflection_under_midspan_load(P, L, R, EI, GJ);
    const double t = twist_under_midspan_load(P, L, R, EI, GJ);
    EXPECT_LT(rel(s.deflection, d), 1e-10) << "R = " << R;
    if (std::isinf(R)) {
      EXPECT_EQ(t, 0.0);
      EXPECT_EQ(s.twist, 0.0);
      EXPECT_LT(rel(d, P * L * L * L / (48 * EI)), 1e-15);
    } else {
      EXPECT_LT(rel(s.twist, t), 1e-10) << "R = " << R;
    }
  }
}

// Small-curvature expansions of the closed form (from the series, D8):
//   δ = P L³/(48 EI) (1 + Φ²/5) + P L⁵/(480 R² GJ) + O(Φ⁴),  φ = P L³ (1/EI + 1/GJ)/(48 R) (1 + O(Φ²)).
TEST(CurvedBeamClosedForms, StaticSmallCurvatureExpansion) {
  const double P = 1.0e5;
  for (double R : {2e3, 1e4, 1e5}) {
    const double Phi = L / R;
    const double d = P * L * L * L / (48 * EI) * (1 + Phi * Phi / 5) +
                     P * std::pow(L, 5) / (480 * R * R * GJ);
    const double t = P * L * L * L * (1 / EI + 1 / GJ) / (48 * R);
    EXPECT_LT(rel(deflection_under_midspan_load(P, L, R, EI, GJ), d), 2 * std::pow(Phi, 4));
    EXPECT_LT(rel(twist_under_midspan_load(P, L, R, EI, GJ), t), std::pow(Phi, 2));
  }
}

TEST(CurvedBeamClosedForms, StaticReciprocitySymmetryAndPositivity) {
  const double P = 1.0e5;
  for (double R : {50.0, 150.0}) {
    for (double a : {2.0, 7.5, 10.0}) {
      for (double x : {3.0, 10.0, 16.0}) {
        const auto ax = static_response_series(P, a, x, L, R, EI, GJ, 4001);
        const auto xa = static_response_series(P, x, a, L, R, EI, GJ, 4001);
        EXPECT_DOUBLE_EQ(ax.deflection, xa.deflection);
        EXPECT_DOUBLE_EQ(ax.twist, xa.twist);
        const auto mirrored = static_response_series(P, L - a, L - x, L, R, EI, GJ, 4001);
        EXPECT_NEAR(mirrored.deflection, ax.deflection, 1e-12 * ax.deflection);
        EXPECT_NEAR(mirrored.twist, ax.twist, 1e-12 * std::abs(ax.twist));
        EXPECT_GT(ax.deflection, 0.0);
        EXPECT_GT(ax.twist, 0.0);
      }
    }
  }
  double previous_d = infinite_radius, previous_t = infinite_radius;
  for (double R : {30.0, 50.0, 150.0, 600.0}) {
    const double d = deflection_under_midspan_load(P, L, R, EI, GJ);
    const double t = twist_under_midspan_load(P, L, R, EI, GJ);
    EXPECT_GT(d, P * L * L * L / (48 * EI));
    EXPECT_LT(d, previous_d);
    EXPECT_GT(t, 0.0);
    EXPECT_LT(t, previous_t);
    EXPECT_NEAR(deflection_under_midspan_load(-P, L, R, EI, GJ), -d, 1e-15 * d);
    previous_d = d;
    previous_t = t;
  }
}

std::string format(const char* pattern, double a, double b = 0, double c = 0, double d = 0,
                   double e = 0, double f = 0, double g = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, pattern, a, b, c, d, e, f, g);
  return buffer;
}

// Reference numbers for the PC track beam (printed; recorded as test properties).
TEST(CurvedBeamClosedForms, PcTrackBeamTable) {
  const double P = 1.0e5;
  std::cout << "PC track beam, L = 20 m, fork supports; out-of-plane frequencies (Hz)\n"
            << "      R [m]  Phi [rad] | n=1 bend  n=1 tors | n=2 bend  n=2 tors | n=3 bend  "
               "n=3 tors | lowest three\n";
  for (double R : {50.0, 150.0, 600.0, infinite_radius}) {
    const double Phi = L / R;
    std::string row = std::isinf(R) ? std::string("        inf") : format("%11.0f", R);
    row += format("  %9.5f |", Phi);
    for (int n = 1; n <= 3; ++n) {
      const auto [f1, f2] = frequencies_out_of_plane(n, L, R, EI, GJ, m, rhoIp);
      row += format(" %9.4f %9.4f |", f1, f2);
    }
    const auto lowest = lowest_out_of_plane_frequencies(3, L, R, EI, GJ, m, rhoIp);
    row += format(" %8.4f %8.4f %8.4f", lowest[0], lowest[1], lowest[2]);
    std::cout << row << '\n';
    const std::string key = std::isinf(R) ? "Rinf" : format("R%.0f", R);
    for (int i = 0; i < 3; ++i)
      RecordProperty(key + "_f" + std::to_string(i + 1) + "_Hz", format("%.6f", lowest[i]));
  }
  std::cout << "Static P = 100 kN at mid-span: deflection (mm, down), twist (mrad, outer edge "
               "down), end torque (kN.m)\n";
  for (double R : {50.0, 150.0, 600.0, infinite_radius}) {
    const double d = deflection_under_midspan_load(P, L, R, EI, GJ);
    const double t = twist_under_midspan_load(P, L, R, EI, GJ);
    const double torque = std::isinf(R) ? 0.0 : P * R / 2 * (1 / std::cos(L / (2 * R)) - 1);
    std::cout << (std::isinf(R) ? std::string("        inf") : format("%11.0f", R))
              << format("  deflection %.6f mm  twist %.6f mrad  end torque %.4f kN.m\n",
                        d * 1e3, t * 1e3, torque * 1e-3);
    const std::string key = std::isinf(R) ? "Rinf" : format("R%.0f", R);
    RecordProperty(key + "_deflection_mm", format("%.6f", d * 1e3));
    RecordProperty(key + "_twist_mrad", format("%.6f", t * 1e3));
  }
  // Anchors, so the table cannot drift. A chord model of monovbi frame elements (arc-tangent
  // fork supports, rotational lumped mass in each element's frame) converges to these at O(h²):
  // at R = 50 m its errors are −4.2e-4 (f1), +2.3e-4 (deflection), +3.0e-3 (twist) with 20
  // elements and −2.6e-5, +1.4e-5, +1.9e-4 with 80.
  EXPECT_NEAR(frequencies_out_of_plane(1, L, infinite_radius, EI, GJ, m, rhoIp).first, 6.317338, 1e-6);
  EXPECT_NEAR(frequencies_out_of_plane(1, L, infinite_radius, EI, GJ, m, rhoIp).second, 47.460435, 1e-6);
  EXPECT_NEAR(frequencies_out_of_plane(1, L, 50.0, EI, GJ, m, rhoIp).first, 6.069643, 1e-6);
  EXPECT_NEAR(deflection_under_midspan_load(P, L, 50.0, EI, GJ), 2.1835184e-3, 1e-10);
  EXPECT_NEAR(twist_under_midspan_load(P, L, 50.0, EI, GJ), 1.6268818e-4, 1e-11);
  EXPECT_NEAR(deflection_under_midspan_load(P, L, infinite_radius, EI, GJ), P * L * L * L / (48 * EI), 1e-15);
}

}  // namespace
}  // namespace monovbi
