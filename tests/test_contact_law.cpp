// One tyre constant changed on the shipped viaduct — the running tyres' radial stiffness —
// and every reader of a contact's force follows it, on the reduced bridge and on the
// finite-element one: the residual changes by the spring force the change implies, the
// tangent (the reduced bridge's dense one, the finite-element bridge's sparse one) is still
// the residual's derivative, the vehicle's own block of the staggered scheme moves with it,
// and girder_loads and interaction_forces carry the forces the residual applies.

#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "model/coupled_system.hpp"
#include "tests/support/run_scenario.hpp"
#include "tests/support/tangent_check.hpp"

namespace monovbi {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
constexpr double kStiffnessScale = 1.5;  // the running tyres' k becomes 1.5 k
constexpr double kStep = 1e-4;           // the finite differences' step (m, m/s, rad, rad/s)

bool runs_on_top(const ContactPoint& contact) { return contact.surface.kind == ContactSurface::Kind::running; }

/// The systems here borrow the simulation's bridge, reduction and irregularity.
template <class T>
std::shared_ptr<const T> borrowed(const T* object) {
  return std::shared_ptr<const T>(std::shared_ptr<const T>{}, object);
}

/// The shipped viaduct with bridge.reduction = `reduction`, built once per process.
const Simulation& viaduct(const std::string& reduction) {
  static std::map<std::string, std::unique_ptr<const Simulation>> built;
  std::unique_ptr<const Simulation>& simulation = built[reduction];
  if (!simulation)
    simulation = std::make_unique<const Simulation>(load_scenario(
        testing::scenario_path("jiaoxin.toml"), {parse_override("bridge.reduction=\"" + reduction + "\"")}));
  return *simulation;
}

/// The viaduct's coupled system with another vehicle on it.
std::unique_ptr<const CoupledSystem> with_vehicle(const Simulation& simulation, VehicleModel vehicle) {
  const CoupledSystem& system = simulation.system();
  return std::make_unique<const CoupledSystem>(borrowed(&system.bridge()), std::move(vehicle),
                                               simulation.scenario().rigid_bridge, borrowed(simulation.irregularity()),
                                               borrowed(system.reduced()));
}

/// The vehicle with each running tyre's radial law changed by `change`.
template <class Change>
VehicleModel with_running_tyres(VehicleModel vehicle, Change&& change) {
  for (ContactPoint& contact : vehicle.contacts)
    if (runs_on_top(contact)) change(contact);
  return vehicle;
}

Vector random_state(Index n, unsigned seed, double scale) {
  std::srand(seed);
  return Vector::Random(n) * scale;
}

/// Loads on the girder as generalised forces on the bridge's unknowns, read through the
/// rows the contacts read (Bridge::interpolate, or the reduction's surface rows).
Vector on_bridge_unknowns(const CoupledSystem& system, const std::vector<GirderLoad>& loads) {
  Vector f = Vector::Zero(system.vehicle_begin());
  SurfaceRow row;
  for (const GirderLoad& load : loads) {
    if (system.reduced()) system.reduced()->surface_row(load.station, load.point, row);
    else row.assign(system.bridge().interpolate(load.station, load.point));
    for (std::size_t m = 0; m < row.size(); ++m) f[row.unknown[m]] += load.along * row.value[m] + load.turning * row.slope[m];
  }
  return f;
}

/// The base train, the train with the changed constant, and what the change alone implies:
/// at each running tyre a spring of the stiffness added, Δk, with no damper and no preload,
/// whose force is Δk·g at the tyre's compression g.
class ContactLaw : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    const Simulation& simulation = viaduct(GetParam());
    const VehicleModel& vehicle = simulation.system().vehicle();
    base_ = with_vehicle(simulation, vehicle);
    const VehicleModel stiffer = with_running_tyres(vehicle, [](ContactPoint& c) { c.stiffness *= kStiffnessScale; });
    changed_ = with_vehicle(simulation, stiffer);
    VehicleModel added = stiffer;
    for (std::size_t k = 0; k < added.contacts.size(); ++k) {
      ContactPoint& contact = added.contacts[k];
      if (!runs_on_top(contact)) continue;
      contact.stiffness -= vehicle.contacts[k].stiffness;
      contact.damping = 0.0;
      contact.preload = 0.0;
    }
    added_ = with_vehicle(simulation, std::move(added));
    // The train mid-bridge, in a state off equilibrium (so that no entry of the residual is
    // a cancellation of large terms).
    const double length = simulation.system().bridge().length(), train = vehicle.length();
    t_ = 0.5 * (length + train) / vehicle.motion.speed(0.0);
    const Index n = base_->size();
    u_ = random_state(n, 1, 1e-3), v_ = random_state(n, 2, 1e-2), a_ = random_state(n, 3, 1e-1);
  }

  std::unique_ptr<const CoupledSystem> base_, changed_, added_;
  double t_ = 0.0;
  Vector u_, v_, a_;
};

// The interaction forces change by Δk·g at each running tyre and nowhere else; the residual's
// vehicle rows by −Σ w·Δk·g (the vehicle's weights), its bridge rows by what girder_loads
// says the girder takes; and girder_loads carries the forces interaction_forces reports.
TEST_P(ContactLaw, ResidualChangesByTheSpringForceOfTheChange) {
  const VehicleModel& vehicle = base_->vehicle();
  const std::size_t contacts = vehicle.contacts.size();
  Vector F_base, F_changed, F_added;
  base_->interaction_forces(t_, u_, v_, F_base);
  changed_->interaction_forces(t_, u_, v_, F_changed);
  added_->interaction_forces(t_, u_, v_, F_added);
  ASSERT_EQ(F_base.size(), F_changed.size());
  // F = P + k·g + c·ġ, each term rounded: two such forces differ by their terms' difference
  // to within a few ε of the largest force.
  const double force_scale = std::max(F_base.cwiseAbs().maxCoeff(), F_changed.cwiseAbs().maxCoeff());
  const double force_tolerance = 8 * kEpsilon * force_scale;
  int running = 0;
  for (std::size_t k = 0; k < contacts; ++k) {
    const auto K = static_cast<Index>(k);
    const double implied = runs_on_top(vehicle.contacts[k]) ? F_added[K] : 0.0;
    running += runs_on_top(vehicle.contacts[k]) ? 1 : 0;
    EXPECT_NEAR(F_changed[K] - F_base[K], implied, force_tolerance) << vehicle.contacts[k].name;
  }
  ASSERT_GT(running, 0);
  EXPECT_GT(F_added.head(static_cast<Index>(contacts)).cwiseAbs().maxCoeff(), 1e3 * force_tolerance);  // a change to see
  for (Index e = static_cast<Index>(contacts); e < F_base.size(); ++e)  // slip and longitudinal forces: untouched
    EXPECT_EQ(F_changed[e], F_base[e]) << base_->interaction_force_names()[static_cast<std::size_t>(e)];

  Vector r_base(base_->size()), r_changed(base_->size());
  base_->residual(t_, u_, v_, a_, r_base);
  changed_->residual(t_, u_, v_, a_, r_changed);
  const Index nb = base_->vehicle_begin();
  Vector implied = Vector::Zero(base_->size());
  for (std::size_t k = 0; k < contacts; ++k)
    if (runs_on_top(vehicle.contacts[k]))
      for (auto [i, w] : vehicle.contacts[k].vehicle_weights) implied[nb + i] -= w * F_added[static_cast<Index>(k)];
  std::vector<GirderLoad> loads_base, loads_changed;
  base_->girder_loads(t_, u_, v_, loads_base);
  changed_->girder_loads(t_, u_, v_, loads_changed);
  // r = … − f: the bridge rows lose what the girder gains.
  implied.head(nb) = -(on_bridge_unknowns(*changed_, loads_changed) - on_bridge_unknowns(*base_, loads_base));
  EXPECT_GT(implied.head(nb).cwiseAbs().maxCoeff(), 0.0);
  // Each entry of r sums terms no larger than the largest entry (the state is off
  // equilibrium), each rounded to ε: the difference of two residuals and of the loads'
  // products is within a few ε of the largest entry (about 2 ε here); the bound takes 32 ε.
  const double residual_tolerance = 32 * kEpsilon * std::max(r_base.cwiseAbs().maxCoeff(), force_scale);
  for (Index i = 0; i < base_->size(); ++i)
    EXPECT_NEAR(r_changed[i] - r_base[i], implied[i], residual_tolerance) << base_->unknown_name(i);

  // girder_loads: each contact's force against its surface's direction, then each gripping
  // rolling tyre's cornering force and aligning torque, K'_α/K_α times it.
  for (const auto& [system, loads, F] : {std::tuple{changed_.get(), &loads_changed, &F_changed},
                                         std::tuple{base_.get(), &loads_base, &F_base}}) {
    ASSERT_GE(loads->size(), contacts);
    for (std::size_t k = 0; k < contacts; ++k) EXPECT_EQ((*loads)[k].along, -(*F)[static_cast<Index>(k)]);
    std::size_t next = contacts;
    for (std::size_t j = 0; j < vehicle.rolling_tyres.size(); ++j) {
      const RollingTyre& tyre = vehicle.rolling_tyres[j];
      if (system->lifted(tyre.contact)) continue;
      const double lateral = (*F)[static_cast<Index>(contacts + j)];
      ASSERT_LT(next + 1, loads->size());
      EXPECT_EQ((*loads)[next].along, lateral) << tyre.name;
      EXPECT_NEAR((*loads)[next + 1].turning, -tyre.aligning_stiffness / tyre.cornering_stiffness * lateral,
                  4 * kEpsilon * std::abs(tyre.aligning_stiffness / tyre.cornering_stiffness * lateral))
          << tyre.name;
      next += 2;
    }
  }
}

// ∂r/∂u and ∂r/∂v of the changed system, entry by entry, against central differences of
// step h. The residual is linear in (u, v) at a given t, so the differences carry no
// truncation error: only the two residuals' round-off, each entry within a few ε of the
// magnitude S_i of its terms, S = |K|·|u| + |C|·|v| + |M|·|a| + |r(0)| (the preloads and
// the track's geometry), so the error is about ε·S_i/h (up to 17 ε·S_i/h on these
// viaducts); the bound takes 64 ε·S_i/h.
// A tangent that kept the old stiffness would be off by 0.5 k ≈ 1e5 N/m.
TEST_P(ContactLaw, TangentIsTheDerivativeOfTheChangedResidual) {
  const CoupledSystem& system = *changed_;
  const Index n = system.size();
  SparseMatrix by_u, by_v, by_a;
  system.tangent(t_, u_, v_, {0, 0, 1}, by_u);
  system.tangent(t_, u_, v_, {0, 1, 0}, by_v);
  system.tangent(t_, u_, v_, {1, 0, 0}, by_a);
  const Eigen::MatrixXd K = by_u, C = by_v, M = by_a;
  Vector r0(n);
  const Vector zero = Vector::Zero(n);
  system.residual(t_, zero, zero, zero, r0);
  const Vector S = K.cwiseAbs() * u_.cwiseAbs() + C.cwiseAbs() * v_.cwiseAbs() + M.cwiseAbs() * a_.cwiseAbs() + r0.cwiseAbs();
  const Vector bound = 64 * kEpsilon * S / kStep;
  double worst = 0.0;  // the largest error over its bound
  const auto check = [&](const Vector& difference, const Eigen::MatrixXd& expected, Index j) {
    worst = std::max(worst, (difference - expected.col(j)).cwiseAbs().cwiseQuotient(bound).maxCoeff());
  };
  testing::central_differences(system, t_, u_, v_, a_, kStep, false,
                               [&](Index j, const Vector& by_u, const Vector& by_v, const Vector&) {
                                 check(by_u, K, j);
                                 check(by_v, C, j);
                               });
  EXPECT_LT(worst, 1.0);
  // The change is in the tangent: the running tyres' vehicle terms moved.
  SparseMatrix base_by_u;
  base_->tangent(t_, u_, v_, {0, 0, 1}, base_by_u);
  EXPECT_GT((K - Eigen::MatrixXd(base_by_u)).cwiseAbs().maxCoeff(), 1e3);
}

// The staggered scheme's vehicle block — the vehicle's structure and the contacts seen with
// the bridge held still — is the full tangent's vehicle block at the train's speed (constant
// here), with the changed constant; the two sum the same terms in other orders, so they
// agree to a few ε of the largest entry.
TEST_P(ContactLaw, VehicleBlockFollowsTheChange) {
  const CoupledSystem& system = *changed_;
  const Index nb = system.vehicle_begin(), nv = system.size() - nb;
  ASSERT_EQ(system.subsystems().size(), 2u);
  for (const TangentCoefficients c : {TangentCoefficients{.stiffness = 1.0}, TangentCoefficients{.damping = 1.0}}) {
    SparseMatrix full, alone;
    system.tangent(t_, u_, v_, c, full);
    system.subsystem_tangent(1, c, alone);
    const Eigen::MatrixXd expected = Eigen::MatrixXd(full).block(nb, nb, nv, nv), block = alone;
    EXPECT_LT((block - expected).cwiseAbs().maxCoeff(), 16 * kEpsilon * expected.cwiseAbs().maxCoeff());
  }
}

INSTANTIATE_TEST_SUITE_P(BridgeModels, ContactLaw, ::testing::Values("modal", "none"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param == "none" ? std::string("finite_elements") : info.param;
                         });

}  // namespace
}  // namespace monovbi
