// The reduced (modal) bridge: its basis, its static correction, the smoothness of the
// surfaces the tyres read, the coupled system's tangent on it, and the whole chain against
// the finite-element model and the published benchmarks.

#include <cmath>
#include <tuple>

#include <Eigen/SparseCholesky>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "model/bridge/modal_analysis.hpp"
#include "model/bridge/reduced_bridge.hpp"
#include "tests/support/run_scenario.hpp"
#include "tests/support/tangent_check.hpp"
#include "validation/closed_forms/fryba.hpp"

namespace monovbi {
namespace {

using testing::column_until;
using testing::max_abs;
using testing::run_scenario;

/// Two 20 m spans on piers on a canted R = 150 m curve: the default scenario's bridge, shorter.
std::shared_ptr<const Bridge> curved_bridge_on_piers(int elements = 10) {
  std::vector<Override> overrides{parse_override("bridge.spans=[20.0, 20.0]"),
                                  parse_override(fmt::format("bridge.elements_per_span={}", elements))};
  const Scenario scenario = load_scenario(testing::scenario_path("jiaoxin.toml"), overrides);
  return std::make_shared<const Bridge>(scenario.bridge);
}

/// The static deflection (m) at station `at` along `point` under a unit force at station
/// `load` along the same point's direction, full and reduced.
std::pair<double, double> static_deflection(const ReducedBridge& reduced, double load, double at,
                                            const SectionPoint& point) {
  const Bridge& bridge = reduced.bridge();
  Vector force = Vector::Zero(bridge.unknowns());
  const AxisInterpolation where = bridge.interpolate(load, point);
  for (int k = 0; k < where.count; ++k) force[where.unknown[k]] += where.value[k];
  const Eigen::SimplicialLDLT<SparseMatrix> factor(bridge.stiffness());
  const Vector full = factor.solve(force);
  const Eigen::MatrixXd& B = reduced.basis();
  const Vector q = (B.transpose() * force).cwiseQuotient(Vector(reduced.stiffness().diagonal()));
  const AxisInterpolation read = bridge.interpolate(at, point);
  return {read.apply(full), read.apply(B * q)};
}

TEST(ReducedBridge, BasisIsMassAndStiffnessOrthogonal) {
  const auto bridge = curved_bridge_on_piers();
  const ReducedBridge reduced(bridge, {.modes_up_to = 40.0, .correction_points = 3});
  const Eigen::MatrixXd& B = reduced.basis();
  const Eigen::MatrixXd M = B.transpose() * bridge->mass().asDiagonal() * B;
  const Eigen::MatrixXd K = B.transpose() * (bridge->stiffness() * B);
  for (Index i = 0; i < M.rows(); ++i)
    for (Index j = 0; j < M.cols(); ++j) {
      if (i == j) continue;
      EXPECT_LT(std::abs(M(i, j)), 1e-9 * std::sqrt(M(i, i) * M(j, j))) << i << ", " << j;
      EXPECT_LT(std::abs(K(i, j)), 1e-9 * std::sqrt(K(i, i) * K(j, j))) << i << ", " << j;
    }
  EXPECT_GT(reduced.kept_modes(), 0);
  EXPECT_EQ(reduced.correction_vectors(), 2 * 3 * 3);  // 2 spans, 3 stations, 3 loads
  // The modes kept are the bridge's own, in order.
  const std::vector<Mode> modes = modal_analysis(*bridge, reduced.kept_modes() + 1);
  for (int j = 0; j < reduced.kept_modes(); ++j)
    EXPECT_NEAR(reduced.frequencies()[j], modes[j].frequency_hz, 1e-9 * modes[j].frequency_hz);
  EXPECT_LE(reduced.frequencies()[reduced.kept_modes() - 1], 40.0);
  EXPECT_GT(modes[reduced.kept_modes()].frequency_hz, 40.0);
  // Rayleigh damping as the full model's: a₀ m + a₁ k on each coordinate.
  for (Index j = 0; j < B.cols(); ++j)
    EXPECT_NEAR(reduced.damping().coeff(j, j),
                bridge->rayleigh_mass_coefficient() * reduced.mass()[j] +
                    bridge->rayleigh_stiffness_coefficient() * reduced.stiffness().coeff(j, j),
                1e-12 * reduced.damping().coeff(j, j));
}

// With the correction, the deflection under a load at a correction station is the full
// model's to round-off, for vertical, lateral and torsional loads; without it, the few
// modes below 10 Hz miss it by percents. Between stations the correction still helps.
TEST(ReducedBridge, StaticCorrectionRecoversTheDeflectionUnderTheLoad) {
  const auto bridge = curved_bridge_on_piers();
  const ReducedBridge corrected(bridge, {.modes_up_to = 10.0, .correction_points = 3});
  const ReducedBridge modes_only(bridge, {.modes_up_to = 10.0, .correction_points = 0});
  const SectionPoint vertical{0.0, 0.0, 0.0, 1.0}, lateral{0.0, 0.0, 1.0, 0.0};
  const SectionPoint guide = bridge->side_surface(Side::left, 0.3);  // lateral force and torque
  for (const SectionPoint& point : {vertical, lateral, guide}) {
    const double mid = 10.0;  // span 1's middle: a correction station
    const auto [full, reduced] = static_deflection(corrected, mid, mid, point);
    EXPECT_NEAR(reduced / full, 1.0, 1e-8);
    const auto [full_again, truncated] = static_deflection(modes_only, mid, mid, point);
    EXPECT_GT(std::abs(truncated / full_again - 1.0), 0.01) << "the modes alone already give it";
    const auto [between, between_reduced] = static_deflection(corrected, 7.0, 7.0, point);
    const auto [between_again, between_truncated] = static_deflection(modes_only, 7.0, 7.0, point);
    EXPECT_LT(std::abs(between_reduced / between - 1.0), 0.5 * std::abs(between_truncated / between_again - 1.0));
  }
}

// The surface a tyre reads is a cubic spline per span: at the nodes it is the finite-element
// field; inside a span its value, slope and curvature are continuous across the element
// boundaries (the finite-element twist is only continuous, its bending curvature jumps).
TEST(ReducedBridge, SurfaceRowsAreSmoothInsideASpan) {
  const auto bridge = curved_bridge_on_piers();
  const ReducedBridge reduced(bridge, {.modes_up_to = 60.0, .correction_points = 3});
  const SectionPoint guide = bridge->side_surface(Side::right, 0.4);
  const Index m = reduced.unknowns();
  SurfaceRow row, left, right;
  const double h = 2.0;  // the element length
  const double twist = guide.direction_z * guide.offset_y - guide.direction_y * guide.offset_z;
  for (auto [span, node] : {std::pair{0, 3}, std::pair{0, 5}, std::pair{1, 6}}) {
    const double s = 20.0 * span + h * node;
    reduced.surface_row(s, guide, row);
    // At a node: d_y uy + d_z uz + (d_z r_y − d_y r_z) θx of its DOFs (in its frame).
    for (Index j = 0; j < m; ++j) {
      const Vector b = reduced.basis().col(j);
      const double expected = guide.direction_y * bridge->girder_dof(b, span, node, 1) +
                              guide.direction_z * bridge->girder_dof(b, span, node, 2) +
                              twist * bridge->girder_dof(b, span, node, 3);
      EXPECT_NEAR(row.value[j], expected, 1e-12) << s << ", " << j;
    }
    const double e = 1e-6;
    reduced.surface_row(s - e, guide, left);
    reduced.surface_row(s + e, guide, right);
    SurfaceRow left2, right2;
    reduced.surface_row(s - 2 * e, guide, left2);
    reduced.surface_row(s + 2 * e, guide, right2);
    for (Index j = 0; j < m; ++j) {
      const double scale = std::abs(row.slope[j]) + 1.0 / h;
      EXPECT_NEAR(left.value[j], right.value[j], 1e-5 * scale * h);
      EXPECT_NEAR(left.slope[j], right.slope[j], 1e-5 * scale);
      const double curvature_left = (left.slope[j] - left2.slope[j]) / e;
      const double curvature_right = (right2.slope[j] - right.slope[j]) / e;
      EXPECT_NEAR(curvature_left, curvature_right, 1e-3 * scale / h) << s << ", " << j;
    }
  }
  // Off the bridge every coordinate is still in the row, with weight zero.
  reduced.surface_row(-3.0, guide, row);
  EXPECT_EQ(static_cast<Index>(row.size()), m);
  EXPECT_EQ(Eigen::Map<const Vector>(row.value.data(), m).norm(), 0.0);
}

// At a span's ends the fields' slopes are the finite-element reading's: a channel is a
// component in the section frame, which turns along the curve, so its slope holds the
// frame's turn (ω × e)·u beside the bending slope — κ·cos φ·ux on the lateral channel, which
// the girder's axial motion on its bearings makes matter (the pier–girder sway). The element
// bends and stretches along its chord, which turns by δ = h/(2R) from the tangent at its
// node, so the two slopes differ by up to δ·(|θ|·(1 + |r|) + |ε|) there (θ the node's
// rotations, r the point's offset, ε the end element's axial strain).
TEST(ReducedBridge, SurfaceSlopesAtTheSpanEndsAreTheFiniteElementReadings) {
  const auto bridge = curved_bridge_on_piers();
  const ReducedBridge reduced(bridge, {.modes_up_to = 60.0, .correction_points = 1});
  const Index m = reduced.unknowns();
  const double delta = 2.0 / (2 * 150.0);  // 2 m elements at R = 150 m
  int turning_matters = 0;  // coordinates whose frame-turn term exceeds the bound
  for (const SectionPoint& point : {bridge->side_surface(Side::left, 0.4), bridge->running_surface()})
    for (auto [span, node, s] : {std::tuple{0, 0, 0.0}, std::tuple{1, 0, 20.0}, std::tuple{1, 10, 40.0 - 1e-12}}) {
      SurfaceRow row;
      reduced.surface_row(s, point, row);
      const SurfaceRow full = reduced.project(bridge->interpolate(s, point));
      const double arm = 1.0 + std::hypot(point.offset_y, point.offset_z);
      for (Index j = 0; j < m; ++j) {
        const Vector b = reduced.basis().col(j);
        double rotations = 0.0;
        for (int dof = 3; dof < 6; ++dof) rotations += std::abs(bridge->girder_dof(b, span, node, dof));
        const int inside = node == 0 ? 1 : node - 1;
        const double strain = std::abs(bridge->girder_dof(b, span, inside, 0) - bridge->girder_dof(b, span, node, 0)) / 2.0;
        const double bound = delta * (rotations * arm + strain) + 1e-12;
        EXPECT_NEAR(row.slope[j], full.slope[j], bound) << "station " << s << ", coordinate " << j;
        turning_matters += std::abs(bridge->girder_dof(b, span, node, 0)) / 150.0 > 10 * bound;
      }
    }
  EXPECT_GT(turning_matters, 0);  // the test sees the turn term: without it, it fails
}

/// The default train, one car, on the two-span curved bridge, reduced.
Simulation one_car_on_reduced_bridge() {
  std::vector<Override> overrides;
  for (const char* set : {"bridge.spans=[20.0, 20.0]", "bridge.elements_per_span=10", "vehicle.cars=1",
                          "bridge.reduction=\"modal\"", "bridge.modes_up_to=40.0"})
    overrides.push_back(parse_override(set));
  return Simulation(load_scenario(testing::scenario_path("jiaoxin.toml"), overrides));
}

// The dense coupling blocks, rolling tyres included, are the derivative of the residual.
TEST(ReducedBridge, CoupledTangentIsTheDerivativeOfTheResidual) {
  const Simulation simulation = one_car_on_reduced_bridge();
  const CoupledSystem& system = simulation.system();
  ASSERT_NE(system.reduced(), nullptr);
  const Index n = system.size();
  std::srand(11);
  const Vector u = Vector::Random(n) * 1e-3, v = Vector::Random(n) * 1e-3, a = Vector::Zero(n);
  for (double t : {0.3, 1.6, 2.9})  // entering, on span 1 and across the joint, on span 2
    EXPECT_LT(testing::tangent_error(system, t, u, v, a), 1e-6) << "t = " << t;
  // Every contact couples every coordinate whether on the bridge or not: one pattern.
  EXPECT_EQ(system.pattern_epoch(0.0), system.pattern_epoch(2.9));
}

// Reduced against full through the whole chain: the default scenario cut to one car, with
// its irregularity, at the default cutoff.
TEST(ReducedBridge, OneCarAgreesWithTheFullModel) {
  const std::vector<std::string> common{"vehicle.cars=1", "solver.name=newmark-staggered", "solver.dt=1e-3"};
  std::vector<std::string> full = common, modal = common;
  full.push_back("bridge.reduction=\"none\"");
  modal.push_back("bridge.reduction=\"modal\"");
  const RunResult full_run = run_scenario("jiaoxin.toml", full), reduced = run_scenario("jiaoxin.toml", modal);
  const double end = 1e9;
  for (const char* column : {"span2.mid.az", "span2.mid.ay", "span2.mid.uz", "span2.mid.uy", "car1.az", "car1.ay"}) {
    const double peak_full = max_abs(column_until(full_run.history, column, end));
    const double peak_reduced = max_abs(column_until(reduced.history, column, end));
    EXPECT_NEAR(peak_reduced / peak_full, 1.0, 0.01) << column;
  }
}

// At a span joint the tyres' damping forces jump a little (docs/integrators.md): stopping
// there and keeping the method's history gives the restarted run's peaks to well within the
// tolerance, with fewer Jacobians (a restart discards the saved one).
class ContinuingAtBreakpoints : public ::testing::TestWithParam<std::string> {};

TEST_P(ContinuingAtBreakpoints, AgreesWithRestarting) {
  const std::vector<std::string> common{"vehicle.cars=1", "bridge.reduction=\"modal\"", "solver.name=" + GetParam(),
                                        "solver.rtol=1e-5"};
  std::vector<std::string> restart = common, keep = common;
  restart.push_back("solver.at_breakpoints=\"restart\"");
  keep.push_back("solver.at_breakpoints=\"continue\"");
  const RunResult restarted = run_scenario("jiaoxin.toml", restart), continued = run_scenario("jiaoxin.toml", keep);
  for (const char* column : {"span2.mid.az", "span2.mid.ay", "car1.az", "car1.ay"}) {
    const double a = max_abs(column_until(restarted.history, column, 1e9));
    const double b = max_abs(column_until(continued.history, column, 1e9));
    EXPECT_NEAR(b / a, 1.0, 2e-3) << column;
  }
  EXPECT_LT(continued.counters.jacobian_evaluations, restarted.counters.jacobian_evaluations);
}

INSTANTIATE_TEST_SUITE_P(Adaptive, ContinuingAtBreakpoints, ::testing::Values("ida", "arkode"));

TEST(ReducedBridge, YangYauMatchesPublishedPeaks) {
  const RunResult r = run_scenario("yang-yau.toml", {"bridge.reduction=\"modal\""});
  const double on_span = 25.0 / (100.0 / 3.6);
  EXPECT_NEAR(max_abs(column_until(r.history, "span1.mid.uz", on_span)) / 2.408e-3, 1.0, 0.01);
  EXPECT_NEAR(max_abs(column_until(r.history, "car1.az", on_span)) / 0.148, 1.0, 0.03);
}

TEST(ReducedBridge, FrybaDynamicAmplificationWithinHalfPercent) {
  using namespace closed_forms::fryba;
  const double P = 56407.5, static_deflection = P * L * L * L / (48 * EI);
  const double alpha = 0.618, v = alpha * 2 * f1 * L;
  const RunResult r = run_scenario("fryba.toml", {"solver.name=newmark", fmt::format("vehicle.speed={}", v),
                                                  "bridge.reduction=\"modal\""});
  const auto uz = column_until(r.history, "span1.mid.uz", L / v);
  EXPECT_NEAR(-*std::min_element(uz.begin(), uz.end()) / static_deflection / fryba_daf(alpha), 1.0, 0.005);
}

// A cutoff above the bridge's highest mode keeps every mode; the correction vectors are then
// all in the basis already and none is added (this used to crash).
TEST(ReducedBridge, CutoffAboveEveryModeKeepsThemAllAndNoCorrection) {
  const auto bridge = curved_bridge_on_piers(4);
  const ReducedBridge reduced(bridge, {.modes_up_to = 1e6, .correction_points = 1});
  EXPECT_EQ(reduced.unknowns(), bridge->unknowns());
  EXPECT_EQ(reduced.kept_modes(), bridge->unknowns());
  EXPECT_EQ(reduced.correction_vectors(), 0);
}

TEST(ReducedBridge, RefusesACutoffBelowTheLowestMode) {
  const auto bridge = curved_bridge_on_piers();
  EXPECT_THROW(ReducedBridge(bridge, {.modes_up_to = 0.5, .correction_points = 3}), ReductionError);
  EXPECT_THROW(ReducedBridge(bridge, {.modes_up_to = -1.0, .correction_points = 3}), ReductionError);
}

}  // namespace
}  // namespace monovbi
