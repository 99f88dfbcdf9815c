#pragma once
// A reduced bridge: the finite-element bridge's motion in a few generalised coordinates,
// u = B q, with B its natural modes up to a cutoff frequency and static correction vectors
// (docs/theory.md §3, "Reduced bridge"). The tyres read the surface through smooth fields
// along each span, so that the contact forces have no kinks where a tyre passes from one
// element to the next.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/bridge/bridge.hpp"

namespace monovbi {

struct ReductionSpec {
  /// Hz: the natural modes kept are those at or below this frequency (piers and cap beams
  /// included). 200 Hz with one correction station: the cheapest setting studied that
  /// holds every peak within 1 % of the finite-element bridge over the paper's range
  /// (docs/validation.md, "The cutoff over the paper's range").
  double modes_up_to = 200.0;
  /// Stations per span, equally spaced inside it, at which unit vertical, lateral and
  /// torsional loads give the static correction vectors (0: modes only).
  int correction_points = 1;
};

/// How forces are read off a reduced bridge (ForceRecovery, docs/theory.md §3, "Forces on a reduced bridge").
enum class ForceRecoveryMethod {
  /// u from K u = f − M a − C v on the full bridge: exact in statics (the default).
  mode_acceleration,
  /// u = B q, the kept coordinates' displacements: for comparison only.
  mode_displacement,
};

/// A reduction that cannot be built as asked (no mode below the cutoff, too many modes):
/// bad input, not a failure of the solver.
class ReductionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The most coordinates a reduction keeps: beyond a few hundred, its dense coupling costs
/// more than the finite-element bridge's sparse one (docs/theory.md §3).
inline constexpr int kMaxReducedCoordinates = 1000;

class ReducedBridge {
 public:
  /// Throws ReductionError when no mode lies at or below spec.modes_up_to, or when the modes
  /// and correction vectors would exceed kMaxReducedCoordinates (found before the modes
  /// beyond the bound are computed).
  ReducedBridge(std::shared_ptr<const Bridge> bridge, const ReductionSpec& spec);
  /// The reduction of `bridge`, a neighbour of `reference`'s bridge (one parameter changed a
  /// little, the same unknowns), with each basis vector's sign chosen to agree with the
  /// reference's, so that a coordinate means nearly the same motion in both: what a
  /// sensitivity by a directional difference between the two models needs. Throws
  /// ReductionError when the count of coordinates differs (a mode crossed the cutoff) or a
  /// vector's cosine to the reference's is below kMinNeighbourCosine (modes of nearly equal frequency mixed).
  ReducedBridge(std::shared_ptr<const Bridge> bridge, const ReductionSpec& spec, const ReducedBridge& reference);
  /// The smallest cosine, in the reference's mass, between a neighbour's basis vector and
  /// the reference's (ReducedBridge's neighbour constructor).
  static constexpr double kMinNeighbourCosine = 0.99;

  [[nodiscard]] const Bridge& bridge() const { return *bridge_; }
  /// Number of generalised coordinates; each is the amplitude (m) of its basis vector,
  /// scaled to a largest nodal displacement of 1 (a rotation times the running surface's
  /// height above the centroid).
  [[nodiscard]] Index unknowns() const { return basis_.cols(); }
  /// The generalised masses bᵀMb (kg), stiffnesses bᵀKb (N/m) and Rayleigh damping
  /// a₀·m + a₁·k (N·s/m) with the full bridge's a₀, a₁: all diagonal, since B is M- and
  /// K-orthogonal.
  [[nodiscard]] const Vector& mass() const { return mass_; }
  [[nodiscard]] const SparseMatrix& stiffness() const { return stiffness_; }
  [[nodiscard]] const SparseMatrix& damping() const { return damping_; }
  /// B: the full bridge's unknowns (rows) in terms of the coordinates (columns).
  [[nodiscard]] const Eigen::MatrixXd& basis() const { return basis_; }
  /// Natural frequency of each coordinate, Hz, ascending within the modes and within the
  /// correction vectors.
  [[nodiscard]] const std::vector<double>& frequencies() const { return frequencies_hz_; }
  [[nodiscard]] int kept_modes() const { return kept_modes_; }
  [[nodiscard]] int correction_vectors() const { return static_cast<int>(unknowns()) - kept_modes_; }

  /// A section point's displacement along its direction at station s (m), over every
  /// coordinate, from cubic splines through the nodal values along the span (C² inside a
  /// span, with the nodal rotations as end slopes). Off the bridge every term is zero, so
  /// that the row's unknowns never change.
  void surface_row(double s, const SectionPoint& point, SurfaceRow& row) const;

  /// The girder's three fields at one station — lateral uy, vertical uz, twist θx, each over
  /// every coordinate — and their slopes: what every section point at that station reads.
  struct StationFields {
    double station = 0.0;
    bool on_bridge = false;
    std::vector<double> value, slope;  // [channel·n + j], n = unknowns()
  };
  void fields_at(double s, StationFields& fields) const;
  /// surface_row() from the fields at its station (several tyres share a station).
  void surface_row(const StationFields& fields, const SectionPoint& point, SurfaceRow& row) const;
  /// A finite-element row (over the full bridge's unknowns) over the coordinates instead:
  /// exactly the reading of the recovered displacement B q, for the outputs.
  [[nodiscard]] SurfaceRow project(const AxisInterpolation& full) const;
  /// "bridge mode 3 (6.39 Hz)", "bridge correction 2 (151 Hz)".
  [[nodiscard]] std::string unknown_name(Index j) const;

 private:
  void build_basis(const ReductionSpec& spec);
  void align_with(const ReducedBridge& reference);
  void build_splines();

  std::shared_ptr<const Bridge> bridge_;
  Eigen::MatrixXd basis_;
  std::vector<double> frequencies_hz_;
  int kept_modes_ = 0;
  Vector mass_;
  SparseMatrix stiffness_, damping_;
  /// Per girder node (span by span, nodes along it), per channel — lateral displacement
  /// uy, vertical uz, twist θx, in the node's frame — the values over the coordinates, then
  /// the splines' second derivatives d²/ds²: splines_[((node·6) + c)·n + j], c < 3 values.
  std::vector<double> splines_;
};

}  // namespace monovbi
