#include "model/coupled_system.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace monovbi {

namespace {

SparseMatrix block_diagonal(const SparseMatrix& a, const SparseMatrix& b) {
  const Index n = a.rows() + b.rows();
  std::vector<Triplet> triplets;
  triplets.reserve(static_cast<std::size_t>(a.nonZeros() + b.nonZeros()));
  for (Index j = 0; j < a.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) triplets.emplace_back(it.row(), it.col(), it.value());
  for (Index j = 0; j < b.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(b, j); it; ++it)
      triplets.emplace_back(a.rows() + it.row(), a.rows() + it.col(), it.value());
  SparseMatrix m(n, n);
  m.setFromTriplets(triplets.begin(), triplets.end());
  m.makeCompressed();
  return m;
}

SparseMatrix diagonal_matrix(const Vector& d) {
  SparseMatrix m(d.size(), d.size());
  m.reserve(Eigen::VectorX<Index>::Constant(d.size(), 1));
  for (Index i = 0; i < d.size(); ++i) m.insert(i, i) = d[i];
  m.makeCompressed();
  return m;
}

/// The girder axis' lateral displacement: its slope is the rotation about the surface
/// normal that a rolling tyre's aligning torque works on.
constexpr SectionPoint kAxisLateral{0.0, 0.0, 1.0, 0.0};

/// sum + Σ weight·x[first + index]: a travel (or its rate) over the vehicle's unknowns.
double weighted_sum(const std::vector<std::pair<Index, double>>& weights, const Vector& x, Index first,
                    double sum = 0.0) {
  for (auto [i, w] : weights) sum += w * x[first + i];
  return sum;
}

/// A curving body's unknowns from its first: [y, z, roll, pitch, yaw].
namespace curving_dof {
constexpr Index y = 0, z = 1, roll = 2, pitch = 3, yaw = 4;
}

SparseMatrix sized(const SparseMatrix& m, Index n) {
  if (m.rows() == n && m.cols() == n) return m;
  SparseMatrix empty(n, n);
  return empty;
}

}  // namespace

CoupledSystem::CoupledSystem(std::shared_ptr<const Bridge> bridge, VehicleModel vehicle, bool rigid_bridge,
                             std::shared_ptr<const TrackIrregularity> irregularity,
                             std::shared_ptr<const ReducedBridge> reduced)
    : bridge_(std::move(bridge)),
      reduced_(std::move(reduced)),
      vehicle_(std::move(vehicle)),
      rigid_bridge_(rigid_bridge),
      irregularity_(irregularity && !irregularity->is_smooth() ? std::move(irregularity) : nullptr) {
  if (reduced_ && &reduced_->bridge() != bridge_.get())
    throw std::invalid_argument("the reduced bridge is a reduction of another bridge");
  bridge_unknowns_ = reduced_ ? reduced_->unknowns() : bridge_->unknowns();
  assemble_structure();
  place_contacts();  // before the vehicle's coupling: the laws read the contacts' modes
  place_rolling_patches();
  find_longitudinal_contacts();
  assemble_vehicle_coupling();
  list_coupled_vehicle_unknowns();
  const Index nb = bridge_unknowns_, nv = vehicle_.unknowns();
  subsystems_.push_back({"bridge", 0, nb});  // kBridgePart
  if (nv > 0) subsystems_.push_back({"vehicles", nb, nb + nv});  // kVehiclesPart
}

void CoupledSystem::assemble_structure() {
  const Index nb = bridge_unknowns_, nv = vehicle_.unknowns();
  mass_.resize(nb + nv);
  mass_ << (reduced_ ? reduced_->mass() : bridge_->mass()), vehicle_.mass;
  mass_matrix_ = diagonal_matrix(mass_);
  stiffness_ = block_diagonal(reduced_ ? reduced_->stiffness() : bridge_->stiffness(), sized(vehicle_.stiffness, nv));
  damping_ = block_diagonal(reduced_ ? reduced_->damping() : bridge_->damping(), sized(vehicle_.damping, nv));
}

void CoupledSystem::place_contacts() {
  using Kind = ContactSurface::Kind;
  for (const ContactPoint& contact : vehicle_.contacts) {
    const ContactSurface& surface = contact.surface;
    SectionPoint point = surface.kind == Kind::running        ? bridge_->running_surface()
                         : surface.kind == Kind::axis_vertical ? SectionPoint{}
                                                               : bridge_->side_surface(surface.side, surface.below_top);
    if (surface.kind == Kind::running) point.offset_y = surface.across;
    section_points_.push_back(point);
  }
  lifted_.assign(vehicle_.contacts.size(), 0);
  for (std::size_t k = 0; k < vehicle_.contacts.size(); ++k)
    if (vehicle_.contacts[k].unilateral && is_stiff(k)) unilateral_.push_back(k);
}

void CoupledSystem::place_rolling_patches() {
  for (const RollingTyre& tyre : vehicle_.rolling_tyres) {
    const ContactSurface& surface = vehicle_.contacts.at(tyre.contact).surface;
    if (surface.kind != ContactSurface::Kind::running)
      throw std::invalid_argument(tyre.name + ": a rolling tyre must run on the running surface");
    rolling_patches_.push_back({surface.across, bridge_->running_surface().offset_z, 1.0, 0.0});
  }
}

void CoupledSystem::find_longitudinal_contacts() {
  const auto& knots = vehicle_.motion.knots();
  changes_speed_ = std::any_of(knots.begin(), knots.end(), [](const MotionLaw::Knot& k) { return k.a != 0.0 || k.j != 0.0; });
  for (std::size_t k = 0; k < vehicle_.contacts.size(); ++k) {
    if (vehicle_.contacts[k].longitudinal_mass == 0.0) continue;
    const SectionPoint& p = section_points_[k];  // the axis itself for an axis contact
    longitudinal_contacts_.push_back(k);
    longitudinal_points_.push_back({p.offset_y, p.offset_z, 0.0, 0.0, 1.0});
  }
}

void CoupledSystem::assemble_vehicle_coupling() {
  // The contacts' springs seen from the vehicle alone (the bridge held still): constant,
  // the vehicle's part of the staggered scheme's subsystem tangent.
  const Index nv = vehicle_.unknowns(), v0 = vehicle_begin();
  std::vector<Triplet> k_triplets, c_triplets;
  for (std::size_t k = 0; k < vehicle_.contacts.size(); ++k) {
    const RadialLaw law = radial_law(k);
    for (auto [i, wi] : vehicle_.contacts[k].vehicle_weights)
      for (auto [j, wj] : vehicle_.contacts[k].vehicle_weights) {
        k_triplets.emplace_back(i, j, law.stiffness * wi * wj);
        c_triplets.emplace_back(i, j, law.damping * wi * wj);
      }
  }
  // The rolling tyres' slip seen from the vehicle alone: R_veh ∂α/∂(u, v)_veh (the bridge
  // rows drop out when the bridge is held still), at the law's top speed: a constant
  // approximation, as the structural blocks are.
  // Named, not bound: the lambdas below capture them (clang 14 cannot capture a binding).
  const std::pair<double, double> fade = slip_fade(vehicle_.motion.max_speed());
  const double gain = fade.first, slip_speed = fade.second;
  if (vehicle_.motion.max_speed() > 0.0)
    for (std::size_t j = 0; j < vehicle_.rolling_tyres.size(); ++j) {
      const Index heading = vehicle_.rolling_tyres[j].heading;
      for_each_slip_reaction(j, RollingRows{}, [&](Index i, double R) {
        for_each_slip_rate(j, RollingRows{}, gain, slip_speed,
                           [&](Index k, double rate) { c_triplets.emplace_back(i - v0, k - v0, R * rate); });
        k_triplets.emplace_back(i - v0, heading, -R * gain);
      });
    }
  // A standing train's carcass springs, weighted as at the law's top speed.
  const double standing = 1.0 - gain;
  for (const RollingTyre& tyre : vehicle_.rolling_tyres)
    if (tyre.carcass_stiffness * standing != 0.0)
      for (auto [i, wi] : tyre.lateral_weights)
        for (auto [j, wj] : tyre.lateral_weights) k_triplets.emplace_back(i, j, tyre.carcass_stiffness * standing * wi * wj);
  vehicle_contact_stiffness_.resize(nv, nv);
  vehicle_contact_stiffness_.setFromTriplets(k_triplets.begin(), k_triplets.end());
  vehicle_contact_damping_.resize(nv, nv);
  vehicle_contact_damping_.setFromTriplets(c_triplets.begin(), c_triplets.end());
}

void CoupledSystem::list_coupled_vehicle_unknowns() {
  coupled_index_.assign(static_cast<std::size_t>(vehicle_.unknowns()), -1);
  const auto couple = [this](Index i) {
    if (coupled_index_[static_cast<std::size_t>(i)] >= 0) return;
    coupled_index_[static_cast<std::size_t>(i)] = static_cast<int>(coupled_vehicle_unknowns_.size());
    coupled_vehicle_unknowns_.push_back(i);
  };
  for (const ContactPoint& contact : vehicle_.contacts)
    for (auto [i, w] : contact.vehicle_weights) couple(i);
  for (const RollingTyre& tyre : vehicle_.rolling_tyres) {
    for (auto [i, w] : tyre.lateral_weights) couple(i);
    couple(tyre.heading);
  }
}

void CoupledSystem::surface_row(double s, const SectionPoint& point, SurfaceRow& row) const {
  if (!reduced_) return row.assign(bridge_->interpolate(s, point));
  // The coordinates' fields hold the section's plane only; a reading along the axis is
  // projected from the finite-element row.
  if (point.direction_x != 0.0) return void(row = reduced_->project(bridge_->interpolate(s, point)));
  // Tyres on one axle or one bogie side share stations: the fields are evaluated once per
  // station and time (kinematics() starts each time with none).
  Kinematics& now = kinematics_;
  auto& fields = now.fields;
  std::size_t f = 0;
  while (f < now.fields_used && fields[f].station != s) ++f;
  if (f == now.fields_used) {
    if (fields.size() == f) fields.emplace_back();
    reduced_->fields_at(s, fields[f]);
    ++now.fields_used;
  }
  reduced_->surface_row(fields[f], point, row);
}

SectionPoint CoupledSystem::contact_point(std::size_t k, double s) const {
  if (vehicle_.contacts[k].surface.kind == ContactSurface::Kind::axis_vertical)
    return bridge_->axis_point(s, AxisDirection::vertical);
  return section_points_[k];
}

void CoupledSystem::contact_row(std::size_t k, double t, SurfaceRow& row) const {
  if (rigid_bridge_) return row.clear();
  const double s = station(k, t);
  surface_row(s, contact_point(k, s), row);
}

void CoupledSystem::rolling_rows(std::size_t j, double t, RollingRows& rows) const {
  if (rigid_bridge_) return rows.patch.clear(), rows.axis.clear();
  const double s = station(vehicle_.rolling_tyres[j].contact, t);
  surface_row(s, rolling_patches_[j], rows.patch);
  surface_row(s, kAxisLateral, rows.axis);
}

const CoupledSystem::Kinematics& CoupledSystem::kinematics(double t) const {
  Kinematics& now = kinematics_;
  if (t == now.t) return now;
  now.t = std::numeric_limits<double>::quiet_NaN();  // invalid until complete
  now.fields_used = 0;
  const std::size_t contacts = vehicle_.contacts.size(), tyres = vehicle_.rolling_tyres.size();
  now.speed = vehicle_.motion.speed(t);
  now.acceleration = vehicle_.motion.acceleration(t);
  std::tie(now.slip_gain, now.slip_speed) = slip_fade(now.speed);
  now.standing_weight = 1.0 - now.slip_gain;
  now.rows.resize(contacts);
  now.offsets.resize(contacts);
  for (std::size_t k = 0; k < contacts; ++k) {
    contact_row(k, t, now.rows[k]);
    now.offsets[k] = geometric_offset(k, t);
  }
  now.rolling.resize(tyres);
  now.frame_turn.resize(tyres);
  for (std::size_t j = 0; j < tyres; ++j) {
    rolling_rows(j, t, now.rolling[j]);
    // The frame turns with the track at the body's station: a patch a lever ahead moves by −vκ·lever.
    const ContactPoint& contact = vehicle_.contacts[vehicle_.rolling_tyres[j].contact];
    now.frame_turn[j] = track_geometry(station(vehicle_.rolling_tyres[j].contact, t) - contact.lever).curvature *
                        contact.lever;
  }
  now.patch_offsets.assign(now.standing_weight > 0.0 ? tyres : 0, 0.0);
  for (std::size_t j = 0; j < now.patch_offsets.size(); ++j) {
    // The surface at a patch a lever ahead of its body, in the body's frame (as a contact's).
    const ContactPoint& contact = vehicle_.contacts[vehicle_.rolling_tyres[j].contact];
    const double a = contact.lever;
    const TrackGeometry g = track_geometry(station(vehicle_.rolling_tyres[j].contact, t) - a);
    now.patch_offsets[j] = -g.curvature * a * a / 2 - g.cant_rate * a * rolling_patches_[j].offset_z;
  }
  now.stuck_at = nullptr;
  for (const StandingReference& reference : standing_references_)
    if (!now.patch_offsets.empty() && t >= reference.t_begin && t <= reference.t_end) now.stuck_at = &reference.patch;
  now.bodies.clear();
  for (const CurvingBody& body : vehicle_.curving_bodies)
    now.bodies.push_back(track_geometry(vehicle_.motion.station(t) - body.offset));
  now.couplers.resize(vehicle_.couplers.size());
  for (std::size_t c = 0; c < vehicle_.couplers.size(); ++c) {
    // Each end's frame at the joint: the centreline is −κa²/2 − θ₀'a·z off the body's axis
    // there, so an end at q sits q + κa²/2 + θ₀'a·z from it; the tangent there turns by −κa.
    const Coupler& coupler = vehicle_.couplers[c];
    const double s = vehicle_.motion.station(t), z = coupler.height;
    const auto end = [&](double offset, double a) {
      const TrackGeometry g = track_geometry(s - offset);
      return std::array<double, 3>{g.curvature * a * a / 2 + g.cant_rate * a * z,
                                   now.speed * (g.curvature_rate * a * a / 2 + g.cant_curvature * a * z),
                                   g.curvature * a};
    };
    const auto front = end(coupler.front_offset, coupler.front_lever), rear = end(coupler.rear_offset, coupler.rear_lever);
    now.couplers[c] = {front[0] - rear[0], front[1] - rear[1], front[2], rear[2]};
  }
  now.longitudinal.resize(changes_speed_ ? longitudinal_contacts_.size() : 0);
  for (std::size_t m = 0; m < now.longitudinal.size(); ++m) {
    const std::size_t k = longitudinal_contacts_[m];
    if (rigid_bridge_) now.longitudinal[m].clear();
    else surface_row(station(k, t), longitudinal_points_[m], now.longitudinal[m]);
  }
  now.t = t;
  return now;
}

double CoupledSystem::slip_angle(std::size_t j, const Kinematics& now, const Vector& u, const Vector& v) const {
  const RollingTyre& tyre = vehicle_.rolling_tyres[j];
  const Index v0 = vehicle_begin();
  double patch_rate = -now.rolling[j].patch.apply(v);  // relative to the surface's material, not its shape
  for (auto [i, w] : tyre.lateral_weights) patch_rate += w * v[v0 + i];
  return now.slip_gain * (patch_rate / now.slip_speed - u[v0 + tyre.heading] - now.frame_turn[j]);
}

std::pair<double, double> CoupledSystem::slip_fade(double v) {
  // Written so that above the fade speed the slip is α = ẏ_rel/v − ψ − κ·lever to the bit.
  if (v >= kSlipFadeSpeed) return {1.0, v};
  return {v / kSlipFadeSpeed, kSlipFadeSpeed};
}

CoupledSystem::SlipLaw CoupledSystem::slip_law(std::size_t j) const {
  const RollingTyre& tyre = vehicle_.rolling_tyres[j];
  return {tyre.cornering_stiffness, tyre.aligning_stiffness, !lifted(tyre.contact), tyre.carcass_stiffness};
}

double CoupledSystem::carcass_stiffness(std::size_t j, const Kinematics& now) const {
  const SlipLaw law = slip_law(j);
  return law.grips ? law.carcass * now.standing_weight : 0.0;
}

double CoupledSystem::carcass_compression(std::size_t j, const Kinematics& now, const Vector& u) const {
  if (now.patch_offsets.empty()) return 0.0;  // rolling at or above the fade speed: no carcass spring
  const double offset = now.stuck_at ? now.patch_offsets[j] - (*now.stuck_at)[j] : now.patch_offsets[j];
  double g = now.rolling[j].patch.apply(u) + offset;
  const Index v0 = vehicle_begin();
  for (auto [i, w] : vehicle_.rolling_tyres[j].lateral_weights) g -= w * u[v0 + i];
  return g;
}

void CoupledSystem::add_stop_forces(const Vector& u, Vector& r) const {
  const Index v0 = vehicle_begin();
  for (const TravelStop& stop : vehicle_.stops) {
    const double F = stop.force(weighted_sum(stop.travel, u, v0)).first;
    if (F == 0.0) continue;  // free: nothing added, not even a zero
    for (auto [i, w] : stop.travel) r[v0 + i] += F * w;  // r = … − f, f = −F·∂q/∂u
  }
}

void CoupledSystem::set_standing_references(std::vector<StandingReference> references) {
  for (const StandingReference& reference : references)
    if (reference.patch.size() != vehicle_.rolling_tyres.size() || !(reference.t_end >= reference.t_begin))
      throw std::invalid_argument("a standing reference needs t_end >= t_begin and one displacement per rolling tyre");
  standing_references_ = std::move(references);
  kinematics_.t = std::numeric_limits<double>::quiet_NaN();  // the offsets change
}

std::vector<double> CoupledSystem::carcass_compressions(double t, const Vector& u) const {
  const Kinematics& now = kinematics(t);
  std::vector<double> g(vehicle_.rolling_tyres.size(), 0.0);
  if (now.patch_offsets.empty()) return g;
  for (std::size_t j = 0; j < g.size(); ++j) {
    g[j] = carcass_compression(j, now, u);
    if (now.stuck_at) g[j] += (*now.stuck_at)[j];  // where the patch is, not how far it moved since it stuck
  }
  return g;
}

bool CoupledSystem::stops_engaged(const Vector& u) const {
  const Index v0 = vehicle_begin();
  return std::any_of(vehicle_.stops.begin(), vehicle_.stops.end(), [&](const TravelStop& stop) {
    return std::abs(weighted_sum(stop.travel, u, v0)) > stop.clearance;
  });
}

template <class Visit>
void CoupledSystem::for_each_frame_rate_term(const Kinematics& now, Visit&& visit) const {
  // The frame turns at ω = θ̇₀ e_x + Ω_Z (sin θ₀ e_y + cos θ₀ e_z), Ω_Z = −vκ, θ̇₀ = vθ₀'. A
  // body moving at (ẏ, ż) in it feels −2M ω × (0, ẏ, ż); one turning at α̇ = (φ̇, θ̇, ψ̇) the
  // gyroscopic terms of I(dω/dt) + ω × Iω linear in α̇ (docs/theory.md §6). Skew in v: they do no work.
  const Index v0 = vehicle_begin();
  for (std::size_t b = 0; b < vehicle_.curving_bodies.size(); ++b) {
    const CurvingBody& body = vehicle_.curving_bodies[b];
    const TrackGeometry& g = now.bodies[b];
    const double wx = now.speed * g.cant_rate, yaw_rate = -now.speed * g.curvature;
    const double wy = yaw_rate * std::sin(g.cant), wz = yaw_rate * std::cos(g.cant);
    const double M = body.mass, Ix = body.roll_inertia, Iy = body.pitch_inertia, Iz = body.yaw_inertia;
    const Index i = v0 + body.first_unknown;
    visit(i + curving_dof::y, i + curving_dof::z, -2 * M * wx);
    visit(i + curving_dof::z, i + curving_dof::y, 2 * M * wx);
    visit(i + curving_dof::roll, i + curving_dof::pitch, wz * (Iz - Ix - Iy));
    visit(i + curving_dof::roll, i + curving_dof::yaw, wy * (Ix + Iz - Iy));
    visit(i + curving_dof::pitch, i + curving_dof::roll, wz * (Ix + Iy - Iz));
    visit(i + curving_dof::pitch, i + curving_dof::yaw, wx * (Ix - Iy - Iz));
    visit(i + curving_dof::yaw, i + curving_dof::roll, wy * (Iy - Iz - Ix));
    visit(i + curving_dof::yaw, i + curving_dof::pitch, wx * (Iz + Iy - Ix));
  }
}

void CoupledSystem::add_frame_rate_forces(const Kinematics& now, const Vector& v, Vector& r) const {
  for_each_frame_rate_term(now, [&](Index row, Index column, double by_v) { r[row] += by_v * v[column]; });
}

void CoupledSystem::add_suspension_terms(const Kinematics& now, const Vector& u, std::vector<CouplingTerm>& terms) const {
  const Index v0 = vehicle_begin();
  for (const TravelStop& stop : vehicle_.stops) {
    const double dF = stop.force(weighted_sum(stop.travel, u, v0)).second;
    if (dF == 0.0) continue;  // its entries are the air springs': the pattern stays
    for (auto [i, wi] : stop.travel)
      for (auto [j, wj] : stop.travel) terms.push_back({v0 + i, v0 + j, dF * wi * wj, 0.0});
  }
  if (vehicle_.coriolis)
    for_each_frame_rate_term(now, [&](Index row, Index column, double by_v) { terms.push_back({row, column, 0.0, by_v}); });
}

template <class Visit>
void CoupledSystem::for_each_slip_reaction(std::size_t j, const RollingRows& rows, Visit&& visit) const {
  // r −= f: the vehicle feels F = −K_α·α along its patch's lateral weights and M = K'_α·α on
  // its heading; the beam the opposite at the patch, and −M on its axis' rotation.
  const RollingTyre& tyre = vehicle_.rolling_tyres[j];
  const SlipLaw law = slip_law(j);
  const Index v0 = vehicle_begin();
  for (auto [i, w] : tyre.lateral_weights) visit(v0 + i, law.cornering * w);
  visit(v0 + tyre.heading, -law.aligning);
  for (std::size_t m = 0; m < rows.patch.size(); ++m) visit(rows.patch.unknown[m], -law.cornering * rows.patch.value[m]);
  for (std::size_t m = 0; m < rows.axis.size(); ++m) visit(rows.axis.unknown[m], law.aligning * rows.axis.slope[m]);
}

template <class Visit>
void CoupledSystem::for_each_slip_rate(std::size_t j, const RollingRows& rows, double gain, double speed,
                                       Visit&& visit) const {
  const RollingTyre& tyre = vehicle_.rolling_tyres[j];
  const Index v0 = vehicle_begin();
  for (auto [i, w] : tyre.lateral_weights) visit(v0 + i, w / speed * gain);
  for (std::size_t m = 0; m < rows.patch.size(); ++m) visit(rows.patch.unknown[m], -rows.patch.value[m] / speed * gain);
}

TrackGeometry CoupledSystem::track_geometry(double s) const {
  const Alignment& alignment = bridge_->alignment();
  const bool inside = s >= 0.0 && s <= alignment.length();
  const AlignmentPoint p = alignment.at(std::clamp(s, 0.0, alignment.length()));
  if (!inside) return {p.curvature, 0.0, p.cant, 0.0, 0.0};
  return {p.curvature, p.curvature_rate, p.cant, p.cant_rate, p.cant_curvature};
}

std::pair<double, double> CoupledSystem::geometric_offset(std::size_t k, double t) const {
  const ContactPoint& contact = vehicle_.contacts[k];
  const SectionPoint& p = section_points_[k];
  double offset = 0.0, rate = 0.0;  // rate per metre of station
  if (const double a = contact.lever; a != 0.0) {
    const TrackGeometry g = track_geometry(station(k, t) - a);  // at the body's station
    offset += p.direction_y * (-g.curvature * a * a / 2 - g.cant_rate * a * p.offset_z) +
              p.direction_z * g.cant_rate * a * p.offset_y;
    rate += p.direction_y * (-g.curvature_rate * a * a / 2 - g.cant_curvature * a * p.offset_z) +
            p.direction_z * g.cant_curvature * a * p.offset_y;
  }
  if (irregularity_) {
    // The running surface (and the axis) reads the vertical profile; the guide and the
    // stabilising faces their lateral profiles, along their outward normals.
    using Kind = ContactSurface::Kind;
    const double s = station(k, t);
    switch (contact.surface.kind) {
      case Kind::axis_vertical:
      case Kind::running: {
        const ProfilePoint r = irregularity_->vertical(s);
        offset += r.value, rate += r.slope;
        break;
      }
      case Kind::guide_face:
      case Kind::stabilising_face: {
        const ProfilePoint r = contact.surface.kind == Kind::guide_face ? irregularity_->lateral(s)
                                                                        : irregularity_->stabilising(s);
        offset += p.direction_y * r.value, rate += p.direction_y * r.slope;
        break;
      }
    }
  }
  return {offset, vehicle_.motion.speed(t) * rate};
}

void CoupledSystem::add_curve_loads(double t, Vector& f, Index first, double scale) const {
  const Kinematics& now = kinematics(t);
  const double v2 = now.speed * now.speed, dv = now.acceleration;
  for (std::size_t b = 0; b < vehicle_.curving_bodies.size(); ++b) {
    const CurvingBody& body = vehicle_.curving_bodies[b];
    const TrackGeometry& g = now.bodies[b];
    const double M = body.mass, c = std::cos(g.cant), s = std::sin(g.cant);
    // θ̈₀ = d²θ₀(s(t))/dt² = v²θ₀'' + a·θ₀'; the frame's yaw acceleration d(vκ)/dt = v²κ' + a·κ.
    const double roll_acceleration = v2 * g.cant_curvature + dv * g.cant_rate;
    const Index i = first + body.first_unknown;
    f[i + 0] += scale * (M * (v2 * g.curvature * c - kGravity * s) + M * body.height * roll_acceleration);
    f[i + 1] += scale * (M * kGravity * (1 - c) - M * v2 * g.curvature * s);
    f[i + 2] -= scale * body.roll_inertia * roll_acceleration;
    f[i + 4] += scale * body.yaw_inertia * v2 * g.curvature_rate + scale * body.yaw_inertia * dv * g.curvature;
  }
  // A speed change: the bodies' d'Alembert forces and the tyres' longitudinal forces, as
  // moments (docs/theory.md §4.3).
  if (now.acceleration != 0.0)
    for (auto [i, coefficient] : vehicle_.tangential_loads) f[first + i] += scale * now.acceleration * coefficient;
  // Couplers on a curve: the lateral spring works on the ends' travel from the centreline at
  // the joint (the stiffness holds the part in the unknowns, this the frames' offsets), and a
  // tension T along the joint's tangent pulls each end toward the inside by T·κ·lever.
  for (std::size_t c = 0; c < vehicle_.couplers.size(); ++c) {
    const Coupler& coupler = vehicle_.couplers[c];
    const Kinematics::CouplerGeometry& g = now.couplers[c];
    const double spring = coupler.lateral_stiffness * g.offset + coupler.lateral_damping * g.rate;
    const double tension = coupler.tension_per_acceleration * now.acceleration;
    if (spring == 0.0 && tension == 0.0) continue;
    for (auto [i, w] : coupler.lateral_front) f[first + i] += scale * (-spring * w + tension * g.front_turn * w);
    for (auto [i, w] : coupler.lateral_rear) f[first + i] += scale * (-spring * w + tension * g.rear_turn * w);
  }
}

CoupledSystem::RadialLaw CoupledSystem::radial_law(std::size_t k) const {
  const ContactPoint& contact = vehicle_.contacts[k];
  return {contact.preload, contact.stiffness, contact.damping, lifted(k)};
}

CoupledSystem::RadialForce CoupledSystem::radial_force(std::size_t k, const Kinematics& now, const Vector& u,
                                                       const Vector& v) const {
  const RadialLaw law = radial_law(k);
  const double dynamic = law.lifted ? -law.preload : spring_force(k, law, now, u, v);  // lifted: F = 0
  return {law.preload + dynamic, dynamic};
}

void CoupledSystem::switching_functions(double t, const Vector& u, const Vector& v, std::span<double> g) const {
  const Kinematics& now = kinematics(t);
  for (std::size_t m = 0; m < unilateral_.size(); ++m) {
    const std::size_t k = unilateral_[m];
    const RadialLaw law = radial_law(k);
    g[m] = law.preload + spring_force(k, law, now, u, v);
  }
}

bool CoupledSystem::set_modes(std::span<const int> direction) {
  bool changed = false;
  for (std::size_t m = 0; m < unilateral_.size(); ++m) {
    if (direction[m] == 0) continue;
    const char lift = direction[m] < 0 ? 1 : 0;
    changed |= std::exchange(lifted_[unilateral_[m]], lift) != lift;
  }
  return changed;
}

std::pair<double, double> CoupledSystem::compression(std::size_t k, const Kinematics& now, const Vector& u,
                                                     const Vector& v) const {
  const SurfaceRow& row = now.rows[k];
  const auto [offset, offset_rate] = now.offsets[k];
  double g = row.apply(u) + offset;
  double g_dot = row.apply(v) + now.speed * row.apply_slope(u) + offset_rate;  // convective term
  const Index v0 = vehicle_begin();
  for (auto [i, w] : vehicle_.contacts[k].vehicle_weights) {
    g -= w * u[v0 + i];
    g_dot -= w * v[v0 + i];
  }
  return {g, g_dot};
}

double CoupledSystem::spring_force(std::size_t k, const RadialLaw& law, const Kinematics& now, const Vector& u,
                                   const Vector& v) const {
  if (!law.stiff()) return 0.0;
  const auto [g, g_dot] = compression(k, now, u, v);
  return law.spring(g, g_dot);
}

void CoupledSystem::residual(double t, const Vector& u, const Vector& v, const Vector& a,
                             Vector& r) const {
  r.noalias() = mass_.cwiseProduct(a);
  r.noalias() += damping_ * v;
  r.noalias() += stiffness_ * u;
  add_interaction_terms(t, u, v, r);
}

void CoupledSystem::subsystem_residual(std::size_t s, double t, const Vector& u, const Vector& v,
                                       const Vector& a, Vector& r) const {
  const Subsystem& part = subsystems_.at(s);
  const Index b = part.begin, n = part.size();
  // The other blocks' columns add nothing to these rows: skipping them changes no sum.
  r.noalias() = mass_.cwiseProduct(a);
  r.noalias() += damping_.middleCols(b, n) * v.segment(b, n);
  r.noalias() += stiffness_.middleCols(b, n) * u.segment(b, n);
  add_interaction_terms(t, u, v, r);
}

void CoupledSystem::add_interaction_terms(double t, const Vector& u, const Vector& v, Vector& r) const {
  const Index v0 = vehicle_begin();
  const Kinematics& now = kinematics(t);
  for (std::size_t k = 0; k < vehicle_.contacts.size(); ++k) {
    const RadialForce force = radial_force(k, now, u, v);
    now.rows[k].scatter(force.total, r);
    // The vehicle's weight balances the preload, so only the dynamic part moves it.
    for (auto [i, w] : vehicle_.contacts[k].vehicle_weights) r[v0 + i] -= w * force.dynamic;
  }
  for (std::size_t j = 0; j < vehicle_.rolling_tyres.size(); ++j) {
    if (!slip_law(j).grips) continue;  // at rest, or lifted off: no load, no grip
    const double alpha = slip_angle(j, now, u, v);
    for_each_slip_reaction(j, now.rolling[j], [&](Index i, double R) { r[i] += R * alpha; });
    if (const double k = now.standing_weight > 0.0 ? carcass_stiffness(j, now) : 0.0; k != 0.0) {
      // The standing patch's spring: the tyre pushed with F = k·g_c along +y, the beam with −F.
      const double F = k * carcass_compression(j, now, u);
      now.rolling[j].patch.scatter(F, r);
      for (auto [i, w] : vehicle_.rolling_tyres[j].lateral_weights) r[v0 + i] -= w * F;
    }
  }
  add_stop_forces(u, r);
  if (vehicle_.coriolis) add_frame_rate_forces(now, v, r);
  // The surface pushes each tyre with m·a along the track; the girder takes −m·a (r = … − f).
  if (now.acceleration != 0.0)
    for (std::size_t m = 0; m < now.longitudinal.size(); ++m) now.longitudinal[m].scatter(longitudinal_force(m, now), r);
  add_curve_loads(t, r, v0, -1.0);  // r = … − f: in place, no allocation in the residual
}

void CoupledSystem::girder_loads(double t, const Vector& u, const Vector& v, std::vector<GirderLoad>& loads) const {
  loads.clear();
  if (rigid_bridge_) return;
  // The bridge's rows of add_interaction_terms (r = … − f): a contact adds F·L, a rolling
  // tyre α·(−K_α patch + K'_α axis').
  const Kinematics& now = kinematics(t);
  for (std::size_t k = 0; k < vehicle_.contacts.size(); ++k) {
    const double s = station(k, t);
    loads.push_back({s, contact_point(k, s), -radial_force(k, now, u, v).total, 0.0});
  }
  for (std::size_t j = 0; j < vehicle_.rolling_tyres.size(); ++j) {
    const SlipLaw law = slip_law(j);
    if (!law.grips) continue;
    const double alpha = slip_angle(j, now, u, v), s = station(vehicle_.rolling_tyres[j].contact, t);
    const double carcass = carcass_stiffness(j, now) * carcass_compression(j, now, u);
    loads.push_back({s, rolling_patches_[j], law.cornering * alpha - carcass, 0.0});
    loads.push_back({s, kAxisLateral, 0.0, -law.aligning * alpha});
  }
  if (now.acceleration != 0.0)
    for (std::size_t m = 0; m < longitudinal_contacts_.size(); ++m)
      loads.push_back({station(longitudinal_contacts_[m], t), longitudinal_points_[m], -longitudinal_force(m, now), 0.0});
}

void CoupledSystem::generate_coupling_terms(double t, const Vector& u) const {
  // The system is linear in (u, v) for a given t: the terms are independent of the state.
  const Index v0 = vehicle_begin();
  const Kinematics& now = kinematics(t);
  std::vector<CouplingTerm>& terms = coupling_terms_;
  terms.clear();
  if (reduced_ && !rigid_bridge_) {
    generate_reduced_coupling_terms(now);
  } else {
  // A contact's unknowns with (L, L'): its bridge row, then its vehicle weights.
  auto& support = support_;
  for (std::size_t k = 0; k < vehicle_.contacts.size(); ++k) {
    const RadialLaw law = radial_law(k);
    if (!law.active()) continue;
    const SurfaceRow& row = now.rows[k];
    support.clear();
    for (std::size_t j = 0; j < row.size(); ++j) support.push_back({row.unknown[j], {row.value[j], row.slope[j]}});
    for (auto [i, w] : vehicle_.contacts[k].vehicle_weights) support.push_back({v0 + i, {-w, 0.0}});
    const std::size_t count = support.size();
    for (std::size_t a = 0; a < count; ++a) {
      const auto [i, Li] = support[a];
      for (std::size_t b = 0; b < count; ++b) {
        const auto [j, Lj] = support[b];
        terms.push_back({i, j, Li.first * (law.stiffness * Lj.first + law.damping * now.speed * Lj.second),
                         Li.first * law.damping * Lj.first});
      }
    }
  }
  for (std::size_t j = 0; j < vehicle_.rolling_tyres.size(); ++j) {
    if (!slip_law(j).grips) continue;
    const RollingRows& rows = now.rolling[j];
    const Index heading = v0 + vehicle_.rolling_tyres[j].heading;
    for_each_slip_reaction(j, rows, [&](Index i, double R) {
      for_each_slip_rate(j, rows, now.slip_gain, now.slip_speed,
                         [&](Index k, double rate) { terms.push_back({i, k, 0.0, R * rate}); });
      terms.push_back({i, heading, -R * now.slip_gain, 0.0});
    });
    if (const double k = carcass_stiffness(j, now); k != 0.0) {
      // As a contact's spring along the patch's lateral: a ⊗ k·a, a = (patch row, −weights).
      support.clear();
      for (std::size_t m = 0; m < rows.patch.size(); ++m) support.push_back({rows.patch.unknown[m], {rows.patch.value[m], 0.0}});
      for (auto [i, w] : vehicle_.rolling_tyres[j].lateral_weights) support.push_back({v0 + i, {-w, 0.0}});
      for (const auto& [i, Li] : support)
        for (const auto& [m, Lm] : support) terms.push_back({i, m, k * Li.first * Lm.first, 0.0});
    }
  }
  }
  add_suspension_terms(now, u, terms);

  TangentPattern& pattern = tangent_pattern_;
  const bool same = pattern.matrix.rows() == size() && pattern.coupling.size() == terms.size() &&
                    std::equal(terms.begin(), terms.end(), pattern.coupling.begin(), [](const CouplingTerm& x, const auto& p) {
                      return x.row == p.first && x.column == p.second;
                    });
  if (!same) rebuild_tangent_pattern(terms);
}

void CoupledSystem::generate_reduced_coupling_terms(const Kinematics& now) const {
  // Each interaction adds a ⊗ b to the tangent. A contact: a = (L, −w), ∂r/∂u gets
  // a ⊗ (k·a + c·v·(L', 0)) and ∂r/∂v gets a ⊗ c·a. A rolling tyre: a = its reaction R,
  // ∂r/∂v gets R ⊗ ∂α/∂v and ∂r/∂u gets R ⊗ (−e_heading). The coordinates' parts are dense.
  const Index m = bridge_unknowns_, v0 = vehicle_begin();
  const auto coupled = static_cast<Index>(coupled_vehicle_unknowns_.size());
  // A row per contact and per rolling tyre, and one per carcass spring while the train stands.
  const std::size_t per_tyre = now.standing_weight > 0.0 ? 2 : 1;
  const auto interactions = static_cast<Index>(vehicle_.contacts.size() + per_tyre * vehicle_.rolling_tyres.size());
  DenseCoupling& d = dense_;
  d.left.setZero(interactions, m);
  d.right_u.setZero(interactions, m);
  d.right_v.setZero(interactions, m);
  d.to_vehicle_u.setZero(m, coupled);
  d.to_vehicle_v.setZero(m, coupled);
  d.from_vehicle_u.setZero(coupled, m);
  d.from_vehicle_v.setZero(coupled, m);
  std::vector<CouplingTerm>& terms = coupling_terms_;  // the vehicle × vehicle terms, sparse
  const auto place = [this, v0](Index i) { return coupled_index_[static_cast<std::size_t>(i - v0)]; };
  Index r = 0;
  for (std::size_t k = 0; k < vehicle_.contacts.size(); ++k) {
    const RadialLaw law = radial_law(k);
    if (!law.active()) continue;
    const ContactPoint& contact = vehicle_.contacts[k];
    const double K = law.stiffness, C = law.damping;
    const Eigen::Map<const Vector> L(now.rows[k].value.data(), m), slope(now.rows[k].slope.data(), m);
    d.left.row(r) = L.transpose();
    d.right_u.row(r) = (K * L + C * now.speed * slope).transpose();
    d.right_v.row(r) = (C * L).transpose();
    for (auto [i, wi] : contact.vehicle_weights) {
      const int c = place(v0 + i);
      d.to_vehicle_u.col(c) -= wi * K * L;
      d.to_vehicle_v.col(c) -= wi * C * L;
      d.from_vehicle_u.row(c) -= wi * d.right_u.row(r);
      d.from_vehicle_v.row(c) -= wi * d.right_v.row(r);
      for (auto [j, wj] : contact.vehicle_weights) terms.push_back({v0 + i, v0 + j, wi * wj * K, wi * wj * C});
    }
    ++r;
  }
  std::vector<std::pair<Index, double>> reaction, rate;  // a rolling tyre's vehicle parts
  for (std::size_t j = 0; j < vehicle_.rolling_tyres.size(); ++j) {
    if (!slip_law(j).grips) continue;
    const RollingRows& rows = now.rolling[j];
    const Index heading = v0 + vehicle_.rolling_tyres[j].heading;
    reaction.clear(), rate.clear();
    for_each_slip_reaction(j, rows, [&](Index i, double R) {
      if (i < v0) d.left(r, i) += R;
      else reaction.push_back({i, R});
    });
    for_each_slip_rate(j, rows, now.slip_gain, now.slip_speed, [&](Index i, double rho) {
      if (i < v0) d.right_v(r, i) += rho;
      else rate.push_back({i, rho});
    });
    d.to_vehicle_u.col(place(heading)) -= now.slip_gain * d.left.row(r).transpose();
    for (auto [i, rho] : rate) d.to_vehicle_v.col(place(i)) += rho * d.left.row(r).transpose();
    for (auto [i, R] : reaction) {
      d.from_vehicle_v.row(place(i)) += R * d.right_v.row(r);
      for (auto [k, rho] : rate) terms.push_back({i, k, 0.0, R * rho});
      terms.push_back({i, heading, -R * now.slip_gain, 0.0});
    }
    ++r;
    if (const double K = carcass_stiffness(j, now); K != 0.0) {
      // A standing patch's spring, as a contact's with L its lateral row and no damper.
      for (std::size_t q = 0; q < rows.patch.size(); ++q) d.left(r, rows.patch.unknown[q]) += rows.patch.value[q];
      d.right_u.row(r) = K * d.left.row(r);
      const auto& weights = vehicle_.rolling_tyres[j].lateral_weights;
      for (auto [i, wi] : weights) {
        const int c = place(v0 + i);
        d.to_vehicle_u.col(c) -= wi * d.right_u.row(r).transpose();
        d.from_vehicle_u.row(c) -= wi * d.right_u.row(r);
        for (auto [k, wk] : weights) terms.push_back({v0 + i, v0 + k, wi * wk * K, 0.0});
      }
      ++r;
    }
  }
  d.bridge_u.noalias() = d.left.topRows(r).transpose() * d.right_u.topRows(r);
  d.bridge_v.noalias() = d.left.topRows(r).transpose() * d.right_v.topRows(r);
  // Every entry of the dense blocks is a term, zero or not, so that the pattern stays put.
  for (Index j = 0; j < m; ++j)
    for (Index i = 0; i < m; ++i) terms.push_back({i, j, d.bridge_u(i, j), d.bridge_v(i, j)});
  for (Index c = 0; c < coupled; ++c) {
    const Index vehicle = v0 + coupled_vehicle_unknowns_[static_cast<std::size_t>(c)];
    for (Index i = 0; i < m; ++i) {
      terms.push_back({i, vehicle, d.to_vehicle_u(i, c), d.to_vehicle_v(i, c)});
      terms.push_back({vehicle, i, d.from_vehicle_u(c, i), d.from_vehicle_v(c, i)});
    }
  }
}

void CoupledSystem::assemble_tangent(TangentCoefficients c, SparseMatrix& G) const {
  const TangentPattern& pattern = tangent_pattern_;
  G = pattern.matrix;  // the structure; its values are zero (no allocation once G has the room)
  double* values = G.valuePtr();
  const auto scatter = [values](const SparseMatrix& m, const std::vector<Index>& slot, double scale) {
    if (scale == 0.0) return;
    const double* x = m.valuePtr();
    for (std::size_t e = 0; e < slot.size(); ++e) values[slot[e]] += scale * x[e];
  };
  scatter(mass_matrix_, pattern.mass_slot, c.mass);
  scatter(damping_, pattern.damping_slot, c.damping);
  scatter(stiffness_, pattern.stiffness_slot, c.stiffness);
  const std::vector<CouplingTerm>& terms = coupling_terms_;
  for (std::size_t e = 0; e < terms.size(); ++e)
    values[pattern.coupling_slot[e]] += c.stiffness * terms[e].by_u + c.damping * terms[e].by_v;
}

void CoupledSystem::tangent(double t, const Vector& u, const Vector&, TangentCoefficients c,
                            SparseMatrix& G) const {
  generate_coupling_terms(t, u);
  assemble_tangent(c, G);
}

void CoupledSystem::tangent_blocks(double t, const Vector& u, const Vector&, SparseMatrix& by_u,
                                   SparseMatrix& by_v) const {
  generate_coupling_terms(t, u);
  assemble_tangent({.stiffness = 1.0}, by_u);
  assemble_tangent({.damping = 1.0}, by_v);
}

void CoupledSystem::rebuild_tangent_pattern(const std::vector<CouplingTerm>& terms) const {
  // The scatter indexes M, C and K's value arrays in iteration order: compressed storage.
  assert(mass_matrix_.isCompressed() && damping_.isCompressed() && stiffness_.isCompressed());
  TangentPattern& pattern = tangent_pattern_;
  std::vector<Triplet> entries;
  const auto add_entries = [&entries](const SparseMatrix& m) {
    for (Index j = 0; j < m.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(m, j); it; ++it) entries.emplace_back(it.row(), it.col(), 0.0);
  };
  add_entries(mass_matrix_);
  add_entries(damping_);
  add_entries(stiffness_);
  for (const CouplingTerm& x : terms) entries.emplace_back(x.row, x.column, 0.0);
  pattern.matrix.resize(size(), size());
  pattern.matrix.setFromTriplets(entries.begin(), entries.end());
  pattern.matrix.makeCompressed();

  const SparseMatrix& P = pattern.matrix;
  const auto slot_of = [&P](Index row, Index col) {
    const Index* begin = P.innerIndexPtr() + P.outerIndexPtr()[col];
    const Index* end = P.innerIndexPtr() + P.outerIndexPtr()[col + 1];
    return static_cast<Index>(std::lower_bound(begin, end, row) - P.innerIndexPtr());
  };
  const auto slots_of = [&](const SparseMatrix& m, std::vector<Index>& slot) {
    slot.clear();
    for (Index j = 0; j < m.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(m, j); it; ++it) slot.push_back(slot_of(it.row(), j));
  };
  slots_of(mass_matrix_, pattern.mass_slot);
  slots_of(damping_, pattern.damping_slot);
  slots_of(stiffness_, pattern.stiffness_slot);
  pattern.coupling.clear();
  pattern.coupling_slot.clear();
  for (const CouplingTerm& x : terms) {
    pattern.coupling.emplace_back(x.row, x.column);
    pattern.coupling_slot.push_back(slot_of(x.row, x.column));
  }
}

std::uint64_t CoupledSystem::pattern_epoch(double t) const {
  // FNV-1a over the elements under the stiff contacts: the pattern is a function of them.
  std::uint64_t hash = 1469598103934665603ull;
  const Kinematics& now = kinematics(t);
  for (std::size_t k = 0; k < vehicle_.contacts.size(); ++k) {
    if (!is_stiff(k)) continue;  // a lifted contact leaves the pattern: element "−1"
    const auto element = static_cast<std::uint64_t>(lifted(k) ? 0 : now.rows[k].support + 1);
    hash = (hash ^ element) * 1099511628211ull;
  }
  return hash;
}

std::vector<double> CoupledSystem::breakpoints(double t0, double t1) const {
  std::vector<double> times = vehicle_.motion.breakpoints(t0, t1);
  if (vehicle_.motion.max_speed() <= 0.0) return times;
  std::vector<double> stations;  // span boundaries and where curvature or cant rates jump
  for (int i = 0; i <= bridge_->span_count(); ++i) stations.push_back(bridge_->span_start(i));
  if (!vehicle_.curving_bodies.empty())
    for (double s : bridge_->alignment().breakpoints()) stations.push_back(s);
  for (const ContactPoint& contact : vehicle_.contacts)
    for (double s : stations) {
      const std::optional<double> t = vehicle_.motion.time_at(s + contact.offset);
      if (t && *t > t0 && *t < t1) times.push_back(*t);
    }
  for (const CurvingBody& body : vehicle_.curving_bodies)
    for (double s : bridge_->alignment().breakpoints()) {
      const std::optional<double> t = vehicle_.motion.time_at(s + body.offset);
      if (t && *t > t0 && *t < t1) times.push_back(*t);
    }
  std::sort(times.begin(), times.end());
  const double resolution = 1e-12 * std::max(1.0, std::abs(t1));
  times.erase(std::unique(times.begin(), times.end(),
                          [resolution](double x, double y) { return y - x < resolution; }),
              times.end());
  return times;
}

void CoupledSystem::subsystem_tangent(std::size_t s, TangentCoefficients c, SparseMatrix& G) const {
  const Subsystem& part = subsystems_.at(s);
  const Index b = part.begin, n = part.size();
  auto block = [&](const SparseMatrix& m) { return SparseMatrix(m.block(b, b, n, n)); };
  G = c.mass * block(mass_matrix_) + c.damping * block(damping_) + c.stiffness * block(stiffness_);
  if (s == kVehiclesPart)
    G += c.damping * vehicle_contact_damping_ + c.stiffness * vehicle_contact_stiffness_;
  G.makeCompressed();
}

void CoupledSystem::interaction_forces(double t, const Vector& u, const Vector& v, Vector& F) const {
  const std::size_t contacts = vehicle_.contacts.size();
  const Kinematics& now = kinematics(t);
  const std::size_t tyres = vehicle_.rolling_tyres.size();
  F.resize(static_cast<Index>(contacts + tyres + (changes_speed_ ? longitudinal_contacts_.size() : 0)));
  for (std::size_t k = 0; k < contacts; ++k) F[static_cast<Index>(k)] = radial_force(k, now, u, v).total;
  for (std::size_t j = 0; j < tyres; ++j) {
    const SlipLaw law = slip_law(j);
    if (!law.grips) {
      F[static_cast<Index>(contacts + j)] = 0.0;
      continue;
    }
    const double carcass = now.standing_weight > 0.0 ? carcass_stiffness(j, now) * carcass_compression(j, now, u) : 0.0;
    F[static_cast<Index>(contacts + j)] = law.cornering * slip_angle(j, now, u, v) - carcass;
  }
  if (!changes_speed_) return;
  for (std::size_t m = 0; m < longitudinal_contacts_.size(); ++m)
    F[static_cast<Index>(contacts + tyres + m)] = longitudinal_force(m, now);
}

std::vector<std::string> CoupledSystem::interaction_force_names() const {
  std::vector<std::string> names;
  for (const ContactPoint& contact : vehicle_.contacts) names.push_back(contact.name);
  for (const RollingTyre& tyre : vehicle_.rolling_tyres) names.push_back(tyre.name);
  if (changes_speed_)
    for (std::size_t k : longitudinal_contacts_) names.push_back(vehicle_.contacts[k].name + ".longitudinal");
  return names;
}

std::string CoupledSystem::unknown_name(Index i) const {
  if (i < vehicle_begin()) return reduced_ ? reduced_->unknown_name(i) : bridge_->unknown_name(i);
  const auto local = static_cast<std::size_t>(i - vehicle_begin());
  return local < vehicle_.unknown_names.size() ? vehicle_.unknown_names[local]
                                               : "vehicle unknown " + std::to_string(local);
}

}  // namespace monovbi

namespace monovbi {

void CoupledSystem::suspension_forces(double t, const Vector& u, const Vector& v, std::vector<double>& F) const {
  F.clear();
  const Index v0 = vehicle_begin();
  for (const TravelStop& stop : vehicle_.stops) F.push_back(-stop.force(weighted_sum(stop.travel, u, v0)).first);
  if (vehicle_.couplers.empty()) return;
  const Kinematics& now = kinematics(t);
  for (std::size_t c = 0; c < vehicle_.couplers.size(); ++c) {
    const Coupler& coupler = vehicle_.couplers[c];
    const Kinematics::CouplerGeometry& g = now.couplers[c];
    const auto lateral = [&](const Vector& x) {
      return weighted_sum(coupler.lateral_rear, x, v0, weighted_sum(coupler.lateral_front, x, v0));
    };
    F.push_back(coupler.tension_per_acceleration * now.acceleration +
                coupler.longitudinal_stiffness * weighted_sum(coupler.longitudinal, u, v0) +
                coupler.longitudinal_damping * weighted_sum(coupler.longitudinal, v, v0));
    F.push_back(coupler.lateral_stiffness * (lateral(u) + g.offset) + coupler.lateral_damping * (lateral(v) + g.rate));
  }
}

std::vector<std::string> CoupledSystem::suspension_force_names() const {
  std::vector<std::string> names;
  for (const TravelStop& stop : vehicle_.stops) names.push_back(stop.name + "_fy");
  for (const Coupler& coupler : vehicle_.couplers) {
    names.push_back(coupler.name + ".tension");
    names.push_back(coupler.name + ".fy");
  }
  return names;
}

}  // namespace monovbi
