#include "model/vehicle/vehicle.hpp"

#include <algorithm>

namespace monovbi {

double VehicleModel::length() const {
  double longest = 0.0;
  for (const ContactPoint& c : contacts) longest = std::max(longest, c.offset);
  return longest;
}

VehicleModel make_moving_force(double force, double speed) {
  VehicleModel vehicle;
  vehicle.description = "moving force";
  vehicle.motion = MotionLaw::constant(speed);
  vehicle.stiffness.resize(0, 0);
  vehicle.damping.resize(0, 0);
  vehicle.contacts.push_back({.preload = force});
  return vehicle;
}

VehicleModel make_sprung_mass(double mass, double stiffness, double damping, double speed) {
  VehicleModel vehicle;
  vehicle.description = "sprung mass";
  vehicle.motion = MotionLaw::constant(speed);
  vehicle.mass = Vector::Constant(1, mass);
  vehicle.stiffness.resize(1, 1);
  vehicle.damping.resize(1, 1);
  vehicle.unknown_names = {"car1 uz"};
  vehicle.contacts.push_back({.vehicle_weights = {{0, 1.0}},
                              .stiffness = stiffness,
                              .damping = damping,
                              .preload = mass * kGravity,
                              .longitudinal_mass = mass});
  vehicle.bodies.push_back({.name = "car1", .vertical = 0});
  return vehicle;
}

}  // namespace monovbi
