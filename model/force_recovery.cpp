#include "model/force_recovery.hpp"

#include <stdexcept>

#include "model/coupled_system.hpp"

namespace monovbi {

ForceRecovery::ForceRecovery(const Bridge& bridge, const ReducedBridge* reduced, ForceRecoveryMethod method)
    : bridge_(bridge), reduced_(reduced) {
  if (!reduced_ || method != ForceRecoveryMethod::mode_acceleration) return;
  // K does not change during a run: one factorization, then one sparse solve per state.
  stiffness_ = std::make_unique<Eigen::SimplicialLDLT<SparseMatrix>>(bridge_.stiffness());
  if (stiffness_->info() != Eigen::Success)
    throw std::runtime_error("the bridge's stiffness is singular: its forces cannot be recovered");
}

void ForceRecovery::recover(const CoupledSystem& system, double t, const Vector& u, const Vector& v, const Vector& a,
                            RecoveredBridge& out) const {
  system.girder_loads(t, u, v, out.loads);
  out.f_full.setZero(bridge_.full_dofs());
  for (const GirderLoad& load : out.loads)
    bridge_.add_nodal_load(load.station, load.point, load.along, load.turning, out.f_full);
  recover(u, v, a, out.f_full, out.state, &out.displacement);
}

void ForceRecovery::recover(const Vector& u, const Vector& v, const Vector& a, const Vector& f_full,
                            FullBridgeState& state, Vector* unknowns) const {
  if (!reduced_) {
    const Index n = bridge_.unknowns();
    state.u = bridge_.expand(u.head(n)), state.v = bridge_.expand(v.head(n)), state.a = bridge_.expand(a.head(n));
    if (unknowns) *unknowns = u.head(n);
    return;
  }
  const Index m = reduced_->unknowns();
  const Eigen::MatrixXd& B = reduced_->basis();
  const Vector velocity = B * v.head(m), acceleration = B * a.head(m);
  Vector displacement;
  if (stiffness_) {
    // The free DOFs' equilibrium with the inertia and damping of the reduced motion: the
    // loads near a support that the kept modes hardly see reach the supports here.
    const Vector load = bridge_.restrict(f_full) - bridge_.mass().cwiseProduct(acceleration) - bridge_.damping() * velocity;
    displacement = stiffness_->solve(load);
  } else {
    displacement = B * u.head(m);
  }
  state.u = bridge_.expand(displacement), state.v = bridge_.expand(velocity), state.a = bridge_.expand(acceleration);
  if (unknowns) *unknowns = std::move(displacement);
}

}  // namespace monovbi
