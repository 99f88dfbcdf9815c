// The sparse modal analysis (shift-invert Lanczos with a Sturm check) against a dense
// reference kept here, on a single span, identical spans (repeated frequencies) and a
// curved viaduct on piers; the Rayleigh fit on a long viaduct; the limits as bad input.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "app/scenario/scenario.hpp"
#include "model/bridge/bridge.hpp"
#include "model/bridge/modal_analysis.hpp"
#include "tests/support/sections.hpp"

namespace monovbi {
namespace {

struct DenseModes {
  Vector frequency_hz;
  Eigen::MatrixXd shapes;  // mass-normalised φ, one column each
};

DenseModes dense_modes(const Bridge& bridge) {
  const Vector inv_sqrt_m = bridge.mass().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd A =
      inv_sqrt_m.asDiagonal() * Eigen::MatrixXd(bridge.stiffness()) * inv_sqrt_m.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(A);
  return {solver.eigenvalues().cwiseMax(0.0).cwiseSqrt() / (2 * std::numbers::pi),
          inv_sqrt_m.asDiagonal() * solver.eigenvectors()};
}

BridgeSpec spans_on_supports(std::vector<double> spans, int elements, bool piers) {
  BridgeSpec spec;
  spec.spans = std::move(spans);
  spec.elements_per_span = elements;
  spec.section = testing::pc_track_beam();
  double length = 0;
  for (double s : spec.spans) length += s;
  spec.alignment =
      std::make_shared<const Alignment>(Alignment::circular_arc(length, 150.0, CurveDirection::right, 0.12));
  spec.supports.piers = piers;
  spec.supports.pier.height = 9.0;
  spec.supports.pier.elements = 4;
  SectionProperties& column = spec.supports.pier.section;
  column.E = 3.25e10;
  column.G = column.E / 2.4;
  column.A = 2.25;
  column.I_vertical = column.I_lateral = 1.5 * 1.5 * 1.5 * 1.5 / 12;
  column.J = 0.1406 * 1.5 * 1.5 * 1.5 * 1.5;
  column.mass_per_length = 2500 * column.A;
  spec.supports.pier.cap_length = 2.0;
  spec.supports.pier.cap_section = column;
  spec.supports.bearing_offset = 1.0;
  return spec;
}

// Frequencies to 1e-9 relative; each shape lies in the dense eigenspace of its frequency
// (a cluster of repeated frequencies has no unique basis): the M-norm of its projection is 1.
void expect_matches_dense(const Bridge& bridge, int count) {
  // Fewer unknowns would take the dense path (LowestModes): this must test the sparse one.
  ASSERT_GT(bridge.unknowns(), 2 * count + 40);
  const std::vector<Mode> sparse = modal_analysis(bridge, count);
  const DenseModes dense = dense_modes(bridge);
  ASSERT_EQ(std::ssize(sparse), count);
  const Vector& m = bridge.mass();
  for (int j = 0; j < count; ++j) {
    const double f = dense.frequency_hz[j];
    EXPECT_NEAR(sparse[j].frequency_hz / f, 1.0, 1e-9) << "mode " << j + 1;
    double projected = 0.0;
    for (Index k = 0; k < dense.frequency_hz.size(); ++k)
      if (std::abs(dense.frequency_hz[k] / f - 1.0) < 1e-6)
        projected += std::pow(dense.shapes.col(k).dot(m.cwiseProduct(sparse[j].shape)), 2);
    EXPECT_NEAR(projected, 1.0, 1e-8) << "mode " << j + 1 << " at " << f << " Hz";
    EXPECT_NEAR(sparse[j].shape.dot(m.cwiseProduct(sparse[j].shape)), 1.0, 1e-10);
  }
}

TEST(SparseModes, SingleSpanMatchesDense) {
  expect_matches_dense(Bridge(spans_on_supports({25.0}, 60, false)), 30);
}

// Identical spans on rigid supports: every frequency once per span, which one Krylov space
// holds only once; the Sturm count must recover the copies (without it, Lanczos alone
// misses some on the eight straight spans).
TEST(SparseModes, RepeatedFrequenciesOfIdenticalSpansMatchDense) {
  const Bridge bridge(spans_on_supports({20.0, 20.0, 20.0, 20.0}, 12, false));
  expect_matches_dense(bridge, 24);
  BridgeSpec straight = spans_on_supports(std::vector<double>(8, 20.0), 8, false);
  straight.alignment.reset();
  expect_matches_dense(Bridge(straight), 48);
}

TEST(SparseModes, CurvedViaductOnPiersMatchesDense) {
  expect_matches_dense(Bridge(spans_on_supports({20.0, 24.0, 20.0, 22.0}, 10, true)), 40);
}

// Repeatable to the bit, and a set extended later equals one computed at once.
TEST(SparseModes, DeterministicAndExtensible) {
  const Bridge bridge(spans_on_supports({20.0, 24.0, 20.0}, 10, true));
  const auto once = modal_analysis(bridge, 30);
  const auto again = modal_analysis(bridge, 30);
  LowestModes lowest(bridge);
  ASSERT_EQ(lowest.lowest(10).size(), 10u);
  const auto extended = lowest.lowest(30);
  ASSERT_EQ(extended.size(), once.size());
  for (std::size_t j = 0; j < once.size(); ++j) {
    EXPECT_EQ(once[j].frequency_hz, again[j].frequency_hz);
    EXPECT_EQ(once[j].shape, again[j].shape);
    EXPECT_NEAR(extended[j].frequency_hz / once[j].frequency_hz, 1.0, 1e-9);
  }
}

TEST(SparseModes, TooManyModesIsBadInput) {
  const Bridge bridge(spans_on_supports(std::vector<double>(12, 20.0), 20, false));
  ASSERT_GT(bridge.unknowns(), kMaxModes);
  EXPECT_THROW(modal_analysis(bridge, kMaxModes + 1), ModeLimitError);
}

// On a 40-span viaduct the lowest 24 modes are all pier, lateral and axial ones; the fit
// widens its search and lands on the first vertical and first lateral girder modes.
TEST(SparseModes, RayleighFitFindsGirderModesOfLongViaduct) {
  std::string spans = "[20.0";
  for (int k = 1; k < 40; ++k) spans += ", 20.0";
  const Scenario scenario = load_scenario(std::string(MONOVBI_SOURCE_DIR) + "/scenarios/jiaoxin.toml",
                                          {{"bridge.spans", spans + "]"}});
  ASSERT_GT(scenario.bridge.damping_ratio, 0.0);
  ASSERT_FALSE(scenario.bridge.damping_frequencies);
  const Bridge bridge(scenario.bridge);
  const auto [vertical_hz, lateral_hz] = bridge.damping_frequencies();

  const auto modes = modal_analysis(bridge, 400);
  auto first = [&](ModeKind kind) {
    for (std::size_t j = 0; j < modes.size(); ++j)
      if (modes[j].kind == kind) return j;
    return modes.size();
  };
  const std::size_t v = first(ModeKind::vertical), l = first(ModeKind::lateral);
  ASSERT_LT(v, modes.size());
  ASSERT_LT(l, modes.size());
  EXPECT_GE(v, 24u) << "the lowest 24 modes hold a vertical one: this viaduct does not test the search";
  EXPECT_NEAR(vertical_hz / modes[v].frequency_hz, 1.0, 1e-9);
  EXPECT_NEAR(lateral_hz / modes[l].frequency_hz, 1.0, 1e-9);
  // Near the 3-span values (6.08 and 2.80 Hz): the same girder on the same piers.
  EXPECT_NEAR(vertical_hz, 6.08, 0.3);
  EXPECT_NEAR(lateral_hz, 2.7, 0.3);
}

}  // namespace
}  // namespace monovbi
