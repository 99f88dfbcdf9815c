#pragma once
// Natural modes of a vehicle alone on a rigid track: its suspension and its tyres' stiffness.

#include <vector>

#include "core/linear_algebra.hpp"
#include "model/vehicle/vehicle.hpp"

namespace monovbi {

/// A mode of the vehicle alone on a rigid track, M ü + (K_suspension + Σ k BᵀB) u = 0.
struct VehicleMode {
  double frequency_hz = 0.0;
  Index dominant = 0;   ///< the vehicle unknown with the largest share of the modal mass
  double share = 0.0;   ///< that share
  Vector shape;         ///< mass-normalised, over the vehicle's unknowns
};

/// All modes of the vehicle on a rigid track, ascending (dense: a train has 15 per car).
std::vector<VehicleMode> vehicle_modes(const VehicleModel& vehicle);

}  // namespace monovbi
