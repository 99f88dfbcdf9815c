#pragma once
// The bridge's state over its full DOFs for reading forces off it (bearings, pier bases,
// section forces). On the finite-element bridge it is the state itself. On a reduced bridge
// the displacements B q of the kept modes miss the local static response to a load near a
// support, and the forces read from them break equilibrium there; the mode-acceleration
// method takes the displacements from the full stiffness instead, K u = f − M a − C v with
// a = B q̈ and v = B q̇, which is exact in statics (Craig & Kurdila 2006, ch. 14;
// docs/theory.md §3, "Forces on a reduced bridge"). The sensors' displacements on a reduced
// bridge are read from the same state.

#include <memory>
#include <vector>

#include <Eigen/SparseCholesky>

#include "model/bridge/reduced_bridge.hpp"

namespace monovbi {

/// The state (u, v, a) over the full structure's DOFs (Bridge::full_dofs()).
struct FullBridgeState {
  Vector u, v, a;
};

/// The bridge at one state of a coupled system: the train's loads on the girder, as they are
/// and as nodal loads over the full DOFs, and the state recovered under them — with its
/// displacement over the bridge's unknowns too, for the finite-element rows of the sensors.
struct RecoveredBridge {
  std::vector<GirderLoad> loads;
  Vector f_full;
  Vector displacement;  ///< u over Bridge::unknowns()
  FullBridgeState state;
};

class CoupledSystem;

class ForceRecovery {
 public:
  /// `reduced` null: the finite-element bridge, whose state is read as it is. The full
  /// stiffness is factored here once, for mode acceleration on a reduced bridge.
  ForceRecovery(const Bridge& bridge, const ReducedBridge* reduced, ForceRecoveryMethod method);

  /// The bridge's state from the system's bridge unknowns (u, v, a: their first
  /// Bridge::unknowns() or ReducedBridge::unknowns() entries) under the loads f_full on the
  /// full DOFs that the system's bridge carries besides its weight; `unknowns`, when set,
  /// receives the displacement over the bridge's unknowns.
  void recover(const Vector& u, const Vector& v, const Vector& a, const Vector& f_full, FullBridgeState& state,
               Vector* unknowns = nullptr) const;
  /// The same at time t in a state of `system` (a system on this bridge), the loads taken
  /// from it (CoupledSystem::girder_loads); `out`'s storage is reused.
  void recover(const CoupledSystem& system, double t, const Vector& u, const Vector& v, const Vector& a,
               RecoveredBridge& out) const;
  /// Whether the displacements differ from the reduced coordinates' own B q (mode
  /// acceleration on a reduced bridge).
  [[nodiscard]] bool corrects_displacements() const { return stiffness_ != nullptr; }

 private:
  const Bridge& bridge_;
  const ReducedBridge* reduced_;
  std::unique_ptr<Eigen::SimplicialLDLT<SparseMatrix>> stiffness_;  // mode acceleration on a reduced bridge
};

}  // namespace monovbi
