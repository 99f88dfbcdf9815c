#include "model/vehicle/monorail.hpp"

#include <algorithm>
#include <array>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace monovbi {

MonorailCarParameters chongqing_jiaoxin_car(bool head, double passenger_density, double passenger_mass) {
  MonorailCarParameters car;
  car.empty_mass = head ? 26300.0 : 25900.0;  // [S]
  car.length = head ? 15.5 : 14.6;            // [S]
  constexpr double standing_share = 0.7;      // [E] of the floor area
  car.passenger_mass = passenger_density * passenger_mass * standing_share * car.length * car.width;
  return car;
}

namespace {

using Field = double MonorailCarParameters::*;
const std::vector<std::pair<std::string, Field>>& parameter_table() {
  static const std::vector<std::pair<std::string, Field>> table{
      {"empty_mass", &MonorailCarParameters::empty_mass},
      {"passenger_mass", &MonorailCarParameters::passenger_mass},
      {"bogie_mass", &MonorailCarParameters::bogie_mass},
      {"body_roll_inertia_per_kg", &MonorailCarParameters::body_roll_inertia_per_kg},
      {"body_pitch_inertia_per_kg", &MonorailCarParameters::body_pitch_inertia_per_kg},
      {"body_yaw_inertia_per_kg", &MonorailCarParameters::body_yaw_inertia_per_kg},
      {"bogie_roll_inertia", &MonorailCarParameters::bogie_roll_inertia},
      {"bogie_pitch_inertia", &MonorailCarParameters::bogie_pitch_inertia},
      {"bogie_yaw_inertia", &MonorailCarParameters::bogie_yaw_inertia},
      {"length", &MonorailCarParameters::length},
      {"width", &MonorailCarParameters::width},
      {"bogie_half_distance", &MonorailCarParameters::bogie_half_distance},
      {"axle_half_spacing", &MonorailCarParameters::axle_half_spacing},
      {"running_tyre_half_track", &MonorailCarParameters::running_tyre_half_track},
      {"guide_half_spacing", &MonorailCarParameters::guide_half_spacing},
      {"air_spring_half_spacing", &MonorailCarParameters::air_spring_half_spacing},
      {"bogie_cg_height", &MonorailCarParameters::bogie_cg_height},
      {"air_spring_height", &MonorailCarParameters::air_spring_height},
      {"body_cg_height", &MonorailCarParameters::body_cg_height},
      {"traction_height", &MonorailCarParameters::traction_height},
      {"floor_height", &MonorailCarParameters::floor_height},
      {"guide_depth", &MonorailCarParameters::guide_depth},
      {"stabilising_depth", &MonorailCarParameters::stabilising_depth},
      {"running_stiffness", &MonorailCarParameters::running_stiffness},
      {"running_damping", &MonorailCarParameters::running_damping},
      {"cornering_stiffness", &MonorailCarParameters::cornering_stiffness},
      {"aligning_stiffness", &MonorailCarParameters::aligning_stiffness},
      {"adhesion_coefficient", &MonorailCarParameters::adhesion_coefficient},
      {"guide_stiffness", &MonorailCarParameters::guide_stiffness},
      {"guide_damping", &MonorailCarParameters::guide_damping},
      {"guide_preload", &MonorailCarParameters::guide_preload},
      {"stabilising_stiffness", &MonorailCarParameters::stabilising_stiffness},
      {"stabilising_damping", &MonorailCarParameters::stabilising_damping},
      {"stabilising_preload", &MonorailCarParameters::stabilising_preload},
      {"air_vertical_stiffness", &MonorailCarParameters::air_vertical_stiffness},
      {"air_lateral_stiffness", &MonorailCarParameters::air_lateral_stiffness},
      {"air_vertical_damping", &MonorailCarParameters::air_vertical_damping},
      {"air_lateral_damping", &MonorailCarParameters::air_lateral_damping},
      {"anti_roll_stiffness", &MonorailCarParameters::anti_roll_stiffness},
      {"lateral_stop_clearance", &MonorailCarParameters::lateral_stop_clearance},
      {"lateral_stop_stiffness", &MonorailCarParameters::lateral_stop_stiffness},
      {"lateral_stop_ramp", &MonorailCarParameters::lateral_stop_ramp},
      {"carcass_lateral_stiffness", &MonorailCarParameters::carcass_lateral_stiffness}};
  return table;
}

using CouplerField = double CouplerParameters::*;
const std::vector<std::pair<std::string, CouplerField>>& coupler_table() {
  static const std::vector<std::pair<std::string, CouplerField>> table{
      {"height", &CouplerParameters::height},
      {"longitudinal_stiffness", &CouplerParameters::longitudinal_stiffness},
      {"longitudinal_damping", &CouplerParameters::longitudinal_damping},
      {"lateral_stiffness", &CouplerParameters::lateral_stiffness},
      {"lateral_damping", &CouplerParameters::lateral_damping}};
  return table;
}

/// The field of `object` named `name` in `table`, or nullptr.
template <class Struct>
double* field_named(Struct& object, const std::vector<std::pair<std::string, double Struct::*>>& table,
                    std::string_view name) {
  for (const auto& [field, member] : table)
    if (field == name) return &(object.*member);
  return nullptr;
}

template <class Struct>
std::vector<std::string> names_in(const std::vector<std::pair<std::string, double Struct::*>>& table) {
  std::vector<std::string> all;
  for (const auto& entry : table) all.push_back(entry.first);
  return all;
}

}  // namespace

double* monorail_parameter(MonorailCarParameters& car, std::string_view name) {
  return field_named(car, parameter_table(), name);
}

const std::vector<std::string>& monorail_parameter_names() {
  static const std::vector<std::string> names = names_in(parameter_table());
  return names;
}

double* coupler_parameter(CouplerParameters& couplers, std::string_view name) {
  return field_named(couplers, coupler_table(), name);
}

const std::vector<std::string>& coupler_parameter_names() {
  static const std::vector<std::string> names = names_in(coupler_table());
  return names;
}

namespace {

/// Weights of a point's displacement along a direction on one rigid body's five DOFs
/// [y, z, roll, pitch, yaw]: u = (·, y, z) + (φ, θ, ψ) × (a, b, c) for the point at (a, b, c)
/// from the centre of gravity, projected on d = (0, d_y, d_z).
std::array<double, 5> point_weights(double a, double b, double c, double d_y, double d_z) {
  // (φ,θ,ψ) × (a,b,c) = (θc − ψb, ψa − φc, φb − θa)
  return {d_y, d_z, -d_y * c + d_z * b, -d_z * a, d_y * a};
}

}  // namespace

VehicleBody::Point monorail_body_point(const MonorailCarParameters& p, int car, std::string name, double x, double y,
                                       double z) {
  const Index body = monorail_body_dof(car, 0);
  const double c = z - p.body_cg_height;
  const auto vertical = point_weights(x, y, c, 0, 1), lateral = point_weights(x, y, c, 1, 0);
  VehicleBody::Point point{std::move(name), {}, {}};
  for (int d = 0; d < 5; ++d) {
    if (vertical[d] != 0.0) point.vertical.push_back({body + d, vertical[d]});
    if (lateral[d] != 0.0) point.lateral.push_back({body + d, lateral[d]});
  }
  return point;
}

SecondaryTravel monorail_secondary_travel(const MonorailCarParameters& p, int car, int bogie) {
  const Index body = monorail_body_dof(car, 0), frame = monorail_bogie_dof(car, bogie, 0);
  const double x = bogie == 0 ? p.bogie_half_distance : -p.bogie_half_distance;  // from the body CG, forward
  // The air springs' seat height, from each one's centre of gravity, as the springs see it.
  const auto on_body = point_weights(x, 0.0, p.air_spring_height - p.body_cg_height, 1, 0);
  const auto on_bogie = point_weights(0.0, 0.0, p.air_spring_height - p.bogie_cg_height, 1, 0);
  SecondaryTravel travel;
  for (int d = 0; d < 5; ++d) {
    if (on_body[d] != 0.0) travel.lateral.push_back({body + d, on_body[d]});
    if (on_bogie[d] != 0.0) travel.lateral.push_back({frame + d, -on_bogie[d]});
  }
  travel.roll = {{body + kRoll, 1.0}, {frame + kRoll, -1.0}};
  return travel;
}

namespace {

struct TrainBuilder {
  Index unknowns = 0;
  std::vector<Triplet> stiffness, damping;
  VehicleModel vehicle;

  /// An air spring (stiffness k, damping c along d) between body point and bogie point.
  void spring(Index body, const std::array<double, 5>& at_body, Index bogie, const std::array<double, 5>& at_bogie,
              double k, double c) {
    std::vector<std::pair<Index, double>> D;
    for (int i = 0; i < 5; ++i) {
      if (at_body[i] != 0.0) D.push_back({body + i, at_body[i]});
      if (at_bogie[i] != 0.0) D.push_back({bogie + i, -at_bogie[i]});
    }
    for (auto [i, wi] : D)
      for (auto [j, wj] : D) {
        stiffness.emplace_back(i, j, k * wi * wj);
        damping.emplace_back(i, j, c * wi * wj);
      }
  }

  void tyre(const BogieId& on, std::string name, double offset, double lever, ContactSurface surface,
            Index bogie, const std::array<double, 5>& w, double k, double c, double preload) {
    ContactPoint contact;
    contact.name = std::move(name);
    contact.bogie = on;
    contact.offset = offset;
    contact.lever = lever;
    contact.surface = surface;
    for (int i = 0; i < 5; ++i)
      if (w[i] != 0.0) contact.vehicle_weights.push_back({bogie + i, w[i]});
    contact.stiffness = k, contact.damping = c, contact.preload = preload;
    vehicle.contacts.push_back(std::move(contact));
  }
};

}  // namespace

namespace {

/// The braking or traction force each coupler passes per unit acceleration of the train
/// (N per m/s², tension positive), coupler k between cars k and k + 1: the cars whose brakes
/// work take the train's whole M·a in proportion to their masses, so car k's tyres push it
/// with β_k m_k a and its couplers carry the difference from its own m_k a,
/// C_k = C_{k−1} + (β_k − 1) m_k a (docs/theory.md §4.3).
std::vector<double> coupler_tensions(const std::vector<MonorailCarParameters>& cars, const std::vector<int>& failed) {
  double total = 0.0, braked = 0.0;
  for (std::size_t k = 0; k < cars.size(); ++k) {
    total += cars[k].total_mass();
    if (std::find(failed.begin(), failed.end(), static_cast<int>(k)) == failed.end()) braked += cars[k].total_mass();
  }
  std::vector<double> tension(cars.size(), 0.0);  // the last car's "coupler" is the free end: 0
  double carried = 0.0;
  for (std::size_t k = 0; k + 1 < cars.size(); ++k) {
    const bool brakes = std::find(failed.begin(), failed.end(), static_cast<int>(k)) == failed.end();
    carried += ((brakes ? total / braked : 0.0) - 1.0) * cars[k].total_mass();
    tension[k] = carried;
  }
  return tension;
}

/// x-displacement weights of a point (a, b, c) from a body's centre of gravity over its
/// [y, z, roll, pitch, yaw]: θc − ψb.
std::array<double, 5> longitudinal_weights(double b, double c) { return {0.0, 0.0, 0.0, c, -b}; }

}  // namespace

VehicleModel make_monorail_train(const std::vector<MonorailCarParameters>& cars, double speed, double axis_depth,
                                 const TrainCoupling& coupling) {
  if (cars.empty()) throw std::invalid_argument("a train needs at least one car");
  if (coupling.couplers && cars.size() < 2) throw std::invalid_argument("couplers need a train of at least two cars");
  for (int k : coupling.failed_brakes)
    if (k < 0 || k >= static_cast<int>(cars.size()))
      throw std::invalid_argument(fmt::format("car {} has no brake to fail: the train has {} cars", k + 1, cars.size()));
  if (!coupling.failed_brakes.empty() && !coupling.couplers)
    throw std::invalid_argument("a failed brake needs couplers: the other cars brake the car through them");
  if (std::set<int>(coupling.failed_brakes.begin(), coupling.failed_brakes.end()).size() >= cars.size())
    throw std::invalid_argument("every car's brake has failed: nothing can change the train's speed");
  const std::vector<double> tension = coupler_tensions(cars, coupling.failed_brakes);
  TrainBuilder b;
  b.vehicle.description = fmt::format("{}-car straddle-monorail train", cars.size());
  b.vehicle.motion = MotionLaw::constant(speed);
  const Index n = static_cast<Index>(cars.size()) * kMonorailDofsPerCar;
  b.vehicle.mass = Vector::Zero(n);
  static constexpr const char* dof_names[] = {"uy", "uz", "roll", "pitch", "yaw"};

  // Stations: the leading contact (car 1's front guide tyre) is at offset 0; car k's body
  // centre lies half its length behind its front, the cars' bodies end to end.
  const double lead = cars[0].length / 2 - cars[0].bogie_half_distance - cars[0].guide_half_spacing;
  double car_front = 0.0;
  for (std::size_t k = 0; k < cars.size(); ++k) {
    const MonorailCarParameters& p = cars[k];
    const int car = static_cast<int>(k);
    const double body_offset = car_front + p.length / 2 - lead;  // behind the leading contact
    car_front += p.length;
    const Index body = monorail_body_dof(car, 0);
    const double M = p.body_mass();
    const std::array<double, 5> body_mass{M, M, p.body_roll_inertia_per_kg * M, p.body_pitch_inertia_per_kg * M,
                                          p.body_yaw_inertia_per_kg * M};
    for (int d = 0; d < 5; ++d) b.vehicle.mass[body + d] = body_mass[d];
    b.vehicle.curving_bodies.push_back({body, body_offset, M, body_mass[kRoll], body_mass[kYaw],
                                        axis_depth + p.body_cg_height, body_mass[kPitch]});
    const std::string car_name = fmt::format("car{}", k + 1);
    VehicleBody reported{car_name, body + kVertical, body + kLateral, body + kRoll, body + kPitch};
    for (int j = 0; j < 2; ++j)  // the floor above each bogie
      reported.points.push_back(monorail_body_point(p, car, fmt::format("floor{}", j + 1),
                                                    j == 0 ? p.bogie_half_distance : -p.bogie_half_distance, 0.0,
                                                    p.floor_height));
    b.vehicle.bodies.push_back(std::move(reported));
    for (int d = 0; d < 5; ++d) b.vehicle.unknown_names.push_back(fmt::format("{} body {}", car_name, dof_names[d]));
    // A speed change at a: the body's d'Alembert force −M·a at its centre of gravity is held
    // by the two bogies at the traction height, (M + Δ)·a/2 each, and by its couplers, whose
    // tensions C_{k−1} ahead and C_k behind differ by −Δ·a (Δ = 0 without a failed brake); each
    // force F along x at height c above the CG pitches it by c·F.
    const double passed = k == 0 ? tension[k] : tension[k] - tension[k - 1];  // Δ, kg
    const double coupler_arm = coupling.couplers ? coupling.couplers->height - p.body_cg_height : 0.0;
    b.vehicle.tangential_loads.push_back(
        {body + kPitch, (p.traction_height - p.body_cg_height) * (M + passed) - coupler_arm * passed});

    for (int j = 0; j < 2; ++j) {
      const Index bogie = monorail_bogie_dof(car, j, 0);
      const double x = j == 0 ? p.bogie_half_distance : -p.bogie_half_distance;  // from the body CG, forward
      const double bogie_offset = body_offset - x;
      const std::array<double, 5> bogie_mass{p.bogie_mass, p.bogie_mass, p.bogie_roll_inertia, p.bogie_pitch_inertia,
                                             p.bogie_yaw_inertia};
      for (int d = 0; d < 5; ++d) b.vehicle.mass[bogie + d] = bogie_mass[d];
      b.vehicle.curving_bodies.push_back({bogie, bogie_offset, p.bogie_mass, p.bogie_roll_inertia, p.bogie_yaw_inertia,
                                          axis_depth + p.bogie_cg_height, p.bogie_pitch_inertia});
      const BogieId bogie_id{car + 1, j + 1};
      const std::string bogie_name = bogie_id.name();
      for (int d = 0; d < 5; ++d) b.vehicle.unknown_names.push_back(fmt::format("{} {}", bogie_name, dof_names[d]));

      // Air springs at (±x ahead, ±b₃, seat height) between body and bogie, vertical and lateral.
      const double body_c = p.air_spring_height - p.body_cg_height, bogie_c = p.air_spring_height - p.bogie_cg_height;
      for (double side : {1.0, -1.0}) {
        const double y = side * p.air_spring_half_spacing;
        b.spring(body, point_weights(x, y, body_c, 0, 1), bogie, point_weights(0, y, bogie_c, 0, 1),
                 p.air_vertical_stiffness, p.air_vertical_damping);
        b.spring(body, point_weights(x, y, body_c, 1, 0), bogie, point_weights(0, y, bogie_c, 1, 0),
                 p.air_lateral_stiffness, p.air_lateral_damping);
      }
      // The anti-roll bar: a torsional spring on the body's roll relative to the bogie's.
      if (p.anti_roll_stiffness != 0.0)
        b.spring(body, {0, 0, 1, 0, 0}, bogie, {0, 0, 1, 0, 0}, p.anti_roll_stiffness, 0.0);
      // The lateral bump stop, on the body's lateral travel over the bogie at the air springs.
      if (p.lateral_stop_stiffness != 0.0)
        b.vehicle.stops.push_back({fmt::format("{}.lateral_stop", bogie_name),
                                   monorail_secondary_travel(p, car, j).lateral, p.lateral_stop_clearance,
                                   p.lateral_stop_stiffness, p.lateral_stop_ramp});

      // Running tyres: two axles at ±a, two tyres side by side, on the running surface.
      const double static_load = (M / 2 + p.bogie_mass) * kGravity / 4;
      const double contact_c = -p.bogie_cg_height;
      // A speed change at a: the bogie takes its own −m·a at its centre of gravity and the
      // body's −M·a/2 at the traction height; its running tyres carry both into the beam, in
      // the share of their static loads (equal here), at the running surface.
      const double carried = ((M + passed) / 2 + p.bogie_mass) / 4;  // kg per running tyre
      b.vehicle.tangential_loads.push_back(
          {bogie + kPitch, (p.traction_height - p.bogie_cg_height) * (-(M + passed) / 2) + 4 * contact_c * carried});
      for (double a : {p.axle_half_spacing, -p.axle_half_spacing})
        for (double side : {1.0, -1.0}) {
          const std::string where = fmt::format("{}_{}", a > 0 ? "front" : "rear", side > 0 ? "left" : "right");
          b.tyre(bogie_id, fmt::format("{}.running.{}", bogie_name, where), bogie_offset - a, a,
                 {ContactSurface::Kind::running, Side::left, 0.0, side * p.running_tyre_half_track}, bogie,
                 point_weights(a, side * p.running_tyre_half_track, contact_c, 0, 1), p.running_stiffness,
                 p.running_damping, static_load);
          b.vehicle.contacts.back().longitudinal_mass = carried;
          RollingTyre rolling{fmt::format("{}.running.{}.lateral", bogie_name, where), b.vehicle.contacts.size() - 1};
          const auto lateral = point_weights(a, side * p.running_tyre_half_track, contact_c, 1, 0);
          for (int d = 0; d < 5; ++d)
            if (lateral[d] != 0.0) rolling.lateral_weights.push_back({bogie + d, lateral[d]});
          rolling.heading = bogie + kYaw;
          rolling.cornering_stiffness = p.cornering_stiffness, rolling.aligning_stiffness = p.aligning_stiffness;
          rolling.carcass_stiffness = p.carcass_lateral_stiffness;
          b.vehicle.rolling_tyres.push_back(std::move(rolling));
        }
      // Guide tyres (two a side, at ±a_g) and stabilising tyres (one a side, at the
      // bogie centre) press on the side faces along their outward normals, with preload.
      for (double a : {p.guide_half_spacing, -p.guide_half_spacing})
        for (Side side : {Side::left, Side::right}) {
          const double d_y = side == Side::left ? 1.0 : -1.0;
          const std::string where = fmt::format("{}_{}", a > 0 ? "front" : "rear", side == Side::left ? "left" : "right");
          b.tyre(bogie_id, fmt::format("{}.guide.{}", bogie_name, where), bogie_offset - a, a,
                 {ContactSurface::Kind::guide_face, side, p.guide_depth}, bogie,
                 point_weights(a, 0.0, -(p.bogie_cg_height + p.guide_depth), d_y, 0), p.guide_stiffness,
                 p.guide_damping, p.guide_preload);
        }
      for (Side side : {Side::left, Side::right}) {
        const double d_y = side == Side::left ? 1.0 : -1.0;
        b.tyre(bogie_id, fmt::format("{}.stabilising.{}", bogie_name, side == Side::left ? "left" : "right"), bogie_offset, 0.0,
               {ContactSurface::Kind::stabilising_face, side, p.stabilising_depth}, bogie,
               point_weights(0.0, 0.0, -(p.bogie_cg_height + p.stabilising_depth), d_y, 0),
               p.stabilising_stiffness, p.stabilising_damping, p.stabilising_preload);
      }
    }
  }
  if (coupling.couplers) {
    // Couplers between facing ends, the cars end to end: car k's rear at −L_k/2, car k+1's
    // front at +L_{k+1}/2 from their centres of gravity, at the coupler's height.
    const CouplerParameters& c = *coupling.couplers;
    double front_offset = cars[0].length / 2 - lead;
    for (std::size_t k = 0; k + 1 < cars.size(); ++k) {
      const MonorailCarParameters &front = cars[k], &rear = cars[k + 1];
      const Index front_body = monorail_body_dof(static_cast<int>(k), 0);
      const Index rear_body = monorail_body_dof(static_cast<int>(k) + 1, 0);
      const double a_front = -front.length / 2, a_rear = rear.length / 2;
      const double c_front = c.height - front.body_cg_height, c_rear = c.height - rear.body_cg_height;
      Coupler coupler;
      coupler.name = fmt::format("coupler{}", k + 1);
      coupler.front_body = front_body, coupler.rear_body = rear_body;
      coupler.front_lever = a_front, coupler.rear_lever = a_rear;
      coupler.front_offset = front_offset;
      coupler.rear_offset = front_offset + front.length / 2 + rear.length / 2;
      front_offset = coupler.rear_offset;
      coupler.height = axis_depth + c.height;
      const auto lateral_front = point_weights(a_front, 0.0, c_front, 1, 0);
      const auto lateral_rear = point_weights(a_rear, 0.0, c_rear, 1, 0);
      const auto along_front = longitudinal_weights(0.0, c_front), along_rear = longitudinal_weights(0.0, c_rear);
      for (int d = 0; d < 5; ++d) {
        if (lateral_front[d] != 0.0) coupler.lateral_front.push_back({front_body + d, lateral_front[d]});
        if (lateral_rear[d] != 0.0) coupler.lateral_rear.push_back({rear_body + d, -lateral_rear[d]});
        if (along_front[d] != 0.0) coupler.longitudinal.push_back({front_body + d, along_front[d]});
        if (along_rear[d] != 0.0) coupler.longitudinal.push_back({rear_body + d, -along_rear[d]});
      }
      coupler.lateral_stiffness = c.lateral_stiffness, coupler.lateral_damping = c.lateral_damping;
      coupler.longitudinal_stiffness = c.longitudinal_stiffness, coupler.longitudinal_damping = c.longitudinal_damping;
      coupler.tension_per_acceleration = tension[k];
      b.spring(front_body, lateral_front, rear_body, lateral_rear, c.lateral_stiffness, c.lateral_damping);
      b.spring(front_body, along_front, rear_body, along_rear, c.longitudinal_stiffness, c.longitudinal_damping);
      b.vehicle.couplers.push_back(std::move(coupler));
    }
  }
  b.vehicle.stiffness.resize(n, n);
  b.vehicle.stiffness.setFromTriplets(b.stiffness.begin(), b.stiffness.end());
  b.vehicle.damping.resize(n, n);
  b.vehicle.damping.setFromTriplets(b.damping.begin(), b.damping.end());
  return b.vehicle;
}

}  // namespace monovbi
