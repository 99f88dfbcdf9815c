#include "model/vehicle/vehicle_modes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>

namespace monovbi {

std::vector<VehicleMode> vehicle_modes(const VehicleModel& vehicle) {
  Eigen::MatrixXd K = Eigen::MatrixXd(vehicle.stiffness);
  for (const ContactPoint& c : vehicle.contacts)
    for (auto [i, wi] : c.vehicle_weights)
      for (auto [j, wj] : c.vehicle_weights) K(i, j) += c.stiffness * wi * wj;
  const Vector inv_sqrt_m = vehicle.mass.cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(inv_sqrt_m.asDiagonal() * K * inv_sqrt_m.asDiagonal());
  if (solver.info() != Eigen::Success) throw std::runtime_error("vehicle modes: eigensolver failed");
  std::vector<VehicleMode> modes;
  for (Index j = 0; j < K.rows(); ++j) {
    const Vector phi = solver.eigenvectors().col(j);  // mass-weighted: the shares are φ²
    VehicleMode mode;
    mode.frequency_hz = std::sqrt(std::max(solver.eigenvalues()[j], 0.0)) / (2 * std::numbers::pi);
    mode.share = phi.cwiseAbs2().maxCoeff(&mode.dominant) / phi.squaredNorm();
    mode.shape = inv_sqrt_m.cwiseProduct(phi);
    modes.push_back(std::move(mode));
  }
  return modes;
}

}  // namespace monovbi
