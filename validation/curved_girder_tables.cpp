// Prints the curved-girder validation tables of docs/validation.md: out-of-plane
// frequencies and static mid-span response of a fork-supported circular PC girder
// (L = 20 m) against the closed forms, with mesh convergence.
//
//   build/validation/curved_girder_tables

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include <Eigen/SparseLU>
#include <fmt/format.h>

#include "model/bridge/bridge.hpp"
#include "model/bridge/modal_analysis.hpp"
#include "validation/closed_forms/curved_beam.hpp"
#include "tests/support/mode_families.hpp"
#include "tests/support/sections.hpp"

namespace {

using namespace monovbi;
namespace cb = closed_forms::curved_beam;
constexpr double L = 20.0;

Bridge arc(double R, int elements) {
  BridgeSpec spec;
  spec.spans = {L};
  spec.elements_per_span = elements;
  spec.section = testing::pc_track_beam();
  spec.alignment = std::make_shared<const Alignment>(Alignment::circular_arc(L, R, CurveDirection::right, 0.0));
  return Bridge(spec);
}



/// Deflection (down) and twist (outer edge down, −θx) at mid-span under P at mid-span.
std::pair<double, double> static_midspan(double R, int elements, double P) {
  const Bridge bridge = arc(R, elements);
  const AxisInterpolation at = bridge.interpolate(L / 2, AxisDirection::vertical);
  Vector f = Vector::Zero(bridge.unknowns());
  for (int k = 0; k < at.count; ++k) f[at.unknown[k]] -= P * at.value[k];
  Eigen::SparseLU<SparseMatrix> lu(bridge.stiffness());
  const Vector u = lu.solve(f);
  const std::string mid_twist = fmt::format("bridge span1 node {} rx", elements / 2);
  double theta_x = 0.0;
  for (Index i = 0; i < bridge.unknowns(); ++i)
    if (bridge.unknown_name(i) == mid_twist) theta_x = u[i];
  return {-at.apply(u), -theta_x};
}

}  // namespace

int main() {
  const auto s = testing::pc_track_beam();
  const double EI = s.E * s.I_vertical, GJ = s.G * s.J, m = s.mass_per_length, rIp = s.polar_mass_moment_per_length();
  fmt::print("### Fork-supported circular PC girder, L = 20 m: lowest out-of-plane frequencies\n\n");
  fmt::print("| R (m) | mode | closed form (Hz) | 10 elements | 20 elements | 40 elements | order 20→40 |\n");
  fmt::print("|---|---|---|---|---|---|---|\n");
  for (double R : {50.0, 150.0, 600.0}) {
    const auto exact = cb::lowest_out_of_plane_frequencies(3, L, R, EI, GJ, m, rIp);
    std::vector<std::vector<double>> fe;
    for (int n : {10, 20, 40}) fe.push_back(testing::out_of_plane_hz(arc(R, n), 3));
    for (int j = 0; j < 3; ++j) {
      std::vector<double> err;
      for (const auto& f : fe) err.push_back(f[j] / exact[j] - 1);
      fmt::print("| {} | {} | {:.4f} | {:.4f} ({:+.3f} %) | {:.4f} ({:+.3f} %) | {:.4f} ({:+.3f} %) | {:.2f} |\n", R, j + 1,
                 exact[j], fe[0][j], 100 * err[0], fe[1][j], 100 * err[1], fe[2][j], 100 * err[2],
                 std::log2(err[1] / err[2]));
    }
  }
  fmt::print("\n### In-plane (lateral) first mode, hinge–roller supports: mesh convergence\n\n");
  fmt::print("No simple closed form exists for these supports on an arc; the straight beam gives {:.4f} Hz.\n\n",
             std::numbers::pi / (2 * L * L) * std::sqrt(s.E * s.I_lateral / m));
  fmt::print("| R (m) | 10 elements | 20 elements | 40 elements | 80 elements | ratio of successive changes |\n");
  fmt::print("|---|---|---|---|---|---|\n");
  for (double R : {50.0, 150.0, 600.0}) {
    std::vector<double> f;
    for (int n : {10, 20, 40, 80}) f.push_back(testing::in_plane_hz(arc(R, n), 1)[0]);
    fmt::print("| {} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.2f}, {:.2f} |\n", R, f[0], f[1], f[2], f[3],
               (f[1] - f[0]) / (f[2] - f[1]), (f[2] - f[1]) / (f[3] - f[2]));
  }
  fmt::print("\n### Static 100 kN at mid-span: deflection (mm) and twist (mrad, outer edge down)\n\n");
  fmt::print("| R (m) | δ closed form | δ 20 el. | error | φ closed form | φ 20 el. | error |\n|---|---|---|---|---|---|---|\n");
  for (double R : {50.0, 150.0, 600.0}) {
    const double P = 1e5;
    const auto [d, phi] = static_midspan(R, 20, P);
    const double de = cb::deflection_under_midspan_load(P, L, R, EI, GJ), pe = cb::twist_under_midspan_load(P, L, R, EI, GJ);
    fmt::print("| {} | {:.5f} | {:.5f} | {:+.3f} % | {:.5f} | {:.5f} | {:+.3f} % |\n", R, 1e3 * de, 1e3 * d,
               100 * (d / de - 1), 1e3 * pe, 1e3 * phi, 100 * (phi / pe - 1));
  }
}
