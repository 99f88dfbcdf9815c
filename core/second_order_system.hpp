#pragma once
// The seam between the physics (model/) and the time integrators (solvers/).
//
// A model is a mechanical system with a constant lumped mass,
//
//     r(t, u, v, a) = M a + C(t) v + K(t) u - f(t, u, v) = 0,
//
// where the moving tyre forces make C, K and f depend on time. Every integrator in
// solvers/ needs only what this interface gives; none of them knows what a tyre, a
// beam or a curve is.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/linear_algebra.hpp"

namespace monovbi {

/// Coefficients of the tangent G = mass·M + damping·∂r/∂v + stiffness·∂r/∂u.
/// Newmark on accelerations uses (1, γΔt, βΔt²); IDA's Newton matrix reduces to (cj², cj, 1).
struct TangentCoefficients {
  double mass = 0.0;
  double damping = 0.0;
  double stiffness = 0.0;
};

/// A contiguous block of unknowns that a partitioned (staggered) scheme advances on its own.
struct Subsystem {
  std::string name;  ///< "bridge", "vehicles"
  Index begin = 0;   ///< first unknown
  Index end = 0;     ///< one past the last unknown
  [[nodiscard]] Index size() const { return end - begin; }
};

class SecondOrderSystem {
 public:
  virtual ~SecondOrderSystem() = default;

  /// Number of unknowns (constraints already eliminated).
  [[nodiscard]] virtual Index size() const = 0;

  /// The lumped mass M as its diagonal; every entry is positive, so M is invertible.
  [[nodiscard]] virtual const Vector& mass_diagonal() const = 0;

  /// r = M a + C v + K u - f(t, u, v); r must already have size().
  virtual void residual(double t, const Vector& u, const Vector& v, const Vector& a,
                        Vector& r) const = 0;

  /// G = c.mass·M + c.damping·∂r/∂v + c.stiffness·∂r/∂u at (t, u, v), compressed column.
  /// While pattern_epoch(t) returns the same number, G has the same sparsity pattern
  /// (explicit zeros kept, every diagonal entry stored, row indices sorted), so a solver
  /// may reuse its symbolic factorization.
  virtual void tangent(double t, const Vector& u, const Vector& v, TangentCoefficients c,
                       SparseMatrix& G) const = 0;

  /// ∂r/∂u and ∂r/∂v at (t, u, v), both on tangent()'s pattern (M's diagonal included), from
  /// one evaluation: with M they give c.mass·M + c.damping·∂r/∂v + c.stiffness·∂r/∂u for any c
  /// without calling back, which a solver needs when it keeps a Jacobian across steps of
  /// different size. The default calls tangent() twice; a system whose tangent is costly
  /// computes both in one pass.
  virtual void tangent_blocks(double t, const Vector& u, const Vector& v, SparseMatrix& by_u,
                              SparseMatrix& by_v) const {
    tangent(t, u, v, {.stiffness = 1.0}, by_u);
    tangent(t, u, v, {.damping = 1.0}, by_v);
  }

  /// Changes exactly when the tangent's pattern changes (a tyre enters another element).
  [[nodiscard]] virtual std::uint64_t pattern_epoch(double t) const = 0;

  /// Times in (t0, t1) where the forcing is not smooth (a contact enters or leaves a span),
  /// ascending. Adaptive integrators stop there rather than step across, and evaluate the
  /// model inside each segment only (at a breakpoint, the one-sided limit of the segment
  /// being integrated), so that a jump is never seen from the wrong side.
  [[nodiscard]] virtual std::vector<double> breakpoints(double t0, double t1) const = 0;

  /// Times in (t0, t1) where the forcing itself jumps, not only its rate (the train's
  /// acceleration changing at once), ascending: a subset of breakpoints(). A fixed-step
  /// scheme ends a step at each and evaluates that step at the jump's left limit, so that a
  /// step never straddles one. The default: none.
  [[nodiscard]] virtual std::vector<double> discontinuities(double t0, double t1) const {
    (void)t0, (void)t1;
    return {};
  }

  /// Partition of the unknowns for staggered schemes, in order, covering [0, size()).
  [[nodiscard]] virtual std::span<const Subsystem> subsystems() const = 0;

  /// The residual's rows of subsystem s, r.segment(begin, size()); the other entries of r
  /// (which must already have size()) are left unspecified. A staggered scheme solving for one
  /// subsystem needs no more, and a system may skip the work of the others' rows. The default
  /// computes them all.
  virtual void subsystem_residual(std::size_t s, double t, const Vector& u, const Vector& v,
                                  const Vector& a, Vector& r) const {
    (void)s;
    residual(t, u, v, a, r);
  }

  /// A constant approximation of subsystem s's diagonal block of the tangent: its own
  /// structural matrices, without the moving coupling. A staggered scheme factors it once
  /// per step size; the residual still carries the full coupling, so the iteration
  /// converges to the monolithic solution.
  virtual void subsystem_tangent(std::size_t s, TangentCoefficients c, SparseMatrix& G) const = 0;

  /// The interaction (tyre) forces at (t, u, v), one per contact, in N: the quantity the
  /// staggered scheme's coupling iteration checks for convergence (source paper, eq. 9).
  virtual void interaction_forces(double t, const Vector& u, const Vector& v, Vector& F) const = 0;

  // Modes. A system may switch between sets of equations (a unilateral tyre in contact or
  // lifted): it is smooth within a mode, and mode m turns on where its switching function
  // rises through zero and off where it falls through it. The adaptive integrators locate
  // the crossings by root finding and restart there; the fixed-step schemes check the
  // functions' signs at each step's end and redo the step in the new modes.

  /// Number of modes (0: the system never switches).
  [[nodiscard]] virtual std::size_t mode_count() const { return 0; }

  /// The switching functions at (t, u, v), one per mode; g must have mode_count() entries.
  virtual void switching_functions(double t, const Vector& u, const Vector& v, std::span<double> g) const {
    (void)t, (void)u, (void)v, (void)g;
  }

  /// Turns mode m on where direction[m] > 0, off where < 0, leaves it where 0; returns
  /// whether any changed. Modes are the system's only state that changes its equations, so
  /// this is its one non-const member (an implementation may also cache, in mutable members,
  /// what depends on t alone): a run sets them all from the signs at its start, which is why
  /// an integrator takes the system by non-const reference.
  virtual bool set_modes(std::span<const int> direction) {
    (void)direction;
    return false;
  }

  /// A readable name of unknown i, for error messages ("bridge node 11 uz", "car1 z").
  [[nodiscard]] virtual std::string unknown_name(Index i) const = 0;
};

}  // namespace monovbi
