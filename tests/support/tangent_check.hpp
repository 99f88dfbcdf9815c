#pragma once
// The analytic tangent against central differences of the residual: exact for a system
// linear in (u, v, a) at a given t, up to round-off.

#include <algorithm>

#include <Eigen/Dense>

#include "core/second_order_system.hpp"

namespace monovbi::testing {

/// The residual's central differences of step h along each unknown j in turn:
/// visit(j, by_u, by_v, by_a), ∂r/∂u_j, ∂r/∂v_j and ∂r/∂a_j (by_a empty unless along_a).
template <class Visit>
void central_differences(const SecondOrderSystem& system, double t, const Vector& u, const Vector& v,
                         const Vector& a, double h, bool along_a, Visit&& visit) {
  const Index n = system.size();
  Vector plus(n), minus(n), by_u(n), by_v(n), by_a;
  for (Index j = 0; j < n; ++j) {
    Vector e = Vector::Zero(n);
    e[j] = h;
    system.residual(t, u + e, v, a, plus);
    system.residual(t, u - e, v, a, minus);
    by_u = (plus - minus) / (2 * h);
    system.residual(t, u, v + e, a, plus);
    system.residual(t, u, v - e, a, minus);
    by_v = (plus - minus) / (2 * h);
    if (along_a) {
      system.residual(t, u, v, a + e, plus);
      system.residual(t, u, v, a - e, minus);
      by_a = (plus - minus) / (2 * h);
    }
    visit(j, by_u, by_v, by_a);
  }
}

/// Largest relative column error of ∂r/∂u, ∂r/∂v and ∂r/∂a (tangent coefficients (0,0,1),
/// (0,1,0), (1,0,0)) against central differences of step h.
inline double tangent_error(const SecondOrderSystem& system, double t, const Vector& u, const Vector& v,
                            const Vector& a, double h = 1e-4) {
  SparseMatrix Ku, Cv, Ma;
  system.tangent(t, u, v, {0, 0, 1}, Ku);
  system.tangent(t, u, v, {0, 1, 0}, Cv);
  system.tangent(t, u, v, {1, 0, 0}, Ma);
  const Eigen::MatrixXd K = Ku, C = Cv, M = Ma;
  double worst = 0.0;
  const auto check = [&](const Vector& difference, const Eigen::MatrixXd& expected, Index j) {
    worst = std::max(worst, (difference - expected.col(j)).norm() / (1 + expected.col(j).norm()));
  };
  central_differences(system, t, u, v, a, h, true,
                      [&](Index j, const Vector& by_u, const Vector& by_v, const Vector& by_a) {
                        check(by_u, K, j);
                        check(by_v, C, j);
                        check(by_a, M, j);
                      });
  return worst;
}

}  // namespace monovbi::testing
