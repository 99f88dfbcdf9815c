#pragma once
// The bridge's state over its full DOFs for reading forces off it (bearings, pier bases,
// section forces). On the finite-element bridge it is the state itself. On a reduced bridge
// the displacements B q of the kept modes miss the local static response to a load near a
// support, and the forces read from them break equilibrium there; the mode-acceleration
// method takes the displacements from the full stiffness instead, K u = f − M a − C v with
// a = B q̈ and v = B q̇, which is exact in statics (Craig & Kurdila 2006, ch. 14;
// docs/theory.md §3, "Forces on a reduced bridge").

#include <memory>

#include <Eigen/SparseCholesky>

#include "model/reduced_bridge.hpp"

namespace monovbi {

/// The state (u, v, a) over the full structure's DOFs (Bridge::full_dofs()).
struct FullBridgeState {
  Vector u, v, a;
};

class ForceRecovery {
 public:
  /// `reduced` null: the finite-element bridge, whose state is read as it is. The full
  /// stiffness is factored here once, for mode acceleration on a reduced bridge.
  ForceRecovery(const Bridge& bridge, const ReducedBridge* reduced, ForceRecoveryMethod method);

  [[nodiscard]] ForceRecoveryMethod method() const { return method_; }
  /// The bridge's state from the system's bridge unknowns (u, v, a: their first
  /// Bridge::unknowns() or ReducedBridge::unknowns() entries) under the loads f_full on the
  /// full DOFs that the system's bridge carries besides its weight.
  void recover(const Vector& u, const Vector& v, const Vector& a, const Vector& f_full, FullBridgeState& state) const;

 private:
  const Bridge& bridge_;
  const ReducedBridge* reduced_;
  ForceRecoveryMethod method_;
  std::unique_ptr<Eigen::SimplicialLDLT<SparseMatrix>> stiffness_;  // mode acceleration on a reduced bridge
};

}  // namespace monovbi
