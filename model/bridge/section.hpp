#pragma once
// Cross-section properties of a frame member.

namespace monovbi {

/// SI units throughout. "vertical" bending is about the section's lateral axis (deflection
/// in z), "lateral" bending about its vertical axis (deflection in y).
struct SectionProperties {
  double E = 0.0;                ///< Pa, Young's modulus
  double G = 0.0;                ///< Pa, shear modulus
  double A = 0.0;                ///< m², area
  double I_vertical = 0.0;       ///< m⁴, second moment for vertical bending
  double I_lateral = 0.0;        ///< m⁴, second moment for lateral bending
  double J = 0.0;                ///< m⁴, torsion constant (St Venant)
  double mass_per_length = 0.0;  ///< kg/m

  /// kg·m²/m: the section's polar mass moment, ρ·(I_vertical + I_lateral) with ρ = m/A.
  [[nodiscard]] double polar_mass_moment_per_length() const {
    return mass_per_length / A * (I_vertical + I_lateral);
  }
};

}  // namespace monovbi
