#pragma once
// Two-node 3D Euler–Bernoulli frame element: 6 DOF per node (ux, uy, uz, θx, θy, θz),
// cubic Hermite bending, linear axial and torsion (Przemieniecki 1968, ch. 5).

#include <array>

#include <Eigen/Dense>

#include "model/bridge/section.hpp"

namespace monovbi {

using Matrix12 = Eigen::Matrix<double, 12, 12>;

/// Local DOF order at each node: translations x, y, z then rotations about x, y, z.
enum NodalDof : int { kUx = 0, kUy = 1, kUz = 2, kRx = 3, kRy = 4, kRz = 5 };
inline constexpr int kDofsPerNode = 6;

/// Stiffness in the element frame (x along the axis, y lateral, z up).
Matrix12 local_stiffness(const SectionProperties& section, double length);

/// Lumped mass at each end node, as the 6 diagonal entries in the element frame:
/// half the translational mass; torsion from the section's polar mass moment; bending
/// rotations by HRZ lumping of the consistent mass, m·h³/78 (Hinton, Rock & Zienkiewicz
/// 1976), which keeps M nonsingular and vanishes as h³, so the Euler–Bernoulli
/// frequencies are recovered under refinement.
Eigen::Matrix<double, 6, 1> lumped_nodal_mass(const SectionProperties& section, double length);

/// Cubic Hermite shape functions at ξ = s/h ∈ [0, 1] for w(s) from (w₁, w₁', w₂, w₂')
/// and their derivatives d/ds.
struct HermiteShape {
  std::array<double, 4> value;
  std::array<double, 4> slope;  ///< d/dx
};
HermiteShape hermite_shape(double xi, double length);
/// The shape functions' d²/dx², in the same order.
std::array<double, 4> hermite_curvature(double xi, double length);

}  // namespace monovbi
