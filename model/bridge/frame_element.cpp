#include "model/bridge/frame_element.hpp"

namespace monovbi {

Matrix12 local_stiffness(const SectionProperties& s, double h) {
  Matrix12 k = Matrix12::Zero();
  const double h2 = h * h, h3 = h2 * h;

  auto couple = [&k](int i, int j, double value) {
    k(i, j) += value;
    if (i != j) k(j, i) += value;
  };
  // Axial and torsion: linear interpolation.
  const double axial = s.E * s.A / h, torsion = s.G * s.J / h;
  for (auto [dof, stiffness] : {std::pair{kUx, axial}, std::pair{kRx, torsion}}) {
    couple(dof, dof, stiffness);
    couple(dof + 6, dof + 6, stiffness);
    couple(dof, dof + 6, -stiffness);
  }
  // Bending in a plane through the axis: deflection w, rotation θ with w' = sign·θ.
  // Vertical (uz, θy): w' = −θy. Lateral (uy, θz): w' = +θz.
  auto bending = [&](int w, int theta, double EI, double sign) {
    const int w1 = w, t1 = theta, w2 = w + 6, t2 = theta + 6;
    const double a = 12 * EI / h3, b = 6 * EI / h2 * sign, c = 4 * EI / h, d = 2 * EI / h;
    couple(w1, w1, a), couple(w2, w2, a), couple(w1, w2, -a);
    couple(w1, t1, b), couple(w1, t2, b), couple(w2, t1, -b), couple(w2, t2, -b);
    couple(t1, t1, c), couple(t2, t2, c), couple(t1, t2, d);
  };
  bending(kUz, kRy, s.E * s.I_vertical, -1.0);
  bending(kUy, kRz, s.E * s.I_lateral, +1.0);
  return k;
}

Eigen::Matrix<double, 6, 1> lumped_nodal_mass(const SectionProperties& s, double h) {
  const double translational = 0.5 * s.mass_per_length * h;
  const double torsional = 0.5 * s.polar_mass_moment_per_length() * h;
  const double bending = s.mass_per_length * h * h * h / 78.0;
  Eigen::Matrix<double, 6, 1> m;
  m << translational, translational, translational, torsional, bending, bending;
  return m;
}

HermiteShape hermite_shape(double xi, double h) {
  const double xi2 = xi * xi, xi3 = xi2 * xi;
  return {{1 - 3 * xi2 + 2 * xi3, h * (xi - 2 * xi2 + xi3), 3 * xi2 - 2 * xi3, h * (xi3 - xi2)},
          {(-6 * xi + 6 * xi2) / h, 1 - 4 * xi + 3 * xi2, (6 * xi - 6 * xi2) / h, 3 * xi2 - 2 * xi}};
}

std::array<double, 4> hermite_curvature(double xi, double h) {
  return {(-6 + 12 * xi) / (h * h), (-4 + 6 * xi) / h, (6 - 12 * xi) / (h * h), (6 * xi - 2) / h};
}

}  // namespace monovbi
