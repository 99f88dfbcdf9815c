#include "model/bridge/reduced_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/SparseCholesky>
#include <fmt/format.h>

#include "model/bridge/modal_analysis.hpp"

namespace monovbi {

namespace {

constexpr int kChannels = 3;  // lateral uy, vertical uz, twist θx
constexpr std::array<int, kChannels> kChannelDof{1, 2, 3};

/// The natural modes at or below `cutoff` Hz, ascending, found by asking for more until
/// one lies above it; at most `limit` of them.
std::vector<Mode> modes_up_to(const Bridge& bridge, double cutoff, int limit, int corrections) {
  LowestModes lowest(bridge);
  const auto n = static_cast<int>(bridge.unknowns());
  for (int asked = 24;; asked *= 2) {
    const int count = std::min({asked, n, kMaxModes, limit + 1});
    std::vector<Mode> modes = lowest.lowest(count);
    const bool beyond = !modes.empty() && modes.back().frequency_hz > cutoff;
    if (beyond || count == n) {
      std::erase_if(modes, [cutoff](const Mode& m) { return m.frequency_hz > cutoff; });
      if (modes.empty())
        throw ReductionError(fmt::format("no mode at or below {:g} Hz: the bridge's lowest is {:.4g} Hz", cutoff,
                                         lowest.lowest(1).front().frequency_hz));
      return modes;
    }
    if (count == kMaxModes || count == limit + 1)
      throw ReductionError(fmt::format(
          "more than {} modes at or below {:g} Hz beside {} correction vectors, over the {} coordinates a "
          "reduction keeps (it pays on a few spans: use bridge.reduction = \"none\" for a long viaduct, or a "
          "lower cutoff)", count - 1, cutoff, corrections, kMaxReducedCoordinates));
  }
}

/// The load vector over the bridge's unknowns that does the work of a row's reading.
void add_load(const AxisInterpolation& row, double scale, Eigen::Ref<Vector> load) {
  for (int k = 0; k < row.count; ++k) load[row.unknown[k]] += scale * row.value[k];
}

}  // namespace

ReducedBridge::ReducedBridge(std::shared_ptr<const Bridge> bridge, const ReductionSpec& spec)
    : bridge_(std::move(bridge)) {
  if (!(spec.modes_up_to > 0.0)) throw ReductionError("the cutoff frequency must be positive (Hz)");
  if (spec.correction_points < 0) throw ReductionError("the correction points must not be negative");
  build_basis(spec);
  build_splines();
}

ReducedBridge::ReducedBridge(std::shared_ptr<const Bridge> bridge, const ReductionSpec& spec,
                             const ReducedBridge& reference)
    : bridge_(std::move(bridge)) {
  build_basis(spec);
  align_with(reference);
  build_splines();
}

void ReducedBridge::align_with(const ReducedBridge& reference) {
  if (reference.unknowns() != unknowns() || reference.basis_.rows() != basis_.rows())
    throw ReductionError(fmt::format(
        "the reduction keeps {} coordinates here and {} in the reference model: a mode crossed the cutoff "
        "(bridge.modes_up_to) between the two",
        unknowns(), reference.unknowns()));
  const Vector& M = reference.bridge().mass();
  for (Index j = 0; j < unknowns(); ++j) {
    const Vector mine = basis_.col(j), theirs = reference.basis_.col(j);
    const double cosine = M.cwiseProduct(mine).dot(theirs) /
                          std::sqrt(M.cwiseProduct(mine).dot(mine) * M.cwiseProduct(theirs).dot(theirs));
    if (!(std::abs(cosine) >= kMinNeighbourCosine))
      throw ReductionError(fmt::format(
          "{} is not the same motion in the two models (cosine {:.3g}): modes of nearly equal frequency mix; use "
          "bridge.reduction = \"none\" for a sensitivity to this parameter",
          reference.unknown_name(j), std::abs(cosine)));
    if (cosine < 0.0) basis_.col(j) *= -1.0;  // its mass, stiffness and damping keep their values
  }
}

void ReducedBridge::build_basis(const ReductionSpec& spec) {
  const Bridge& bridge = *bridge_;
  const Vector& M = bridge.mass();
  const SparseMatrix& K = bridge.stiffness();
  const Index n = bridge.unknowns();

  const int corrections = 3 * spec.correction_points * bridge.span_count();
  if (corrections >= kMaxReducedCoordinates)
    throw ReductionError(fmt::format(
        "{} correction vectors ({} spans × {} points × 3 loads) leave no room for modes within the {} coordinates a "
        "reduction keeps (use bridge.reduction = \"none\" for a long viaduct, or fewer bridge.correction_points)",
        corrections, bridge.span_count(), spec.correction_points, kMaxReducedCoordinates));
  const std::vector<Mode> modes =
      modes_up_to(bridge, spec.modes_up_to, kMaxReducedCoordinates - corrections, corrections);
  kept_modes_ = static_cast<int>(modes.size());
  Eigen::MatrixXd phi(n, kept_modes_);
  for (int j = 0; j < kept_modes_; ++j) {
    phi.col(j) = modes[j].shape;
    frequencies_hz_.push_back(modes[j].frequency_hz);
  }

  // Static correction: the deflections under unit vertical, lateral and torsional loads at
  // stations along each span, less their parts in the kept modes (the quasi-static response
  // of the modes left out, which a moving load excites most), M-orthonormalised.
  const int points = spec.correction_points;
  Eigen::MatrixXd loads = Eigen::MatrixXd::Zero(n, static_cast<Index>(3) * points * bridge.span_count());
  Index column = 0;
  for (int span = 0; span < bridge.span_count() && points > 0; ++span)
    for (int p = 1; p <= points; ++p) {
      const double start = bridge.span_start(span), length = bridge.span_start(span + 1) - start;
      const double s = start + length * p / (points + 1);
      const AxisInterpolation vertical = bridge.interpolate(s, SectionPoint{0.0, 0.0, 0.0, 1.0});
      add_load(vertical, 1.0, loads.col(column++));
      add_load(bridge.interpolate(s, SectionPoint{0.0, 0.0, 1.0, 0.0}), 1.0, loads.col(column++));
      add_load(bridge.interpolate(s, SectionPoint{1.0, 0.0, 0.0, 1.0}), 1.0, loads.col(column));  // w + θx
      add_load(vertical, -1.0, loads.col(column++));                                                   // θx
    }
  Eigen::MatrixXd correction(n, 0);
  if (column > 0) {
    Eigen::SimplicialLDLT<SparseMatrix> factor(K);
    if (factor.info() != Eigen::Success) throw ReductionError("the bridge's stiffness is singular (free to move)");
    const Eigen::MatrixXd deflections = factor.solve(loads);
    const auto m_dot = [&M](const auto& x, const auto& y) { return x.cwiseProduct(M).dot(y); };
    std::vector<Vector> kept;
    for (Index c = 0; c < deflections.cols(); ++c) {
      Vector x = deflections.col(c);
      const double size = std::sqrt(m_dot(x, x));
      for (int pass = 0; pass < 2; ++pass) {  // twice: classical Gram–Schmidt made stable
        x -= phi * (phi.transpose() * M.cwiseProduct(x));
        for (const Vector& y : kept) x -= m_dot(y, x) * y;
      }
      const double left = std::sqrt(m_dot(x, x));
      if (!(left > 1e-8 * size)) continue;  // already in the span of the basis
      kept.push_back(x / left);
    }
    correction.resize(n, static_cast<Index>(kept.size()));
    for (std::size_t c = 0; c < kept.size(); ++c) correction.col(static_cast<Index>(c)) = kept[c];
  }
  // Diagonalise K on the correction vectors (they are M-orthonormal and orthogonal to the
  // modes in M and K), so that every coordinate is its own oscillator. None is left when the
  // kept modes already span every load (a cutoff above the bridge's highest modes).
  if (correction.cols() > 0) {
    const Eigen::MatrixXd k_small = correction.transpose() * (K * correction);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (k_small + k_small.transpose()));
    correction = correction * eigen.eigenvectors();
    for (Index c = 0; c < correction.cols(); ++c)
      frequencies_hz_.push_back(std::sqrt(std::max(eigen.eigenvalues()[c], 0.0)) / (2 * std::numbers::pi));
  }

  basis_.resize(n, phi.cols() + correction.cols());
  basis_ << phi, correction;
  // Scale each vector to a largest nodal displacement of 1 m, a rotation counting with the
  // lever of the girder's running surface (a twist vector barely translates the axis), so
  // that each coordinate is in m and of the size of the surface's motion.
  const double lever = bridge.running_surface().offset_z;
  for (Index j = 0; j < basis_.cols(); ++j) {
    double largest = 0.0;
    for (Index i = 0; i < n; ++i)
      largest = std::max(largest, std::abs(basis_(i, j)) * (bridge.nodal_dof(i) < 3 ? 1.0 : lever));
    if (largest > 0.0) basis_.col(j) /= largest;
  }
  const Index m = basis_.cols();
  mass_.resize(m);
  Vector k(m), c(m);
  for (Index j = 0; j < m; ++j) {
    mass_[j] = M.cwiseProduct(basis_.col(j)).dot(basis_.col(j));
    k[j] = basis_.col(j).dot(K * basis_.col(j));
    c[j] = bridge.rayleigh_mass_coefficient() * mass_[j] + bridge.rayleigh_stiffness_coefficient() * k[j];
  }
  stiffness_ = SparseMatrix(k.asDiagonal());
  damping_ = SparseMatrix(c.asDiagonal());
  stiffness_.makeCompressed();
  damping_.makeCompressed();
}

void ReducedBridge::build_splines() {
  const Bridge& bridge = *bridge_;
  const int N = bridge.elements_per_span();
  const Index m = unknowns();
  const auto columns = static_cast<Index>(kChannels) * m;
  std::vector<Vector> vectors;
  for (Index j = 0; j < m; ++j) vectors.emplace_back(basis_.col(j));
  const auto dof = [&](Index j, int span, int node, int d) { return bridge.girder_dof(vectors[j], span, node, d); };

  splines_.assign(static_cast<std::size_t>(bridge.span_count() * (N + 1) * 2 * columns), 0.0);
  Eigen::MatrixXd y(N + 1, columns), second(N + 1, columns);
  Eigen::VectorXd first_slope(columns), last_slope(columns);
  for (int span = 0; span < bridge.span_count(); ++span) {
    const double h = (bridge.span_start(span + 1) - bridge.span_start(span)) / N;
    // A channel is a component in the turning section frame, e·u with e = y or z, so its slope
    // is e·u' + e'·u: the bending slope and, on a curve, (ω × e)·u, ω the frame's rotation per
    // metre (on an arc κ·cos φ·ux for the lateral, −κ·sin φ·ux for the vertical channel).
    std::array<Eigen::Vector3d, 2> turning{};  // ω in each end node's frame
    for (int end = 0; end < 2; ++end) {
      const AlignmentPoint p = bridge.alignment().at(bridge.span_start(span + end));
      turning[end] = p.frame * p.frame_rotation_rate();
    }
    const auto end_slope = [&](Index j, int end, int bending_dof, double sign, const Eigen::Vector3d& e) {
      const int node = end == 0 ? 0 : N;
      const Eigen::Vector3d u{dof(j, span, node, 0), dof(j, span, node, 1), dof(j, span, node, 2)};
      return sign * dof(j, span, node, bending_dof) + turning[end].cross(e).dot(u);
    };
    for (int c = 0; c < kChannels; ++c)
      for (Index j = 0; j < m; ++j) {
        const Index col = c * m + j;
        for (int k = 0; k <= N; ++k) y(k, col) = dof(j, span, k, kChannelDof[c]);
        // End slopes: v' = θz, w' = −θy at the end nodes, with the frame's turn; the twist's
        // end elements' slopes.
        switch (c) {
          case 0:
            first_slope[col] = end_slope(j, 0, 5, 1.0, Eigen::Vector3d::UnitY());
            last_slope[col] = end_slope(j, 1, 5, 1.0, Eigen::Vector3d::UnitY());
            break;
          case 1:
            first_slope[col] = end_slope(j, 0, 4, -1.0, Eigen::Vector3d::UnitZ());
            last_slope[col] = end_slope(j, 1, 4, -1.0, Eigen::Vector3d::UnitZ());
            break;
          default:
            first_slope[col] = (y(1, col) - y(0, col)) / h, last_slope[col] = (y(N, col) - y(N - 1, col)) / h;
        }
      }
    // Clamped cubic splines (second derivatives at the nodes): the tridiagonal system
    // h/6 Mₖ₋₁ + 2h/3 Mₖ + h/6 Mₖ₊₁ = (yₖ₊₁ − 2yₖ + yₖ₋₁)/h, ends from the slopes; Thomas'
    // algorithm, one factorisation for every column.
    std::vector<double> upper(N + 1);
    Eigen::MatrixXd rhs(N + 1, columns);
    rhs.row(0) = (y.row(1) - y.row(0)) / h - first_slope.transpose();
    for (int k = 1; k < N; ++k) rhs.row(k) = (y.row(k + 1) - 2 * y.row(k) + y.row(k - 1)) / h;
    rhs.row(N) = last_slope.transpose() - (y.row(N) - y.row(N - 1)) / h;
    double diagonal = h / 3;
    upper[0] = (h / 6) / diagonal;
    rhs.row(0) /= diagonal;
    for (int k = 1; k <= N; ++k) {
      const double sub = h / 6, main = k < N ? 2 * h / 3 : h / 3;
      diagonal = main - sub * upper[k - 1];
      upper[k] = k < N ? (h / 6) / diagonal : 0.0;
      rhs.row(k) = (rhs.row(k) - sub * rhs.row(k - 1)) / diagonal;
    }
    second.row(N) = rhs.row(N);
    for (int k = N - 1; k >= 0; --k) second.row(k) = rhs.row(k) - upper[k] * second.row(k + 1);

    for (int k = 0; k <= N; ++k) {
      double* node = &splines_[static_cast<std::size_t>((span * (N + 1) + k) * 2 * columns)];
      for (Index col = 0; col < columns; ++col) node[col] = y(k, col), node[columns + col] = second(k, col);
    }
  }
}

void ReducedBridge::surface_row(double s, const SectionPoint& point, SurfaceRow& row) const {
  StationFields fields;
  fields_at(s, fields);
  surface_row(fields, point, row);
}

void ReducedBridge::fields_at(double s, StationFields& fields) const {
  const Index m = unknowns();
  const auto size = static_cast<std::size_t>(kChannels * m);
  fields.station = s;
  fields.value.resize(size);
  fields.slope.resize(size);
  const Bridge& bridge = *bridge_;
  fields.on_bridge = s >= 0.0 && s <= bridge.length();
  if (!fields.on_bridge) return;  // the rigid approach track

  // The span whose [start, end) holds s (the bridge's end belongs to the last), as the
  // finite-element rows take it.
  int span = 0;
  while (span + 1 < bridge.span_count() && s >= bridge.span_start(span + 1)) ++span;
  const int N = bridge.elements_per_span();
  const double h = (bridge.span_start(span + 1) - bridge.span_start(span)) / N;
  const double x = (s - bridge.span_start(span)) / h;
  const int k = std::clamp(static_cast<int>(x), 0, N - 1);
  const double B = x - k, A = 1 - B;
  const double C = (A * A * A - A) * h * h / 6, D = (B * B * B - B) * h * h / 6;
  const double dA = -1 / h, dB = 1 / h, dC = -(3 * A * A - 1) * h / 6, dD = (3 * B * B - 1) * h / 6;
  const Index columns = kChannels * m;
  const double* y0 = &splines_[static_cast<std::size_t>((span * (N + 1) + k) * 2 * columns)];
  const double* m0 = y0 + columns;
  const double* y1 = y0 + 2 * columns;
  const double* m1 = y1 + columns;
  double* value = fields.value.data();
  double* slope = fields.slope.data();
  for (Index i = 0; i < columns; ++i) {
    value[i] = A * y0[i] + B * y1[i] + C * m0[i] + D * m1[i];
    slope[i] = dA * y0[i] + dB * y1[i] + dC * m0[i] + dD * m1[i];
  }
}

void ReducedBridge::surface_row(const StationFields& fields, const SectionPoint& point, SurfaceRow& row) const {
  const Index m = unknowns();
  row.support = 0;
  row.first = 0;
  if (static_cast<Index>(row.unknown.size()) != m) {
    row.unknown.resize(static_cast<std::size_t>(m));
    for (Index j = 0; j < m; ++j) row.unknown[static_cast<std::size_t>(j)] = j;
  }
  row.value.assign(static_cast<std::size_t>(m), 0.0);
  row.slope.assign(static_cast<std::size_t>(m), 0.0);
  if (!fields.on_bridge) return;  // every weight zero: the row's unknowns never change
  // d·(u + θ × r) in the section frame: d_y (uy − θx r_z) + d_z (uz + θx r_y).
  const std::array<double, kChannels> weight{point.direction_y, point.direction_z,
                                             point.direction_z * point.offset_y - point.direction_y * point.offset_z};
  double* value = row.value.data();
  double* slope = row.slope.data();
  for (int c = 0; c < kChannels; ++c) {
    const double w = weight[c];
    if (w == 0.0) continue;
    const double* field = fields.value.data() + c * m;
    const double* field_slope = fields.slope.data() + c * m;
    for (Index j = 0; j < m; ++j) value[j] += w * field[j], slope[j] += w * field_slope[j];
  }
}

SurfaceRow ReducedBridge::project(const AxisInterpolation& full) const {
  SurfaceRow row;
  const Index m = unknowns();
  row.support = 0;
  row.first = 0;
  row.unknown.resize(static_cast<std::size_t>(m));
  for (Index j = 0; j < m; ++j) row.unknown[static_cast<std::size_t>(j)] = j;
  Vector value = Vector::Zero(m), slope = Vector::Zero(m);
  for (int t = 0; t < full.count; ++t) {
    value += full.value[t] * basis_.row(full.unknown[t]).transpose();
    slope += full.slope[t] * basis_.row(full.unknown[t]).transpose();
  }
  row.value.assign(value.data(), value.data() + m);
  row.slope.assign(slope.data(), slope.data() + m);
  return row;
}

std::string ReducedBridge::unknown_name(Index j) const {
  const auto k = static_cast<std::size_t>(j);
  if (j < kept_modes_) return fmt::format("bridge mode {} ({:.4g} Hz)", j + 1, frequencies_hz_.at(k));
  return fmt::format("bridge correction {} ({:.4g} Hz)", j - kept_modes_ + 1, frequencies_hz_.at(k));
}

}  // namespace monovbi
