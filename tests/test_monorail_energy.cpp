// A train standing still (v = 0) on the undamped viaduct, all dampers removed, released
// from a perturbed state: the total energy of vehicle and bridge about their static
// equilibrium, ½vᵀMv + ½(u − u_s)ᵀK(u − u_s), is conserved to the integrator's accuracy —
// exactly (round-off) by average-acceleration Newmark, which conserves the energy of a
// linear system, and to its tolerance by IDA. A coupling term with the wrong sign or a
// force missing from one side would make the energy drift.

#include <Eigen/SparseLU>
#include <gtest/gtest.h>

#include "model/coupled_system.hpp"
#include "model/vehicle/monorail.hpp"
#include "solvers/integrator.hpp"
#include "tests/support/sections.hpp"

namespace monovbi {
namespace {

TEST(MonorailEnergy, StandingTrainConservesEnergy) {
  BridgeSpec spec;
  spec.spans = {20.0, 20.0, 20.0};
  spec.elements_per_span = 8;
  spec.section = testing::pc_track_beam();
  MonorailCarParameters car = chongqing_jiaoxin_car(true);
  for (const char* name : {"running_damping", "guide_damping", "stabilising_damping", "air_vertical_damping",
                           "air_lateral_damping"})
    *monorail_parameter(car, name) = 0.0;
  VehicleModel train = make_monorail_train({car, car}, 0.0);
  for (ContactPoint& c : train.contacts) c.offset -= 40.0;  // both cars on the bridge (v = 0: stations fixed)
  CoupledSystem system(std::make_shared<const Bridge>(spec), std::move(train));
  const Index n = system.size();
  const Vector zero = Vector::Zero(n);
  SparseMatrix K;
  system.tangent(0.0, zero, zero, {0, 0, 1}, K);
  Vector r0(n);
  system.residual(0.0, zero, zero, zero, r0);
  Eigen::SparseLU<SparseMatrix> lu(K);
  const Vector static_state = lu.solve(-r0);
  std::srand(3);
  const Vector perturbation = Vector::Random(n) * 1e-4;
  const Vector u0 = static_state + perturbation;
  auto energy = [&](const Vector& u, const Vector& v) {
    const Vector du = u - static_state;
    return 0.5 * v.dot(system.mass_diagonal().cwiseProduct(v)) + 0.5 * du.dot(K * du);
  };
  const double E0 = energy(u0, zero);
  std::vector<double> times;
  for (int k = 0; k <= 200; ++k) times.push_back(k * 1e-3);
  for (const auto& [name, tolerance] : {std::pair{"newmark", 1e-9}, std::pair{"ida", 5e-4}}) {
    IntegratorOptions options;
    options.name = name;
    options.dt = 1e-4;
    options.rtol = 1e-6;
    double worst = 0.0;
    make_integrator(options)->integrate(system, u0, zero, times, [&](double, const Vector& u, const Vector& v, const Vector&) {
      worst = std::max(worst, std::abs(energy(u, v) / E0 - 1));
    });
    EXPECT_LT(worst, tolerance) << name;
    std::cout << name << ": largest relative energy change over 0.2 s " << worst << "\n";
  }
}

}  // namespace
}  // namespace monovbi
