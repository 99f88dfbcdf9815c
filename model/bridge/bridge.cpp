#include "model/bridge/bridge.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "model/bridge/frame_element.hpp"
#include "model/bridge/modal_analysis.hpp"

namespace monovbi {

double AxisInterpolation::apply(const Vector& x) const {
  double sum = 0.0;
  for (int k = 0; k < count; ++k) sum += value[k] * x[unknown[k]];
  return sum;
}

double AxisInterpolation::apply_slope(const Vector& x) const {
  double sum = 0.0;
  for (int k = 0; k < count; ++k) sum += slope[k] * x[unknown[k]];
  return sum;
}

void SurfaceRow::assign(const AxisInterpolation& row) {
  support = row.element;
  first = -1;
  unknown.assign(row.unknown.begin(), row.unknown.begin() + row.count);
  value.assign(row.value.begin(), row.value.begin() + row.count);
  slope.assign(row.slope.begin(), row.slope.begin() + row.count);
}

namespace {
Eigen::Map<const Vector> dense(const std::vector<double>& v) { return {v.data(), static_cast<Index>(v.size())}; }
}  // namespace

double SurfaceRow::apply(const Vector& x) const {
  if (first >= 0) return dense(value).dot(x.segment(first, static_cast<Index>(value.size())));
  double sum = 0.0;
  for (std::size_t k = 0; k < unknown.size(); ++k) sum += value[k] * x[unknown[k]];
  return sum;
}

double SurfaceRow::apply_slope(const Vector& x) const {
  if (first >= 0) return dense(slope).dot(x.segment(first, static_cast<Index>(slope.size())));
  double sum = 0.0;
  for (std::size_t k = 0; k < unknown.size(); ++k) sum += slope[k] * x[unknown[k]];
  return sum;
}

void SurfaceRow::scatter(double scale, Vector& x) const {
  if (first >= 0) {
    x.segment(first, static_cast<Index>(value.size())) += scale * dense(value);
    return;
  }
  for (std::size_t k = 0; k < unknown.size(); ++k) x[unknown[k]] += scale * value[k];
}

std::pair<double, double> rayleigh_coefficients(double zeta, double omega1, double omega2) {
  // ζ(ω) = a₀/(2ω) + a₁ω/2 equal to ζ at ω₁ and ω₂.
  return {2 * zeta * omega1 * omega2 / (omega1 + omega2), 2 * zeta / (omega1 + omega2)};
}

namespace {

/// The 12×12 rotation from an element's two nodes' frames into the element frame.
Matrix12 element_rotation(const std::array<Eigen::Matrix3d, 2>& to_local) {
  Matrix12 T = Matrix12::Zero();
  for (int block = 0; block < 4; ++block) T.block<3, 3>(3 * block, 3 * block) = to_local[block / 2];
  return T;
}

Eigen::Matrix3d frame_from_rows(const Eigen::Vector3d& x, const Eigen::Vector3d& y, const Eigen::Vector3d& z) {
  Eigen::Matrix3d frame;
  frame.row(0) = x.transpose();
  frame.row(1) = y.transpose();
  frame.row(2) = z.transpose();
  return frame;
}

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& r) {
  Eigen::Matrix3d m;
  m << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return m;
}

}  // namespace

Bridge::Bridge(const BridgeSpec& spec)
    : elements_per_span_(spec.elements_per_span),
      girder_section_(spec.section),
      pier_section_(spec.supports.pier.section),
      cap_section_(spec.supports.pier.cap_section),
      outline_(spec.outline) {
  if (!(outline_.width > 0.0) || !(outline_.depth > 0.0))
    throw std::invalid_argument("the girder's width and depth must be positive");
  if (spec.spans.empty()) throw std::invalid_argument("a bridge needs at least one span");
  span_start_.push_back(0.0);
  for (double L : spec.spans) span_start_.push_back(span_start_.back() + L);
  alignment_ = spec.alignment ? spec.alignment : std::make_shared<const Alignment>(Alignment::straight(length()));
  if (alignment_->length() < length() - Alignment::station_tolerance)
    throw std::invalid_argument(fmt::format("the alignment ({} m) is shorter than the bridge ({} m)",
                                            alignment_->length(), length()));
  build_girder(spec);
  if (spec.supports.piers) build_piers(spec);
  build_constraints(spec);
  list_support_sites();
  assemble();
  fit_rayleigh(spec);
}

int Bridge::add_element(int a, int b, const SectionProperties* section, const Eigen::Vector3d& up, double start,
                        double length) {
  const Eigen::Vector3d chord = nodes_[b].position - nodes_[a].position;
  const Eigen::Vector3d x = chord.normalized();
  // The element's z: the given up direction, made normal to the axis.
  const Eigen::Vector3d z = (up - up.dot(x) * x).normalized();
  Element element{a, b, section, start, length, chord.norm(), frame_from_rows(x, z.cross(x), z), {}};
  element.to_local = {element.frame * nodes_[a].frame.transpose(), element.frame * nodes_[b].frame.transpose()};
  elements_.push_back(element);
  return static_cast<int>(elements_.size()) - 1;
}

void Bridge::build_girder(const BridgeSpec& spec) {
  // Each span has its own nodes (simply supported spans share no DOF), numbered in travel
  // order so that the unknowns of an element are close together (banded tangent). Nodes
  // lie on the centroid axis; elements are its chords.
  for (int span = 0; span < span_count(); ++span) {
    const double h = spec.spans[span] / elements_per_span_;
    for (int n = 0; n <= elements_per_span_; ++n) {
      const AlignmentPoint p = alignment_->at(span_start_[span] + n * h);
      nodes_.push_back({p.position, p.frame, 0});
    }
  }
  for (int span = 0; span < span_count(); ++span) {
    const double h = spec.spans[span] / elements_per_span_;
    for (int e = 0; e < elements_per_span_; ++e) {
      const int a = girder_node(span, e);
      const Eigen::Vector3d up = nodes_[a].frame.row(2).transpose() + nodes_[a + 1].frame.row(2).transpose();
      Element& element = elements_[add_element(a, a + 1, &girder_section_, up, span_start_[span] + e * h, h)];
      // N_a N_bᵀ: the second node's frame components in the first's.
      const Eigen::AngleAxisd turn(nodes_[a].frame * nodes_[a + 1].frame.transpose());
      element.turn_axis = turn.axis(), element.turn_angle = turn.angle();
    }
  }
  girder_elements_ = static_cast<int>(elements_.size());
}

void Bridge::build_piers(const BridgeSpec& spec) {
  const PierSpec& pier = spec.supports.pier;
  if (!(pier.height > 0.0) || pier.elements < 1)
    throw std::invalid_argument("a pier needs a positive height and at least one element");
  const Eigen::Vector3d Z = Eigen::Vector3d::UnitZ();
  for (int line = 1; line < span_count(); ++line) {
    // The bearing seat: below the girder end's centroid along its (canted) up direction.
    const int girder_end = girder_node(line - 1, elements_per_span_);
    const Eigen::Vector3d seat =
        nodes_[girder_end].position - spec.supports.bearing_offset * nodes_[girder_end].frame.row(2).transpose();
    const Eigen::Vector3d along = nodes_[girder_end].frame.row(0).transpose();
    const Eigen::Vector3d tangent = (along - along.dot(Z) * Z).normalized();
    const Eigen::Matrix3d level = frame_from_rows(tangent, Z.cross(tangent), Z);
    // Column from the base (first node, fixed) up to the seat (last node, the master).
    const int base = static_cast<int>(nodes_.size());
    for (int k = 0; k <= pier.elements; ++k)
      nodes_.push_back({seat - pier.height * (1.0 - double(k) / pier.elements) * Z, level, line});
    for (int k = 0; k < pier.elements; ++k)
      add_element(base + k, base + k + 1, &pier_section_, Z.cross(tangent), 0.0, pier.height / pier.elements);
    const int top = base + pier.elements;
    SupportNodes& sensors = support_nodes_.emplace_back();
    sensors.top = top;
    if (pier.cap_length > 0.0) {
      sensors.cap_outside = top + pier.cap_elements;  // the +y side is built first
      sensors.cap_inside = top + 2 * pier.cap_elements;
      for (double side : {1.0, -1.0}) {
        int previous = top;
        for (int k = 1; k <= pier.cap_elements; ++k) {
          const double reach = side * 0.5 * pier.cap_length * k / pier.cap_elements;
          nodes_.push_back({seat + reach * level.row(1).transpose(), level, line});
          const int node = static_cast<int>(nodes_.size()) - 1;
          add_element(previous, node, &cap_section_, Z, 0.0, 0.5 * pier.cap_length / pier.cap_elements);
          previous = node;
        }
      }
    }
    // Both girder ends on this line hang on the seat through their bearings.
    for (int span : {line - 1, line}) {
      const int end = span == line - 1 ? girder_node(span, elements_per_span_) : girder_node(span, 0);
      const BearingType type = span == line - 1 ? spec.supports.span_end : spec.supports.span_start;
      Tie tie{end, top, {type == BearingType::fixed, true, true, true, false, false},
              nodes_[end].position - nodes_[top].position};
      ties_.push_back(tie);
    }
  }
}

void Bridge::build_constraints(const BridgeSpec& spec) {
  const std::size_t full = nodes_.size() * kDofsPerNode;
  fixed_.assign(full, false);
  std::vector<const Tie*> tie_of(nodes_.size(), nullptr);
  for (const Tie& tie : ties_) tie_of[tie.slave] = &tie;
  // Rigid supports: every girder end without a tie, in its own frame, as its bearing says.
  for (int span = 0; span < span_count(); ++span)
    for (int end : {0, 1}) {
      const int node = girder_node(span, end == 0 ? 0 : elements_per_span_);
      if (tie_of[node]) continue;
      const BearingType type = end == 0 ? spec.supports.span_start : spec.supports.span_end;
      for (int dof : {kUy, kUz, kRx}) fixed_[node * kDofsPerNode + dof] = true;
      if (type == BearingType::fixed) fixed_[node * kDofsPerNode + kUx] = true;
    }
  // With both ends of a span on expansion bearings it would float: fix the first end.
  for (int span = 0; span < span_count(); ++span) {
    const int node = girder_node(span, 0), last = girder_node(span, elements_per_span_);
    const bool start_free = !fixed_[node * kDofsPerNode + kUx] && !(tie_of[node] && tie_of[node]->tied[kUx]);
    const bool end_free = !fixed_[last * kDofsPerNode + kUx] && !(tie_of[last] && tie_of[last]->tied[kUx]);
    if (start_free && end_free)
      throw std::invalid_argument(fmt::format("span {} has expansion bearings at both ends: nothing holds it "
                                              "longitudinally", span + 1));
  }
  // Pier bases are fixed.
  for (std::size_t n = 0; n < nodes_.size(); ++n)
    if (nodes_[n].pier_line > 0 && (n == 0 || nodes_[n - 1].pier_line != nodes_[n].pier_line))
      for (int dof = 0; dof < kDofsPerNode; ++dof) fixed_[n * kDofsPerNode + dof] = true;

  // Unknowns: every DOF neither fixed nor tied, node by node.
  std::vector<Index> unknown_of(full, -1);
  for (std::size_t n = 0; n < nodes_.size(); ++n)
    for (int dof = 0; dof < kDofsPerNode; ++dof) {
      const std::size_t i = n * kDofsPerNode + dof;
      if (fixed_[i] || (tie_of[n] && tie_of[n]->tied[dof])) continue;
      unknown_of[i] = static_cast<Index>(dof_of_unknown_.size());
      dof_of_unknown_.emplace_back(static_cast<int>(n), dof);
    }
  // u_full = T u: identity for unknowns; a tied DOF follows its master rigidly,
  // u_s = u_m + θ_m × r and θ_s = θ_m, in global components, then in the slave's frame.
  std::vector<Triplet> entries;
  for (std::size_t i = 0; i < full; ++i)
    if (unknown_of[i] >= 0) entries.emplace_back(static_cast<Index>(i), unknown_of[i], 1.0);
  for (const Tie& tie : ties_) {
    const Eigen::Matrix3d Rs = nodes_[tie.slave].frame, Rm = nodes_[tie.master].frame;
    const Eigen::Matrix3d translation = Rs * Rm.transpose();
    const Eigen::Matrix3d from_rotation = -Rs * cross_matrix(tie.offset) * Rm.transpose();
    for (int dof = 0; dof < kDofsPerNode; ++dof) {
      if (!tie.tied[dof]) continue;
      const Index row = static_cast<Index>(tie.slave) * kDofsPerNode + dof;
      for (int j = 0; j < 3; ++j) {
        const double by_translation = dof < 3 ? translation(dof, j) : 0.0;
        const double by_rotation = dof < 3 ? from_rotation(dof, j) : translation(dof - 3, j);
        const Index master_t = unknown_of[tie.master * kDofsPerNode + j];
        const Index master_r = unknown_of[tie.master * kDofsPerNode + 3 + j];
        if (master_t >= 0 && by_translation != 0.0) entries.emplace_back(row, master_t, by_translation);
        if (master_r >= 0 && by_rotation != 0.0) entries.emplace_back(row, master_r, by_rotation);
      }
    }
  }
  transformation_.resize(static_cast<Index>(full), static_cast<Index>(dof_of_unknown_.size()));
  transformation_.setFromTriplets(entries.begin(), entries.end());
  transformation_.makeCompressed();
  transformation_rows_ = transformation_;
}

void Bridge::assemble() {
  const auto full = static_cast<Index>(nodes_.size() * kDofsPerNode);
  Vector& full_mass = full_mass_;
  full_mass = Vector::Zero(full);
  std::vector<Triplet> triplets;
  triplets.reserve(elements_.size() * 144);
  for (const Element& element : elements_) {
    const Matrix12 T = element_rotation(element.to_local);
    const Matrix12 k = T.transpose() * local_stiffness(*element.section, element.chord) * T;
    // Lumped in each node's own frame, so that M stays diagonal on a curve.
    const auto m = lumped_nodal_mass(*element.section, element.length);
    const std::array<int, 2> node{element.first_node, element.second_node};
    for (int a = 0; a < 12; ++a) {
      const Index ia = node[a / 6] * kDofsPerNode + a % 6;
      full_mass[ia] += m[a % 6];
      for (int b = 0; b < 12; ++b)
        if (k(a, b) != 0.0) triplets.emplace_back(ia, node[b / 6] * kDofsPerNode + b % 6, k(a, b));
    }
  }
  full_stiffness_.resize(full, full);
  full_stiffness_.setFromTriplets(triplets.begin(), triplets.end());
  full_stiffness_.makeCompressed();
  const SparseMatrix& T = transformation_;
  stiffness_ = SparseMatrix(T.transpose()) * full_stiffness_ * T;
  stiffness_.makeCompressed();
  // Tᵀ M T keeps the diagonal: a tied end's mass joins its master's DOFs (with m r² on the
  // rotations); the off-diagonal m·r coupling is lumped away (docs/theory.md).
  mass_ = T.transpose().cwiseAbs2() * full_mass;
}

namespace {

// The Rayleigh fit's search: the lowest 24 modes, then 48, 96, ... up to this many.
constexpr int kFirstFitModes = 24;
constexpr int kMaxFitModes = 768;

// The first vertical and first lateral girder modes (Hz). Below them a long viaduct has a
// pier mode or two per pier and more lateral ones, so the search widens until it meets both.
std::array<double, 2> first_girder_frequencies(const Bridge& bridge) {
  LowestModes lowest(bridge);
  for (int count = kFirstFitModes;; count = std::min(2 * count, kMaxFitModes)) {
    const std::vector<Mode> modes = lowest.lowest(count);
    auto first_of = [&](ModeKind kind) -> std::optional<double> {
      for (const Mode& mode : modes)
        if (mode.kind == kind) return mode.frequency_hz;
      return std::nullopt;
    };
    const auto vertical = first_of(ModeKind::vertical), lateral = first_of(ModeKind::lateral);
    if (vertical && lateral) return {*vertical, *lateral};
    if (count == kMaxFitModes || std::ssize(modes) < count)
      throw ModeLimitError(fmt::format(
          "Rayleigh damping: no {} girder mode among the lowest {} modes (the search's limit); "
          "set bridge.damping.frequencies = [f_vertical, f_lateral] in Hz",
          to_string(vertical ? ModeKind::lateral : ModeKind::vertical), modes.size()));
  }
}

}  // namespace

void Bridge::fit_rayleigh(const BridgeSpec& spec) {
  if (spec.damping_frequencies) {
    damping_hz_ = *spec.damping_frequencies;
  } else if (spec.damping_ratio > 0.0) {
    damping_hz_ = first_girder_frequencies(*this);
  }
  if (spec.damping_ratio > 0.0) {
    constexpr double two_pi = 2 * std::numbers::pi;
    std::tie(rayleigh_a0_, rayleigh_a1_) =
        rayleigh_coefficients(spec.damping_ratio, two_pi * damping_hz_[0], two_pi * damping_hz_[1]);
  }
  // C keeps K's pattern (and M's diagonal) even when undamped, so that the tangent's
  // pattern does not depend on the damping ratio.
  SparseMatrix mass_matrix(unknowns(), unknowns());
  mass_matrix.setIdentity();
  mass_matrix = mass_matrix * mass_.asDiagonal();
  damping_ = rayleigh_a0_ * mass_matrix + rayleigh_a1_ * stiffness_;
  damping_.makeCompressed();
}

int Bridge::element_at(double s) const {
  if (!(s >= 0.0 && s <= length())) return -1;
  // The span whose interval [start, end) holds s; the bridge end belongs to the last span.
  int span = 0;
  while (span + 1 < span_count() && s >= span_start_[span + 1]) ++span;
  const double h = (span_start_[span + 1] - span_start_[span]) / elements_per_span_;
  const int local = std::min(static_cast<int>((s - span_start_[span]) / h), elements_per_span_ - 1);
  return span * elements_per_span_ + local;
}

AxisInterpolation Bridge::interpolate(double s, AxisDirection direction) const {
  if (element_at(s) < 0) return {};
  return interpolate(s, axis_point(s, direction));
}

SectionPoint Bridge::axis_point(double s, AxisDirection direction) const {
  if (element_at(s) < 0) return {};
  const Eigen::Matrix3d frame = alignment_->at(s).frame;
  // Up, or level lateral (to the left of the tangent): both normal to a track without grade.
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d global =
      direction == AxisDirection::vertical ? up : up.cross(frame.row(0).transpose()).normalized();
  const Eigen::Vector3d local = frame * global;
  return SectionPoint{0.0, 0.0, local.y(), local.z()};
}

Eigen::Matrix3d Bridge::section_axes(const Element& element, double xi) {
  // The frame at ξ is the first node's turned by ξ·angle about the fixed axis.
  if (element.turn_angle == 0.0) return element.to_local[0];
  return element.to_local[0] * Eigen::AngleAxisd(xi * element.turn_angle, element.turn_axis).toRotationMatrix();
}

Bridge::NodalReading Bridge::nodal_reading(double s, const SectionPoint& point) const {
  NodalReading reading;
  reading.element = element_at(s);
  if (reading.element < 0) return reading;
  const Element& element = elements_[reading.element];
  local_reading(reading.element, std::clamp((s - element.start) / element.length, 0.0, 1.0), point, reading);
  // Into the nodes' frames through Tᵀ, T block diagonal (one rotation per node for its
  // translations and its rotations): four 3×3 products, not a 12×12 one (this function is a
  // quarter of a staggered run's time).
  for (int b = 0; b < 4; ++b) {
    const Eigen::Matrix3d& to_local = element.to_local[b / 2];
    reading.value.segment<3>(3 * b) = to_local.transpose() * reading.value.segment<3>(3 * b).eval();
    reading.slope.segment<3>(3 * b) = to_local.transpose() * reading.slope.segment<3>(3 * b).eval();
  }
  return reading;
}

void Bridge::local_reading(int e, double xi, const SectionPoint& point, NodalReading& reading) const {
  const Element& element = elements_[e];
  reading.element = e;
  const HermiteShape shape = hermite_shape(xi, element.chord);
  const std::array<double, 4> curvature = hermite_curvature(xi, element.chord);
  const double to_station = element.chord / element.length;  // d(chord coordinate)/ds

  // The point's direction d and offset r, turned from the section frame into the chord's: a
  // tyre pushes along the curve's normal and acts on the curved section, wherever it stands
  // on the element. The reading is d·(u + θ × r), with v' = θz, w' = −θy:
  //   d_x u + d_y v + d_z w + (d_y r_x − d_x r_y) v' + (d_z r_x − d_x r_z) w' + (d_z r_y − d_y r_z) θx,
  // and its slope along the station holds d'·(u + θ × r) + d·(θ × r') as well: d and r turn
  // with the curve.
  const Eigen::Matrix3d axes = section_axes(element, xi);
  const Eigen::Vector3d omega = section_turn_rate(element);
  const Eigen::Vector3d direction{point.direction_x, point.direction_y, point.direction_z};
  const Eigen::Vector3d offset{0.0, point.offset_y, point.offset_z};
  const Eigen::Vector3d d = axes * direction, d_rate = axes * omega.cross(direction);
  const Eigen::Vector3d r = axes * offset, r_rate = axes * omega.cross(offset);
  struct Weights {
    double u, v, w, v_slope, w_slope, twist;
  };
  // The weights of d·(u + θ × r), the translations' only when `translations`.
  const auto weights = [](const Eigen::Vector3d& dir, const Eigen::Vector3d& at, bool translations) {
    const double t = translations ? 1.0 : 0.0;
    return Weights{t * dir.x(),
                   t * dir.y(),
                   t * dir.z(),
                   dir.y() * at.x() - dir.x() * at.y(),
                   dir.z() * at.x() - dir.x() * at.z(),
                   dir.z() * at.y() - dir.y() * at.z()};
  };
  const Weights on = weights(d, r, true);
  const Weights rate_d = weights(d_rate, r, true), rate_r = weights(d, r_rate, false);
  const Weights rate{rate_d.u,
                     rate_d.v,
                     rate_d.w,
                     rate_d.v_slope + rate_r.v_slope,
                     rate_d.w_slope + rate_r.w_slope,
                     rate_d.twist + rate_r.twist};

  Eigen::Matrix<double, 12, 1>&value = reading.value, &slope = reading.slope;  // written in place: a hot path
  value.setZero(), slope.setZero();
  const std::array<int, 4> lateral{kUy, kRz, 6 + kUy, 6 + kRz}, vertical{kUz, kRy, 6 + kUz, 6 + kRy};
  const std::array<double, 4> vertical_sign{1.0, -1.0, 1.0, -1.0};
  for (int k = 0; k < 4; ++k) {
    const double N = shape.value[k], dN = shape.slope[k], ddN = curvature[k];
    value[lateral[k]] += on.v * N + on.v_slope * dN;
    slope[lateral[k]] += (on.v * dN + on.v_slope * ddN) * to_station + rate.v * N + rate.v_slope * dN;
    value[vertical[k]] += vertical_sign[k] * (on.w * N + on.w_slope * dN);
    slope[vertical[k]] +=
        vertical_sign[k] * ((on.w * dN + on.w_slope * ddN) * to_station + rate.w * N + rate.w_slope * dN);
  }
  const std::array<double, 2> linear{1 - xi, xi}, linear_slope{-1 / element.length, 1 / element.length};
  for (int end = 0; end < 2; ++end) {
    value[6 * end + kRx] += on.twist * linear[end];
    slope[6 * end + kRx] += on.twist * linear_slope[end] + rate.twist * linear[end];
    value[6 * end + kUx] += on.u * linear[end];
    slope[6 * end + kUx] += on.u * linear_slope[end] + rate.u * linear[end];
  }
  // A DOF takes part when its weight is not identically zero over the element, so that the
  // set of unknowns (the tangent's pattern) depends only on the element: on a turning
  // element every direction has every component somewhere along it.
  if (element.turn_angle != 0.0) return reading.used.fill(true);
  const bool lateral_used = on.v != 0.0 || on.v_slope != 0.0, vertical_used = on.w != 0.0 || on.w_slope != 0.0;
  reading.used = {on.u != 0.0, lateral_used, vertical_used, on.twist != 0.0, vertical_used, lateral_used};
}

AxisInterpolation Bridge::interpolate(double s, const SectionPoint& point) const {
  AxisInterpolation row;
  const NodalReading reading = nodal_reading(s, point);
  row.element = reading.element;
  if (row.element < 0) return row;
  const Element& element = elements_[row.element];
  const Eigen::Matrix<double, 12, 1>&node_value = reading.value, &node_slope = reading.slope;
  const std::array<bool, 6>& used = reading.used;
  const std::array<int, 2> node{element.first_node, element.second_node};
  auto add = [&row](Index unknown, double v, double sl) {
    for (int k = 0; k < row.count; ++k)
      if (row.unknown[k] == unknown) {
        row.value[k] += v, row.slope[k] += sl;
        return;
      }
    row.unknown[row.count] = unknown, row.value[row.count] = v, row.slope[row.count] = sl;
    ++row.count;
  };
  for (int j = 0; j < 12; ++j) {
    bool takes_part = false;
    const Eigen::Matrix3d& to_local = element.to_local[j / 6];  // T's block holding column j
    for (int i = 3 * (j / 3); i < 3 * (j / 3) + 3; ++i) takes_part |= used[i % 6] && to_local(i % 3, j % 3) != 0.0;
    if (!takes_part) continue;
    // Through u_full = T u: a free DOF is itself, a tied one its master's combination, a
    // fixed one nothing.
    const Index full = static_cast<Index>(node[j / 6]) * kDofsPerNode + j % 6;
    for (decltype(transformation_rows_)::InnerIterator it(transformation_rows_, full); it; ++it)
      add(it.col(), node_value[j] * it.value(), node_slope[j] * it.value());
  }
  return row;
}

SectionPoint Bridge::running_surface() const { return {0.0, 0.5 * outline_.depth, 0.0, 1.0}; }

SectionPoint Bridge::side_surface(Side side, double below_top) const {
  if (!(below_top >= 0.0 && below_top <= outline_.depth))
    throw std::invalid_argument(fmt::format("a side-surface point {} m below the top lies outside the {} m deep girder",
                                            below_top, outline_.depth));
  const double outward = side == Side::left ? 1.0 : -1.0;
  return {outward * 0.5 * outline_.width, 0.5 * outline_.depth - below_top, outward, 0.0};
}

std::string Bridge::unknown_name(Index i) const {
  static constexpr const char* names[] = {"ux", "uy", "uz", "rx", "ry", "rz"};
  const auto [node, dof] = dof_of_unknown_.at(static_cast<std::size_t>(i));
  const int line = nodes_[node].pier_line;
  if (line > 0) {
    int first = node;
    while (first > 0 && nodes_[first - 1].pier_line == line) --first;
    return fmt::format("pier{} node {} {}", line, node - first, names[dof]);
  }
  const int nodes_per_span = elements_per_span_ + 1;
  return fmt::format("bridge span{} node {} {}", node / nodes_per_span + 1, node % nodes_per_span, names[dof]);
}

int Bridge::nodal_dof(Index i) const { return dof_of_unknown_.at(static_cast<std::size_t>(i)).second; }

bool Bridge::is_substructure(Index i) const {
  return nodes_[dof_of_unknown_.at(static_cast<std::size_t>(i)).first].pier_line > 0;
}

AxisInterpolation Bridge::support_reading(int line, SupportLocation where, const Eigen::Vector3d& offset,
                                         const Eigen::Vector3d& direction) const {
  if (line < 1 || line > static_cast<int>(support_nodes_.size()))
    throw std::invalid_argument(fmt::format("support line {}: the bridge has {} pier(s)", line, support_nodes_.size()));
  const SupportNodes& nodes = support_nodes_[static_cast<std::size_t>(line - 1)];
  const int node = where == SupportLocation::pier_top          ? nodes.top
                   : where == SupportLocation::cap_end_outside ? nodes.cap_outside
                                                               : nodes.cap_inside;
  if (node < 0) throw std::invalid_argument(fmt::format("support line {}: the pier has no cap beam", line));
  // d·(u + θ × r) = d·u + θ·(r × d), in the node's frame (the pier's level frame).
  Eigen::Matrix<double, 6, 1> weight;
  weight << direction, offset.cross(direction);
  AxisInterpolation row;
  for (int dof = 0; dof < kDofsPerNode; ++dof) {
    if (weight[dof] == 0.0) continue;
    const Index full = static_cast<Index>(node) * kDofsPerNode + dof;
    for (decltype(transformation_rows_)::InnerIterator it(transformation_rows_, full); it; ++it) {
      row.unknown[row.count] = it.col(), row.value[row.count] = weight[dof] * it.value();
      ++row.count;
    }
  }
  return row;
}

void Bridge::list_support_sites() {
  const Eigen::Vector3d Z = Eigen::Vector3d::UnitZ();
  const auto level_at = [&](int node) {
    const Eigen::Vector3d along = nodes_[node].frame.row(0).transpose();
    const Eigen::Vector3d tangent = (along - along.dot(Z) * Z).normalized();
    return frame_from_rows(tangent, Z.cross(tangent), Z);
  };
  for (int span = 0; span < span_count(); ++span)
    for (bool end : {false, true}) {
      SupportSite site{SupportSite::Kind::bearing, span, end, 0, girder_node(span, end ? elements_per_span_ : 0)};
      for (int dof = 0; dof < kDofsPerNode; ++dof) site.held[dof] = fixed_[site.node * kDofsPerNode + dof];
      for (const Tie& tie : ties_)
        if (tie.slave == site.node) site.held = tie.tied;
      site.level = level_at(site.node);
      support_sites_.push_back(site);
    }
  for (std::size_t n = 0; n < nodes_.size(); ++n)
    if (nodes_[n].pier_line > 0 && (n == 0 || nodes_[n - 1].pier_line != nodes_[n].pier_line)) {
      SupportSite site{SupportSite::Kind::pier_base, -1, false, nodes_[n].pier_line, static_cast<int>(n)};
      site.held.fill(true);
      site.level = nodes_[n].frame;  // a pier's nodes carry its level frame
      support_sites_.push_back(site);
    }
}

void Bridge::add_nodal_load(double s, const SectionPoint& point, double along, double turning, Vector& f_full) const {
  const NodalReading reading = nodal_reading(s, point);
  if (reading.element < 0) return;
  const Element& element = elements_[reading.element];
  const std::array<int, 2> node{element.first_node, element.second_node};
  // The load's virtual work along·δ(value) + turning·δ(slope) on the nodal DOFs.
  for (int j = 0; j < 12; ++j)
    f_full[static_cast<Index>(node[j / 6]) * kDofsPerNode + j % 6] += along * reading.value[j] + turning * reading.slope[j];
}

SupportReaction Bridge::reaction(const SupportSite& site, const Vector& u_full, const Vector& v_full,
                                 const Vector& a_full, const Vector& f_full) const {
  // The node's equilibrium M a + C v + K u = f + R, with C = a₀M + a₁K as on the unknowns;
  // K is symmetric, so its row is its column.
  Eigen::Matrix<double, 6, 1> local;
  for (int dof = 0; dof < kDofsPerNode; ++dof) {
    const Index i = static_cast<Index>(site.node) * kDofsPerNode + dof;
    if (!site.held[dof]) {
      local[dof] = 0.0;
      continue;
    }
    double elastic = 0.0;
    for (SparseMatrix::InnerIterator it(full_stiffness_, i); it; ++it)
      elastic += it.value() * (u_full[it.row()] + rayleigh_a1_ * v_full[it.row()]);
    local[dof] = full_mass_[i] * (a_full[i] + rayleigh_a0_ * v_full[i]) + elastic - f_full[i];
  }
  const Eigen::Matrix3d to_level = site.level * nodes_[site.node].frame.transpose();
  return {to_level * local.head<3>(), to_level * local.tail<3>()};
}

SectionForces Bridge::section_forces(int span, double at, const Vector& u_full, const Vector& v_full,
                                    const std::vector<GirderLoad>& loads) const {
  if (span < 0 || span >= span_count() || !(at >= 0.0 && at <= 1.0))
    throw std::invalid_argument(fmt::format("no girder section at span {}, fraction {}", span + 1, at));
  const int local = std::min(static_cast<int>(at * elements_per_span_), elements_per_span_ - 1);
  const int e = span * elements_per_span_ + local;
  const Element& element = elements_[e];
  const double xi = std::clamp(at * elements_per_span_ - local, 0.0, 1.0);
  const std::array<int, 2> node{element.first_node, element.second_node};
  // The element's end forces in its own frame: what its nodes exert on it.
  Eigen::Matrix<double, 12, 1> deformation;
  for (int b = 0; b < 4; ++b) {
    const Index first = static_cast<Index>(node[b / 2]) * kDofsPerNode + 3 * (b % 2);
    deformation.segment<3>(3 * b) =
        element.to_local[b / 2] * (u_full.segment<3>(first) + rayleigh_a1_ * v_full.segment<3>(first));
  }
  const Eigen::Matrix<double, 12, 1> end = local_stiffness(*element.section, element.chord) * deformation;
  Eigen::Vector3d node_force = end.head<3>(), node_moment = end.segment<3>(3);
  const Eigen::Vector3d section{xi * element.chord, 0.0, 0.0};
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();  // loads behind, about the section
  NodalReading reading;
  for (const GirderLoad& load : loads) {
    if (element_at(load.station) != e) continue;
    const double xi_load = std::clamp((load.station - element.start) / element.length, 0.0, 1.0);
    // The load's consistent share at the first node is not an end force: the element carries it.
    local_reading(e, xi_load, load.point, reading);
    node_force -= load.along * reading.value.head<3>() + load.turning * reading.slope.head<3>();
    node_moment -= load.along * reading.value.segment<3>(3) + load.turning * reading.slope.segment<3>(3);
    if (xi_load > xi + 1e-9) continue;  // a load at the section (to round-off) is behind it
    // Behind the section: its resultant, from its virtual work on the element's rigid
    // motions — a force along the direction at the point, a moment from the slope term
    // (the slope of d·(t + ω × x) is d'·(t + ω × x) + d·(ω × x') along the station).
    const Eigen::Matrix3d axes = section_axes(element, xi_load);
    const Eigen::Vector3d direction{load.point.direction_x, load.point.direction_y, load.point.direction_z};
    const Eigen::Vector3d d = axes * direction, d_rate = axes * section_turn_rate(element).cross(direction);
    const Eigen::Vector3d at_point =
        Eigen::Vector3d{xi_load * element.chord, 0.0, 0.0} + axes * Eigen::Vector3d{0.0, load.point.offset_y, load.point.offset_z};
    const Eigen::Vector3d turning_axis = Eigen::Vector3d::UnitX().cross(d) * (element.chord / element.length);
    const Eigen::Vector3d load_force = load.along * d + load.turning * d_rate;
    force += load_force;
    moment += (at_point - section).cross(load_force) + load.turning * turning_axis;
  }
  force += node_force;
  moment += node_moment + (-section).cross(node_force);
  // The part behind the section is in equilibrium under these and the section's forces,
  // given in the section frame (the element's turned back by the curve at the section).
  const Eigen::Matrix3d axes = section_axes(element, xi);
  return {-(axes.transpose() * force), -(axes.transpose() * moment)};
}

Eigen::Vector3d Bridge::resultant(const Vector& f_full) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (std::size_t n = 0; n < nodes_.size(); ++n)
    total += nodes_[n].frame.transpose() * f_full.segment<3>(static_cast<Index>(n * kDofsPerNode));
  return total;
}

Vector Bridge::self_weight_load(double gravity) const {
  Vector f = Vector::Zero(full_dofs());
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const auto i = static_cast<Index>(n * kDofsPerNode);
    // −m g Z in the node's frame, on each translation's own lumped mass (all equal).
    f.segment<3>(i) = -gravity * full_mass_[i] * nodes_[n].frame.col(2);
  }
  return f;
}

Vector Bridge::self_weight_state(double gravity) const {
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(stiffness_);
  if (ldlt.info() != Eigen::Success) throw std::runtime_error("the bridge's stiffness is singular: no static state");
  const SparseMatrix Tt = transformation_.transpose();
  return ldlt.solve(Tt * self_weight_load(gravity));
}

double Bridge::girder_dof(const Vector& u, int span, int node, int dof) const {
  const Index full = static_cast<Index>(girder_node(span, node)) * kDofsPerNode + dof;
  double value = 0.0;
  for (decltype(transformation_rows_)::InnerIterator it(transformation_rows_, full); it; ++it)
    value += it.value() * u[it.col()];
  return value;
}

}  // namespace monovbi
