#pragma once
// The straddle-monorail car of the source paper (§2.1, §2.3): a body and two bogies, each
// with lateral, vertical, roll, pitch and yaw DOF (15 per car), an air-spring secondary
// suspension, and per bogie 4 running, 4 guide and 2 stabilising rubber tyres on the track
// beam. Unknowns are displacements (m) and rotations (rad) from the static equilibrium on
// a straight, rigid, smooth track, in each body's track frame (x along the track, y to
// the left of travel, z up; roll about x, pitch about y, yaw about z).
//
// Every parameter carries its provenance (docs/vehicle.md):
// [S] sourced, [D] derived from sourced values, [E] an engineering estimate to replace
// with real data.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/vehicle/vehicle.hpp"

namespace monovbi {

/// One car's parameters, SI units.
struct MonorailCarParameters {
  // Masses and inertias
  double empty_mass = 26300.0;          ///< kg, car empty [S] (head 26.3 t, middle 25.9 t)
  double passenger_mass = 0.0;          ///< kg, added to the body [D] from density × area
  double bogie_mass = 4000.0;           ///< kg [E]
  double body_roll_inertia_per_kg = 1.866;    ///< m², I_x/M of a 14.8 × 2.9 × 3.74 m box [D/E]
  double body_pitch_inertia_per_kg = 19.42;   ///< m², I_y/M [D/E]
  double body_yaw_inertia_per_kg = 18.95;     ///< m², I_z/M [D/E]
  double bogie_roll_inertia = 2400.0;   ///< kg·m² [E]
  double bogie_pitch_inertia = 4100.0;  ///< kg·m² [E]
  double bogie_yaw_inertia = 4300.0;    ///< kg·m² [E]
  // Geometry
  double length = 15.5;                 ///< m, over the body [S] (head 15.5, middle 14.6)
  double width = 2.98;                  ///< m, body [S]
  double bogie_half_distance = 4.8;     ///< m, body CG to each bogie centre [E] (9.6 m apart)
  double axle_half_spacing = 0.75;      ///< m, bogie centre to each axle [E] (1.5 m)
  double running_tyre_half_track = 0.225;  ///< m, running tyres side by side at ±this [E]
  double guide_half_spacing = 1.25;     ///< m, bogie centre to each guide tyre [E] (2.5 m)
  double air_spring_half_spacing = 0.9; ///< m, b₃ [E]
  double bogie_cg_height = 0.5;         ///< m above the running surface [E]
  double air_spring_height = 1.0;       ///< m above the running surface [E]
  double body_cg_height = 2.1;          ///< m above the running surface [E]
  /// m above the running surface, where the body's longitudinal force enters each bogie (the
  /// centre pivot and traction link) [E]
  double traction_height = 0.5;
  double floor_height = 1.13;           ///< m above the running surface [S]
  double guide_depth = 0.35;            ///< m below the running surface, guide tyre axis [E]
  double stabilising_depth = 1.2;       ///< m below the running surface [E]
  // Tyres (per tyre)
  double running_stiffness = 1.2e6;     ///< N/m radial [D]
  double running_damping = 4.0e3;       ///< N·s/m [E]
  double cornering_stiffness = 9.37e3;  ///< N/rad [S, doubtful: Wen & Du 2014]
  double aligning_stiffness = 3.5e3;    ///< N·m/rad [E]
  /// μ, rubber running tyres on a concrete beam: the largest |a| the train may have is μ·g
  /// [E] (dry concrete gives 0.6–0.8, wet 0.4–0.5: the wet value, on the safe side)
  double adhesion_coefficient = 0.45;
  double guide_stiffness = 0.8e6;       ///< N/m [E]
  double guide_damping = 3.0e3;         ///< N·s/m [E]
  double guide_preload = 7.5e3;         ///< N [E]
  double stabilising_stiffness = 0.8e6; ///< N/m [E]
  double stabilising_damping = 3.0e3;   ///< N·s/m [E]
  double stabilising_preload = 7.5e3;   ///< N [E]
  // Air springs (per spring)
  double air_vertical_stiffness = 0.40e6;  ///< N/m [D]
  double air_lateral_stiffness = 0.25e6;   ///< N/m [D]
  double air_vertical_damping = 30.0e3;    ///< N·s/m [E]
  double air_lateral_damping = 30.0e3;     ///< N·s/m [E]
  // Secondary suspension's limits (per bogie; docs/provenance.md for the estimates)
  /// N·m/rad: the anti-roll bar's torsional stiffness between body and bogie. The source
  /// paper's car has none, and the preset keeps it so (0); kEstimatedAntiRollStiffness is
  /// the estimate for a real car [E] (docs/vehicle.md, "Limits of the suspension").
  double anti_roll_stiffness = 0.0;
  /// m: the free lateral travel of the body over the bogie at the air springs' height, either
  /// way, before the lateral bump stop touches [E] (the upper end of 20–40 mm)
  double lateral_stop_clearance = 0.040;
  /// N/m: the lateral bump stop's stiffness once fully engaged [E]
  double lateral_stop_stiffness = 2.0e6;
  /// m: the stop's travel from first touch to full stiffness (a progressive rubber stop) [E]
  double lateral_stop_ramp = 0.010;
  /// N/m per running tyre: the carcass' lateral stiffness of a standing tyre [E]
  double carcass_lateral_stiffness = 0.5e6;

  [[nodiscard]] double body_mass() const { return empty_mass - 2 * bogie_mass + passenger_mass; }
  [[nodiscard]] double total_mass() const { return empty_mass + passenger_mass; }
};

/// N·m/rad per bogie [E]: an anti-roll bar for the preset's car, which brings the body's roll
/// over its bogies per unit of lateral acceleration to that of metro cars with bars
/// (docs/vehicle.md, "Limits of the suspension").
inline constexpr double kEstimatedAntiRollStiffness = 1.5e6;

/// The couplers between neighbouring cars (docs/vehicle.md, "Couplers"): draft gears along
/// the track, a centring spring across it, at one height. All values are estimates [E].
struct CouplerParameters {
  double height = 1.0;                    ///< m above the running surface [E], at the underframe
  double longitudinal_stiffness = 10.0e6; ///< N/m, draft gear [E]: about 300 kN over 30 mm
  double longitudinal_damping = 20.0e3;   ///< N·s/m, draft gear [E]
  double lateral_stiffness = 0.2e6;       ///< N/m, centring spring and gangway [E]
  double lateral_damping = 0.0;           ///< N·s/m [E]: no inter-car damper
};

/// The couplers' parameters by name ("height", "longitudinal_stiffness", …), as
/// monorail_parameter() for a car; nullptr for another name.
double* coupler_parameter(CouplerParameters& couplers, std::string_view name);
const std::vector<std::string>& coupler_parameter_names();

/// How a train is coupled and braked: couplers between its cars (none: independent cars, as
/// in the source paper), and the cars (0-based) whose brakes have failed, whose share of a
/// speed change the others' running tyres take through the couplers.
struct TrainCoupling {
  std::optional<CouplerParameters> couplers{};
  std::vector<int> failed_brakes{};
};

/// The preset `chongqing-jiaoxin` (Hitachi large straddle type, Chongqing Line 2 =
/// Osaka 2000 series): a head or middle car loaded with `passenger_density` persons/m²
/// of `passenger_mass` kg standing on 70 % [E] of the body's floor area.
MonorailCarParameters chongqing_jiaoxin_car(bool head, double passenger_density = 9.0,
                                            double passenger_mass = 50.0);

/// The field of `car` called `name` (as in the struct, e.g. "bogie_mass"), or nullptr: how
/// a scenario's [vehicle.parameters] table overrides any parameter.
double* monorail_parameter(MonorailCarParameters& car, std::string_view name);
/// Every name monorail_parameter() accepts, in declaration order.
const std::vector<std::string>& monorail_parameter_names();

/// DOF offsets inside a car's 15: body, front bogie, rear bogie, each [y, z, roll, pitch, yaw].
enum MonorailDof : int { kLateral = 0, kVertical = 1, kRoll = 2, kPitch = 3, kYaw = 4 };
inline constexpr int kMonorailDofsPerCar = 15;
inline constexpr int kFrontBogie = 5, kRearBogie = 10;

/// The kinds of tyre in VehicleModel::contacts, in this order per bogie: 4 running
/// (front-left, front-right, rear-left, rear-right), 4 guide (front-left, front-right,
/// rear-left, rear-right), 2 stabilising (left, right).
enum class TyreKind { running, guide, stabilising };

/// A train of cars in travel order, spaced by their body lengths, independent or coupled
/// (`coupling`); the leading contact is car 1's front guide tyre. Its contacts are the tyres'
/// radial spring–dampers (running tyres on the running surface, guide and stabilising
/// tyres on the side faces, with preload), and its bodies are the car bodies.
/// `axis_depth` is the running surface's height above the girder's centroid (half the
/// beam's depth), for the curve terms' lever arms.
VehicleModel make_monorail_train(const std::vector<MonorailCarParameters>& cars, double speed,
                                 double axis_depth = 0.75, const TrainCoupling& coupling = {});

/// Index of car c's (0-based) body DOF d, bogie b (0 front, 1 rear) DOF d in the train.
[[nodiscard]] inline Index monorail_body_dof(int car, int dof) { return car * kMonorailDofsPerCar + dof; }

/// A point of car `car`'s body (0-based), x forward of its centre of gravity, y toward +y
/// (the outside of a right-hand curve), z above the running surface (m), rigid with the
/// body: its vertical and lateral displacement as weights over the vehicle's unknowns.
VehicleBody::Point monorail_body_point(const MonorailCarParameters& car_parameters, int car, std::string name,
                                       double x, double y, double z);
[[nodiscard]] inline Index monorail_bogie_dof(int car, int bogie, int dof) {
  return car * kMonorailDofsPerCar + (bogie == 0 ? kFrontBogie : kRearBogie) + dof;
}

/// The secondary suspension's travel over bogie `bogie` (0 front, 1 rear) of car `car`
/// (0-based), as weights over the vehicle's unknowns: the body's lateral displacement
/// relative to the bogie at the air springs' height above the bogie's centre (m, toward +y),
/// and the body's roll relative to the bogie's (rad, positive lifting +y). Zero at the
/// static equilibrium on a rigid, smooth track, as the unknowns are.
struct SecondaryTravel {
  std::vector<std::pair<Index, double>> lateral, roll;
};
SecondaryTravel monorail_secondary_travel(const MonorailCarParameters& car_parameters, int car, int bogie);

}  // namespace monovbi
