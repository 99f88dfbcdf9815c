#pragma once
// Vehicle models in their own unknowns: diagonal mass, internal suspension stiffness and
// damping, and the contact points through which they load the bridge.

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/linear_algebra.hpp"
#include "model/bridge/bridge.hpp"
#include "model/vehicle/motion_law.hpp"

namespace monovbi {

/// Where on the girder a contact acts, and along which direction its compression is
/// measured (docs/theory.md §4): the axis (validation vehicles: global vertical), the
/// running surface (the section's up), or a side face (its outward normal) at a depth
/// below the running surface. Each reads its own track irregularity profile.
struct ContactSurface {
  enum class Kind { axis_vertical, running, guide_face, stabilising_face } kind = Kind::axis_vertical;
  Side side = Side::left;   ///< faces only
  double below_top = 0.0;   ///< m, faces only
  double across = 0.0;      ///< m, running surface only: the tyre's lateral position (+y left)
};

/// The bogie a tyre is mounted on, car and bogie counted from 1 in travel order; {0, 0} for a
/// contact on no bogie.
struct BogieId {
  int car = 0;
  int bogie = 0;
  /// "car1.bogie2": the prefix of the bogie's unknowns, tyres and per-bogie outputs.
  [[nodiscard]] std::string name() const {
    return "car" + std::to_string(car) + ".bogie" + std::to_string(bogie);
  }
};

/// A radial spring–damper between a point of the vehicle and the bridge surface under it.
/// Its compression is g = w_surface − q_vehicle along the surface's direction; it pushes
/// the vehicle with F = preload + k·g + c·ġ and the bridge with −F.
struct ContactPoint {
  std::string name{};   ///< e.g. "car1.bogie2.guide.rear_left"
  double offset = 0.0;  ///< m behind the leading contact: station s(t) = v·t − offset
  ContactSurface surface{};
  /// q = Σ weight·u[index] over the vehicle's unknowns (vehicle-local indices).
  std::vector<std::pair<Index, double>> vehicle_weights{};
  double stiffness = 0.0;  ///< N/m
  double damping = 0.0;    ///< N·s/m
  double preload = 0.0;    ///< N, static compression (the weight share it carries)
  /// m, the contact's station minus its body's (a tyre ahead of its bogie's centre > 0):
  /// on a curve the surface there is offset from the body's frame (docs/theory.md §4).
  double lever = 0.0;
  /// A unilateral tyre cannot pull: it lifts off where its force would fall below zero and
  /// lands where it would rise above (a mode of the system, docs/theory.md §4.2).
  bool unilateral = false;
  BogieId bogie{};  ///< the bogie it is mounted on (monorail trains)
  /// kg: the mass whose tangential inertia this tyre carries into the surface (a running
  /// tyre). When the train's speed changes at a, the surface pushes it with m·a along the
  /// track and the girder takes −m·a there (docs/theory.md §4.3); 0 for tyres that carry none.
  double longitudinal_mass = 0.0;
};

/// A rolling tyre's lateral slip (docs/theory.md §4.1): the slip angle
/// α = (ẏ_patch − ẏ_surface)/v − ψ − κ·lever is the angle between the contact patch's
/// velocity over the surface material and the tyre's heading (the curvilinear frame turns
/// at −vκ, which moves a patch a lever ahead by −vκ·lever). The surface pushes the tyre with
/// F = −K_α·α along the running surface's lateral direction and twists it with the
/// self-aligning torque M = K'_α·α about the surface normal; the bridge takes both back.
/// Defined for a rolling tyre only: a train at rest (v = 0) has none of these forces.
struct RollingTyre {
  std::string name{};          ///< e.g. "car1.bogie2.running.rear_left.lateral"
  std::size_t contact = 0;     ///< the tyre's radial ContactPoint: its station, lever and surface
  /// The patch's displacement along the running surface's lateral direction, over the
  /// vehicle's unknowns (vehicle-local indices).
  std::vector<std::pair<Index, double>> lateral_weights{};
  Index heading = -1;               ///< vehicle-local yaw unknown of the tyre's body
  double cornering_stiffness = 0.0;  ///< K_α, N/rad
  double aligning_stiffness = 0.0;   ///< K'_α, N·m/rad
  /// N/m: the carcass' lateral stiffness of a standing tyre, whose patch sticks to the
  /// surface. It takes over as the slip forces fade out below CoupledSystem::kSlipFadeSpeed
  /// (weight 1 − v/v_fade), so that a bogie stands on its tyres (docs/theory.md §4.1); 0: none.
  double carcass_stiffness = 0.0;
};

/// A bump stop on a travel of the suspension: free within ±clearance, then a progressive
/// spring whose stiffness grows linearly from 0 to `stiffness` over `ramp` and stays there
/// (docs/theory.md §6, "Lateral stops"). Its force, F(q) with q the travel, is C¹: the
/// adaptive integrators and the Newton iterations see a continuous tangent.
struct TravelStop {
  std::string name{};  ///< e.g. "car1.bogie2.lateral_stop"
  /// The travel q = Σ weight·u over the vehicle's unknowns (vehicle-local indices), m.
  std::vector<std::pair<Index, double>> travel{};
  double clearance = 0.0;  ///< m, free travel either way
  double stiffness = 0.0;  ///< N/m, once fully engaged
  double ramp = 0.0;       ///< m, travel past the clearance over which the stiffness builds up (> 0)

  /// The stop's force F(q) against the travel (N, the sign of q) and its derivative dF/dq.
  [[nodiscard]] std::pair<double, double> force(double q) const {
    const double e = std::abs(q) - clearance;
    if (e <= 0.0) return {0.0, 0.0};
    const double sign = q > 0.0 ? 1.0 : -1.0;
    if (e < ramp) return {sign * stiffness * e * e / (2 * ramp), stiffness * e / ramp};
    return {sign * stiffness * (e - ramp / 2), stiffness};
  }
  /// Its potential energy at travel q (J), ∫F dq from 0.
  [[nodiscard]] double energy(double q) const {
    const double e = std::abs(q) - clearance;
    if (e <= 0.0) return 0.0;
    if (e < ramp) return stiffness * e * e * e / (6 * ramp);
    return stiffness * (e * e / 2 - ramp * e / 2 + ramp * ramp / 6);
  }
};

/// A coupler between two neighbouring car bodies, at their facing ends: its lateral
/// spring–damper acts on the ends' lateral displacement relative to each other, measured from
/// the track's centreline at the joint (a curve puts each end off its body's frame by the
/// chord offset, docs/theory.md §6, "Couplers"). Its longitudinal force is the train's
/// quasi-static share of the speed change plus its draft gear's spring on the ends' pitch
/// travel (the cars have no longitudinal unknowns); both springs are in the vehicle's
/// stiffness and damping, this record serves the curve's offsets and the output.
struct Coupler {
  std::string name{};  ///< "coupler1" between cars 1 and 2
  Index front_body = 0, rear_body = 0;  ///< vehicle-local first unknowns of the two bodies
  double front_lever = 0.0;  ///< m, the joint ahead of the front body's centre of gravity (< 0: behind it)
  double rear_lever = 0.0;   ///< m, the joint ahead of the rear body's centre of gravity (> 0)
  double front_offset = 0.0, rear_offset = 0.0;  ///< m, the bodies' offsets behind the leading contact
  double height = 0.0;       ///< m, the joint above the girder's centroid axis (the cant axis)
  /// The ends' relative lateral travel (front minus rear, m) as weights over the vehicle's
  /// unknowns, the front body's and the rear body's (negated) apart, and their relative
  /// longitudinal travel (front minus rear, m).
  std::vector<std::pair<Index, double>> lateral_front{}, lateral_rear{}, longitudinal{};
  double lateral_stiffness = 0.0, lateral_damping = 0.0;            ///< N/m, N·s/m
  double longitudinal_stiffness = 0.0, longitudinal_damping = 0.0;  ///< N/m, N·s/m
  /// kg: the coupler's tension per unit acceleration of the train (N per m/s²): the
  /// braking or traction force it passes between cars whose own shares differ from their
  /// masses' (a failed brake), positive pulling the cars together.
  double tension_per_acceleration = 0.0;
};

/// A rigid body moving with the train in the curvilinear track frame, whose curve terms
/// (centrifugal and gravity components, the frame's roll and yaw accelerations) the
/// coupled system applies at its station (docs/theory.md §4).
struct CurvingBody {
  Index first_unknown = 0;  ///< vehicle-local index of its [y, z, roll, pitch, yaw]
  double offset = 0.0;      ///< m behind the leading contact
  double mass = 0.0;        ///< kg
  double roll_inertia = 0.0, yaw_inertia = 0.0;  ///< kg·m²
  double height = 0.0;      ///< m, centre of gravity above the girder's centroid axis (the cant axis)
  double pitch_inertia = 0.0;  ///< kg·m², for the frame's gyroscopic terms
};

/// A rigid body whose accelerations are reported (car{k}.az, car{k}.ay): the vehicle-local
/// unknowns of its vertical and lateral motion at the centre of gravity, −1 if it has none.
struct VehicleBody {
  std::string name;
  Index vertical = -1;  ///< its unknowns (−1: none): vertical and lateral displacement (m) at the CG
  Index lateral = -1;
  Index roll = -1;      ///< rad, about the track's tangent
  Index pitch = -1;     ///< rad, about the track's lateral axis (+ nose down)
  /// Further points of the body whose accelerations are reported as {name}.{point}.az/.ay
  /// (the floor above each bogie): weights over the vehicle's unknowns.
  struct Point {
    std::string name;
    std::vector<std::pair<Index, double>> vertical, lateral;
  };
  std::vector<Point> points{};
};

/// Unknowns are displacements from the static equilibrium on a rigid, smooth track, so
/// gravity appears only through the contact preloads.
struct VehicleModel {
  std::string description;
  MotionLaw motion;  ///< the leading contact's station, speed and acceleration along the track
  Vector mass;                      ///< kg or kg·m², diagonal
  SparseMatrix stiffness, damping;  ///< internal suspension (not the contacts)
  std::vector<std::string> unknown_names;
  std::vector<ContactPoint> contacts;
  std::vector<RollingTyre> rolling_tyres;   ///< lateral slip of some contacts (monorail running tyres)
  std::vector<VehicleBody> bodies;
  std::vector<CurvingBody> curving_bodies;  ///< empty for the validation vehicles
  /// The generalised loads of a speed change, per unit tangential acceleration (kg·m for a
  /// rotation): each body's d'Alembert force −m·a at its centre of gravity and the
  /// longitudinal forces its neighbours and tyres pass to it, as moments about its centre of
  /// gravity (the unknowns have no longitudinal motion). At acceleration a, unknown i gets
  /// a·coefficient (docs/theory.md §4.3).
  std::vector<std::pair<Index, double>> tangential_loads;
  std::vector<TravelStop> stops;      ///< the suspension's bump stops (monorail: lateral, per bogie)
  std::vector<Coupler> couplers;      ///< between neighbouring cars, in travel order; empty: none
  /// The curvilinear frame's Coriolis and gyroscopic terms on the curving bodies: forces
  /// linear in their velocities, off by default as in the source paper (docs/theory.md §6).
  bool coriolis = false;

  [[nodiscard]] Index unknowns() const { return static_cast<Index>(mass.size()); }
  /// m: distance from the leading to the trailing contact.
  [[nodiscard]] double length() const;
};

/// A constant downward force crossing the bridge (Frýba 1972) at a constant speed (m/s):
/// no unknowns, no body, no inertia.
VehicleModel make_moving_force(double force, double speed);

/// One mass on a spring and damper over one contact point (Yang & Yau 1997), starting in
/// static equilibrium: the spring carries its weight as preload, and its contact the mass's
/// tangential inertia. At a constant speed (m/s).
VehicleModel make_sprung_mass(double mass, double stiffness, double damping, double speed);

inline constexpr double kGravity = 9.81;  ///< m/s²

}  // namespace monovbi
