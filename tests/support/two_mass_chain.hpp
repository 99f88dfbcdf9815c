#pragma once
// A two-mass chain with an exact solution, for testing integrators through the seam.
//
//   ground --k1,c1-- m1 --k2,c2-- m2,   f1(t) = F sin(Ω t) on m1.
//
// Subsystem "a" is m1, subsystem "b" is m2; the k2/c2 link is their interaction.
// The exact state comes from the matrix exponential of the first-order system augmented
// with the forcing oscillator (s' = Ω c, c' = −Ω s), so it is exact to round-off.

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <unsupported/Eigen/MatrixFunctions>

#include "core/second_order_system.hpp"

namespace monovbi::testing {

/// `dense` stored in G with every entry, zeros included: the pattern must not depend on the
/// coefficients.
inline void store_every_entry(const Eigen::MatrixXd& dense, SparseMatrix& G) {
  std::vector<Triplet> entries;
  for (Index j = 0; j < dense.cols(); ++j)
    for (Index i = 0; i < dense.rows(); ++i) entries.emplace_back(i, j, dense(i, j));
  G.resize(dense.rows(), dense.cols());
  G.setFromTriplets(entries.begin(), entries.end());
  G.makeCompressed();
}

class TwoMassChain final : public SecondOrderSystem {
 public:
  double m1 = 2.0, m2 = 1.0;      // kg
  double k1 = 400.0, k2 = 250.0;  // N/m
  double c1 = 0.4, c2 = 0.2;      // N·s/m
  double force = 3.0;             // N
  double omega = 9.0;             // rad/s

  TwoMassChain() { mass_ << m1, m2; }

  Index size() const override { return 2; }
  const Vector& mass_diagonal() const override { return mass_; }

  void residual(double t, const Vector& u, const Vector& v, const Vector& a,
                Vector& r) const override {
    const Eigen::Matrix2d K = stiffness(), C = damping();
    r = mass_.cwiseProduct(a) + C * v + K * u;
    r[0] -= force * std::sin(omega * t);
  }

  void tangent(double, const Vector&, const Vector&, TangentCoefficients c,
               SparseMatrix& G) const override {
    store_every_entry(c.mass * Eigen::Matrix2d(mass_.asDiagonal()) + c.damping * damping() + c.stiffness * stiffness(),
                      G);
  }

  std::uint64_t pattern_epoch(double) const override { return 0; }
  std::vector<double> breakpoints(double, double) const override { return {}; }
  std::span<const Subsystem> subsystems() const override { return parts_; }

  void subsystem_tangent(std::size_t s, TangentCoefficients c, SparseMatrix& G) const override {
    const double m = s == 0 ? m1 : m2;
    const double k = s == 0 ? k1 + k2 : k2;
    const double d = s == 0 ? c1 + c2 : c2;
    G.resize(1, 1);
    G.setZero();
    G.insert(0, 0) = c.mass * m + c.damping * d + c.stiffness * k;
    G.makeCompressed();
  }

  void interaction_forces(double, const Vector& u, const Vector& v, Vector& F) const override {
    F.resize(1);
    F[0] = k2 * (u[1] - u[0]) + c2 * (v[1] - v[0]);
  }

  std::string unknown_name(Index i) const override { return i == 0 ? "m1 u" : "m2 u"; }

  /// Exact (u, v) at time t from (u0, v0) at t = 0.
  void exact(double t, const Eigen::Vector2d& u0, const Eigen::Vector2d& v0, Eigen::Vector2d& u,
             Eigen::Vector2d& v) const {
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    const Eigen::Matrix2d Minv = Eigen::Vector2d(1 / m1, 1 / m2).asDiagonal();
    A.block<2, 2>(0, 2) = Eigen::Matrix2d::Identity();
    A.block<2, 2>(2, 0) = -Minv * stiffness();
    A.block<2, 2>(2, 2) = -Minv * damping();
    A(2, 4) = force / m1;  // s = sin(Ω t) drives m1
    A(4, 5) = omega;       // s' = Ω c
    A(5, 4) = -omega;      // c' = −Ω s
    Eigen::Matrix<double, 6, 1> y0;
    y0 << u0, v0, 0.0, 1.0;
    const Eigen::Matrix<double, 6, 6> At = A * t;
    const Eigen::Matrix<double, 6, 1> y = At.exp() * y0;
    u = y.head<2>();
    v = y.segment<2>(2);
  }

 private:
  Eigen::Matrix2d stiffness() const {
    Eigen::Matrix2d K;
    K << k1 + k2, -k2, -k2, k2;
    return K;
  }
  Eigen::Matrix2d damping() const {
    Eigen::Matrix2d C;
    C << c1 + c2, -c2, -c2, c2;
    return C;
  }
  Vector mass_ = Vector(2);
  std::array<Subsystem, 2> parts_{Subsystem{"a", 0, 1}, Subsystem{"b", 1, 2}};
};

/// The chain under a model that changes part of it: every call not overridden passes to the chain.
class OnTwoMassChain : public SecondOrderSystem {
 public:
  Index size() const override { return chain_.size(); }
  const Vector& mass_diagonal() const override { return chain_.mass_diagonal(); }
  void residual(double t, const Vector& u, const Vector& v, const Vector& a, Vector& r) const override {
    chain_.residual(t, u, v, a, r);
  }
  void tangent(double t, const Vector& u, const Vector& v, TangentCoefficients c, SparseMatrix& G) const override {
    chain_.tangent(t, u, v, c, G);
  }
  std::uint64_t pattern_epoch(double t) const override { return chain_.pattern_epoch(t); }
  std::vector<double> breakpoints(double t0, double t1) const override { return chain_.breakpoints(t0, t1); }
  std::span<const Subsystem> subsystems() const override { return chain_.subsystems(); }
  void subsystem_tangent(std::size_t s, TangentCoefficients c, SparseMatrix& G) const override {
    chain_.subsystem_tangent(s, c, G);
  }
  void interaction_forces(double t, const Vector& u, const Vector& v, Vector& F) const override {
    chain_.interaction_forces(t, u, v, F);
  }
  std::string unknown_name(Index i) const override { return chain_.unknown_name(i); }

 protected:
  TwoMassChain chain_;
};

}  // namespace monovbi::testing
