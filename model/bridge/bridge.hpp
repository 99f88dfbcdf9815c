#pragma once
// Finite-element model of a bridge: simply supported spans of 3D frame elements whose
// nodes follow the girder's centroid axis along the alignment (straight or curved, with
// cant), with lumped mass and Rayleigh damping.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/linear_algebra.hpp"
#include "model/track/alignment.hpp"
#include "model/bridge/section.hpp"

namespace monovbi {

/// Which of a girder end's DOFs its bearing ties to the support (in the end node's frame):
/// both tie the vertical and lateral translations and the twist (a fork); a fixed bearing
/// also ties the longitudinal translation, an expansion bearing lets it slide. Bending
/// rotations are free in both.
enum class BearingType { fixed, expansion };

/// A pier with its cap beam under every support line between two spans. The column is
/// vertical, fixed at its base; the cap beam is a transverse beam across its top; the
/// bearings sit on the cap's centre, `bearing_offset` below the girder's centroid.
struct PierSpec {
  double height = 10.0;  ///< m, from the base to the cap's centre line
  int elements = 4;      ///< column elements
  /// Column section: I_vertical is for bending across the track (deflection lateral),
  /// I_lateral for bending along it (deflection longitudinal).
  SectionProperties section;
  double cap_length = 0.0;  ///< m, total length of the transverse cap beam (0: none)
  SectionProperties cap_section;
  int cap_elements = 1;  ///< elements on each side of the pier
};

struct SupportSpec {
  bool piers = false;            ///< false: rigid supports everywhere (no piers)
  PierSpec pier;                 ///< used when piers
  double bearing_offset = 1.0;   ///< m, girder centroid down to the bearing seat (cap centre line)
  BearingType span_start = BearingType::fixed;
  BearingType span_end = BearingType::expansion;
};

/// The girder's outline, for the surfaces the tyres run on: a rectangle around the
/// centroid (defaults: the PC track beam's 0.85 m × 1.5 m envelope).
struct GirderOutline {
  double width = 0.85;  ///< m
  double depth = 1.5;   ///< m, the running surface is depth/2 above the centroid
};

enum class Side { left, right };  ///< seen in the direction of travel (+y is left)

struct BridgeSpec {
  std::vector<double> spans;   ///< m, span lengths along the alignment, in travel order
  int elements_per_span = 20;
  SectionProperties section;
  GirderOutline outline;
  /// Supports: rigid (the default), or piers between spans with rigid abutments at the
  /// bridge's two ends; bearings as master–slave constraints either way.
  SupportSpec supports;
  /// The girder's centroid axis in plan and its cant; unset: straight along +X.
  std::shared_ptr<const Alignment> alignment;
  double damping_ratio = 0.0;  ///< Rayleigh ratio ζ at both fitting frequencies
  /// Hz; the two frequencies at which C = a₀M + a₁K gives ζ. Unset: the first vertical
  /// and first lateral modes of the undamped bridge.
  std::optional<std::array<double, 2>> damping_frequencies;
};

/// A point rigidly attached to the girder's cross-section, and a direction, both in the
/// section frame at the point's station — the track's frame there (x along the tangent,
/// y lateral, z up, canted with the track), normal to the curved axis: the offset of a
/// running or guide surface from the centroid, and the direction in which a tyre pushes.
/// A straight element of a curved girder reads it turned into its own chord frame, so that a
/// tyre pushes along the curve's normal wherever it stands on the element, not along the
/// chord's.
struct SectionPoint {
  double offset_y = 0.0, offset_z = 0.0;        ///< m, from the centroid
  double direction_y = 0.0, direction_z = 1.0;  ///< unit vector (with direction_x)
  /// Along the tangent: a sensor's longitudinal reading, a braking tyre's force (the other
  /// contacts' directions lie in the section's plane).
  double direction_x = 0.0;
};

/// Displacement of a section point along a direction, at one station, as a combination of
/// the unknowns of one element (Hermite bending, linear twist, rotated from the nodes'
/// frames into the element's), with its derivative along the station.
struct AxisInterpolation {
  static constexpr int kMaxTerms = 24;  // 12 element DOFs, a tied end spread over its master
  int element = -1;  ///< −1 when the station is off the bridge
  int count = 0;     ///< terms in use
  std::array<Index, kMaxTerms> unknown{};
  std::array<double, kMaxTerms> value{};
  std::array<double, kMaxTerms> slope{};  ///< d value / d station, 1/m

  [[nodiscard]] bool on_bridge() const { return element >= 0; }
  [[nodiscard]] double apply(const Vector& x) const;
  [[nodiscard]] double apply_slope(const Vector& x) const;
};

/// The same reading with any number of terms: a reduced bridge couples each of its
/// coordinates to every contact. Its storage is kept between assignments, so that refilling
/// a row allocates nothing once it has been as long.
struct SurfaceRow {
  /// What the terms depend on: the element for a finite-element row, 0 for a reduced
  /// bridge's (the same coordinates everywhere), −1 for none (a rigid track).
  int support = -1;
  /// ≥ 0 when the unknowns are first, first + 1, …: a dense row, read without indexing.
  Index first = -1;
  std::vector<Index> unknown;
  std::vector<double> value, slope;  ///< slope: d value / d station, 1/m

  void assign(const AxisInterpolation& row);
  void clear() { support = -1, first = -1, unknown.clear(), value.clear(), slope.clear(); }
  [[nodiscard]] std::size_t size() const { return unknown.size(); }
  [[nodiscard]] double apply(const Vector& x) const;
  [[nodiscard]] double apply_slope(const Vector& x) const;
  /// x[unknown[k]] += scale · value[k].
  void scatter(double scale, Vector& x) const;
};

/// A load on the girder: `along`·(the reading of `point` at `station`) + `turning`·(its
/// slope along the station), as its virtual work; a force along the point's direction (N)
/// and a moment (N·m) on the slope of that reading (Bridge::add_nodal_load).
struct GirderLoad {
  double station;
  SectionPoint point;
  double along, turning;  // N, N·m
};

/// The stress resultants at a girder section, in the section's frame (the track's frame at
/// its station: x along the tangent in travel direction, y lateral to the left, z up, canted
/// with the track): what the girder
/// ahead of the section exerts on the girder behind it, about the section's centroid —
/// force (N, V_y, V_z), N; moment (T, M_y, M_z), N·m. N is positive in tension; a sagging
/// span has M_y < 0 (M_y = ∫ z σ dA, M_z = −∫ y σ dA).
struct SectionForces {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};

/// Global directions at the girder axis: vertical = up (Z), lateral = level, to the left
/// of travel (the outside of a right-hand curve).
enum class AxisDirection { vertical, lateral };

/// Where a sensor sits on the substructure of one support line: the pier top (the cap's
/// centre, where the column meets the cap and both spans' bearings are seated) or an end
/// of the cap beam, on the outside (+y) or the inside (−y) of the curve.
enum class SupportLocation { pier_top, cap_end_outside, cap_end_inside };

/// A point where the supports hold the structure: a girder end on its bearing (on a pier's
/// cap or on a rigid abutment), or a pier's base on its foundation.
struct SupportSite {
  enum class Kind { bearing, pier_base } kind = Kind::bearing;
  int span = -1;          ///< bearing: its span, 0-based
  bool span_end = false;  ///< bearing: at the span's end (true) or its start
  int line = 0;           ///< pier base: its support line (1 = between spans 1 and 2)
  int node = -1;
  std::array<bool, 6> held{};  ///< the node's DOFs (its own frame) the support holds
  /// Rows: the level frame the reaction is given in, x along the track (level), y level
  /// toward +y, z up; global components.
  Eigen::Matrix3d level = Eigen::Matrix3d::Identity();
};

/// What the supports exert on the structure at one site, in its level frame: forces (N)
/// and moments about the node (N·m). Components the support does not hold are zero.
struct SupportReaction {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};

class Bridge {
 public:
  explicit Bridge(const BridgeSpec& spec);
  // Neither copied nor moved: each Element's section points at this Bridge's own
  // girder_section_, pier_section_ or cap_section_, which a copy or a move would leave behind.
  // Share one through std::shared_ptr<const Bridge> instead.
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;
  Bridge(Bridge&&) = delete;
  Bridge& operator=(Bridge&&) = delete;

  [[nodiscard]] Index unknowns() const { return static_cast<Index>(mass_.size()); }
  [[nodiscard]] const Vector& mass() const { return mass_; }
  [[nodiscard]] const SparseMatrix& stiffness() const { return stiffness_; }
  [[nodiscard]] const SparseMatrix& damping() const { return damping_; }
  /// Rayleigh coefficients (a₀ in 1/s, a₁ in s) and the frequencies they were fitted at (Hz).
  [[nodiscard]] double rayleigh_mass_coefficient() const { return rayleigh_a0_; }
  [[nodiscard]] double rayleigh_stiffness_coefficient() const { return rayleigh_a1_; }
  [[nodiscard]] const std::array<double, 2>& damping_frequencies() const { return damping_hz_; }

  [[nodiscard]] int span_count() const { return static_cast<int>(span_start_.size()) - 1; }
  /// Station of the start of span i (0-based); span_start(span_count()) is the bridge end.
  [[nodiscard]] double span_start(int i) const { return span_start_[i]; }
  [[nodiscard]] double length() const { return span_start_.back(); }
  [[nodiscard]] const Alignment& alignment() const { return *alignment_; }

  /// The girder axis' displacement at station s (m) in a global direction.
  [[nodiscard]] AxisInterpolation interpolate(double s, AxisDirection direction) const;
  /// A section point's displacement at station s along its direction (section frame).
  [[nodiscard]] AxisInterpolation interpolate(double s, const SectionPoint& point) const;
  /// The section point (the axis, with the section frame's components of the global
  /// direction) that interpolate(s, direction) reads.
  [[nodiscard]] SectionPoint axis_point(double s, AxisDirection direction) const;
  [[nodiscard]] int elements_per_span() const { return elements_per_span_; }

  /// The running surface's centre line, measured along the section's up direction.
  [[nodiscard]] SectionPoint running_surface() const;
  /// A point on a side face, `below_top` m under the running surface, measured along the
  /// face's outward normal (a guide or stabilising tyre's radial direction). Throws
  /// std::invalid_argument outside the face.
  [[nodiscard]] SectionPoint side_surface(Side side, double below_top) const;

  /// "bridge span2 node 5 uz": the DOF behind unknown i (components in the node's frame).
  [[nodiscard]] std::string unknown_name(Index i) const;
  /// The nodal DOF (NodalDof: 0..5 = ux, uy, uz, θx, θy, θz, in the node's frame, x along
  /// the axis) behind unknown i.
  [[nodiscard]] int nodal_dof(Index i) const;
  /// Whether unknown i belongs to a pier or cap beam rather than the girder.
  [[nodiscard]] bool is_substructure(Index i) const;

  /// The displacement along `direction` of the point at `offset` (m) from a substructure
  /// node of support line `line` (1 = between spans 1 and 2), u + θ × r, both vectors in the
  /// pier's level frame (x along the track, y level toward +y, z up), as a reading of the
  /// unknowns (`element` −1). Throws std::invalid_argument where there is no such node.
  [[nodiscard]] AxisInterpolation support_reading(int line, SupportLocation where, const Eigen::Vector3d& offset,
                                                  const Eigen::Vector3d& direction) const;
  /// The full structure's DOFs (node·6 + NodalDof, each in its node's frame), fixed and tied
  /// ones included: what the unknowns expand into, u_full = T u.
  [[nodiscard]] Index full_dofs() const { return transformation_.rows(); }
  [[nodiscard]] Vector expand(const Vector& u) const { return transformation_ * u; }
  /// Nodal loads over the full DOFs as loads on the unknowns, Tᵀ f_full (a fixed DOF's load
  /// goes to its support, a tied one's to its master).
  [[nodiscard]] Vector restrict(const Vector& f_full) const { return transformation_.transpose() * f_full; }
  /// f_full += the nodal loads (consistent with the element's shape functions) of a load that
  /// does work on the reading of `point` at station s: `along`·(its value) + `turning`·(its
  /// slope along the station) — a force along the point's direction (N), and a moment (N·m)
  /// on the slope of that reading. Nothing off the bridge.
  void add_nodal_load(double s, const SectionPoint& point, double along, double turning, Vector& f_full) const;
  /// The resultant force (global components, N) of nodal loads over the full DOFs.
  [[nodiscard]] Eigen::Vector3d resultant(const Vector& f_full) const;
  /// Every girder end's bearing (span by span, start then end), then every pier base.
  [[nodiscard]] const std::vector<SupportSite>& support_sites() const { return support_sites_; }
  /// The reaction at a site in the state (u, v, a) expanded to full DOFs under the nodal loads
  /// f_full: the support's share of M a + C v + K u − f at the node's held DOFs.
  [[nodiscard]] SupportReaction reaction(const SupportSite& site, const Vector& u_full, const Vector& v_full,
                                         const Vector& a_full, const Vector& f_full) const;
  /// The section forces at fraction `at` ∈ [0, 1] of span `span` (0-based) in a state
  /// (u_full, v_full) under `loads`: the elastic and stiffness-proportional damping forces of
  /// the element there, K_e (u + a₁ v), less its own loads' consistent nodal forces, carried
  /// to the section by the equilibrium of the element's part behind it. Exact for the frame
  /// element under point loads; the lumped masses sit at the nodes, so no inertia lies
  /// between. At a node, the section just ahead of it, loads at the node behind it.
  [[nodiscard]] SectionForces section_forces(int span, double at, const Vector& u_full, const Vector& v_full,
                                             const std::vector<GirderLoad>& loads) const;
  /// The static state of the structure under its own weight (gravity g, m/s², along −Z on
  /// every node's lumped mass), over the unknowns, and that load over the full DOFs.
  [[nodiscard]] Vector self_weight_load(double gravity) const;
  [[nodiscard]] Vector self_weight_state(double gravity) const;

  /// The displacement of node DOF (span, node in span, dof) in state u, following ties.
  [[nodiscard]] double girder_dof(const Vector& u, int span, int node, int dof) const;

  /// Rows: the element's axes (x along the chord, y, z) in global components.
  [[nodiscard]] const Eigen::Matrix3d& element_frame(int element) const { return elements_[element].frame; }

 private:
  struct Node {
    Eigen::Vector3d position;  // m, global
    Eigen::Matrix3d frame;     // rows: tangent, lateral, up (girder: canted), global components
    int pier_line = 0;         // 0: girder; k ≥ 1: pier or cap of support line k
  };
  struct Element {
    int first_node, second_node;
    const SectionProperties* section;
    double start, length;   // girder: station of the first node and arc length, m
    double chord;           // m, straight distance between the nodes
    Eigen::Matrix3d frame;  // rows: element axis x, y, z
    std::array<Eigen::Matrix3d, 2> to_local;  // node frame → element frame, per end
    // Girder: the track frame's turn from the first node to the second, about a fixed axis
    // (first node's frame): the frame at ξ is the first node's turned by ξ·turn_angle.
    // Exact on arcs and straights, O(h²κ') on a clothoid.
    Eigen::Vector3d turn_axis = Eigen::Vector3d::UnitZ();
    double turn_angle = 0.0;  // rad
  };
  /// The section frame at ξ ∈ [0, 1] of a girder element (the track's frame there) in the
  /// element's: its columns are the section's axes in element components, so a section-frame
  /// vector v reads P·v in the chord's frame.
  [[nodiscard]] static Eigen::Matrix3d section_axes(const Element& element, double xi);
  /// The section frame's rotation per metre of station, in its own components: a vector v
  /// fixed in it changes along the station by P·(ω × v) in the chord's frame.
  [[nodiscard]] static Eigen::Vector3d section_turn_rate(const Element& element) {
    return (element.turn_angle / element.length) * element.turn_axis;
  }
  /// A girder end tied to a pier top: which of its DOFs, to which node, at which offset.
  struct Tie {
    int slave, master;
    std::array<bool, 6> tied;
    Eigen::Vector3d offset;  // master → slave, global, m
  };
  void build_girder(const BridgeSpec& spec);
  void build_piers(const BridgeSpec& spec);
  int add_element(int a, int b, const SectionProperties* section, const Eigen::Vector3d& up, double start,
                  double length);
  void build_constraints(const BridgeSpec& spec);
  void assemble();
  void fit_rayleigh(const BridgeSpec& spec);
  void list_support_sites();
  /// A section point's reading at station s on the DOFs of its element's two nodes, in the
  /// nodes' frames (interpolate() before the ties and supports).
  struct NodalReading {
    int element = -1;
    Eigen::Matrix<double, 12, 1> value, slope;
    std::array<bool, 6> used{};  // element-frame DOFs whose weight is not identically zero
  };
  [[nodiscard]] NodalReading nodal_reading(double s, const SectionPoint& point) const;
  /// The same weights on the element-frame DOFs of `element` at ξ ∈ [0, 1] (before the
  /// rotation into the nodes' frames).
  void local_reading(int element, double xi, const SectionPoint& point, NodalReading& reading) const;
  [[nodiscard]] int element_at(double s) const;
  [[nodiscard]] int girder_node(int span, int n) const { return span * (elements_per_span_ + 1) + n; }

  std::shared_ptr<const Alignment> alignment_;
  std::vector<double> span_start_;
  int elements_per_span_ = 0;
  int girder_elements_ = 0;  // elements_[0, girder_elements_) are the girder's, in travel order
  SectionProperties girder_section_, pier_section_, cap_section_;
  GirderOutline outline_;
  std::vector<Node> nodes_;
  std::vector<Element> elements_;
  std::vector<Tie> ties_;
  struct SupportNodes {
    int top = -1, cap_outside = -1, cap_inside = -1;  // -1: none (no cap beam)
  };
  std::vector<SupportNodes> support_nodes_;  // per support line − 1
  std::vector<bool> fixed_;                          // per full DOF (node*6 + dof)
  SparseMatrix transformation_;                      // full DOFs → unknowns: u_full = T u
  Eigen::SparseMatrix<double, Eigen::RowMajor, Index> transformation_rows_;
  SparseMatrix full_stiffness_;
  Vector full_mass_;  // lumped, per full DOF
  std::vector<SupportSite> support_sites_;
  std::vector<std::pair<int, int>> dof_of_unknown_;  // unknown → (node, dof)
  Vector mass_;
  SparseMatrix stiffness_, damping_;
  double rayleigh_a0_ = 0.0, rayleigh_a1_ = 0.0;
  std::array<double, 2> damping_hz_{0.0, 0.0};
};

/// Rayleigh coefficients (a₀, a₁) giving damping ratio ζ at circular frequencies ω₁, ω₂.
std::pair<double, double> rayleigh_coefficients(double zeta, double omega1, double omega2);

}  // namespace monovbi
