#pragma once
// The bridge and the vehicles coupled through their moving contacts: one monolithic
// SecondOrderSystem with unknowns [bridge | vehicles].

#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "core/second_order_system.hpp"
#include "model/bridge/bridge.hpp"
#include "model/track/irregularity.hpp"
#include "model/bridge/reduced_bridge.hpp"
#include "model/vehicle/vehicle.hpp"

namespace monovbi {

/// The track's curvature and cant at a station, with their derivatives along it. Beyond
/// the alignment's ends the track continues as it ends (same curvature and cant).
struct TrackGeometry {
  double curvature = 0.0, curvature_rate = 0.0;             // 1/m, 1/m²
  double cant = 0.0, cant_rate = 0.0, cant_curvature = 0.0;  // rad, rad/m, rad/m²
};

class CoupledSystem final : public SecondOrderSystem {
 public:
  /// rigid_bridge: the tyres run on a rigid track (the bridge's unknowns stay at rest and
  /// carry no load), for vehicle-only studies on the same alignment.
  /// irregularity: the surfaces' deviations every contact reads at its station (null:
  /// smooth), on the bridge and on the rigid approach track alike.
  /// reduced: the bridge's unknowns are these generalised coordinates instead of the
  /// finite-element DOFs (null: the full model). It must reduce `bridge`.
  CoupledSystem(std::shared_ptr<const Bridge> bridge, VehicleModel vehicle, bool rigid_bridge = false,
                std::shared_ptr<const TrackIrregularity> irregularity = nullptr,
                std::shared_ptr<const ReducedBridge> reduced = nullptr);

  Index size() const override { return mass_.size(); }
  const Vector& mass_diagonal() const override { return mass_; }
  void residual(double t, const Vector& u, const Vector& v, const Vector& a,
                Vector& r) const override;
  /// The structural products over subsystem s's block only (M, C and K are block diagonal),
  /// then every contact as in residual(): the same sums in the same order on those rows.
  void subsystem_residual(std::size_t s, double t, const Vector& u, const Vector& v, const Vector& a,
                          Vector& r) const override;
  void tangent(double t, const Vector& u, const Vector& v, TangentCoefficients c,
               SparseMatrix& G) const override;
  /// One pass over the contacts for both blocks.
  void tangent_blocks(double t, const Vector& u, const Vector& v, SparseMatrix& by_u,
                      SparseMatrix& by_v) const override;
  std::uint64_t pattern_epoch(double t) const override;
  std::vector<double> breakpoints(double t0, double t1) const override;
  /// Where the motion law's acceleration jumps: the d'Alembert and longitudinal tyre loads do.
  std::vector<double> discontinuities(double t0, double t1) const override {
    return vehicle_.motion.jumps(t0, t1);
  }
  std::span<const Subsystem> subsystems() const override { return subsystems_; }
  void subsystem_tangent(std::size_t s, TangentCoefficients c, SparseMatrix& G) const override;
  /// F: the contacts' radial forces (N, compression positive, preload included), then the
  /// rolling tyres' lateral forces on the beam along the running surface's +y (N), then, when
  /// the speed changes, the longitudinal forces of the surface on the tyres that carry the
  /// train's inertia, along +x (N; m·a).
  void interaction_forces(double t, const Vector& u, const Vector& v, Vector& F) const override;
  /// Modes: one per unilateral contact, on while it touches (docs/theory.md §4.2); its
  /// switching function is the force P + k·g + c·ġ it would carry.
  std::size_t mode_count() const override { return unilateral_.size(); }
  void switching_functions(double t, const Vector& u, const Vector& v, std::span<double> g) const override;
  bool set_modes(std::span<const int> direction) override;
  /// Whether contact k is lifted off (unilateral contacts only).
  [[nodiscard]] bool lifted(std::size_t k) const { return lifted_[k] != 0; }
  /// A load the vehicle puts on the girder (Bridge::add_nodal_load).
  using GirderLoad = monovbi::GirderLoad;
  /// The tyres' loads on the girder at time t in the state (u, v): each contact's force
  /// (preload included) against its surface's direction, each gripping rolling tyre's
  /// cornering force at its patch and aligning torque. Empty on a rigid track.
  void girder_loads(double t, const Vector& u, const Vector& v, std::vector<GirderLoad>& loads) const;
  /// Names of interaction_forces' entries, in order.
  [[nodiscard]] std::vector<std::string> interaction_force_names() const;
  /// The suspension's forces in the state (u, v), N, in the order of their names: each bump
  /// stop's force on its car body along its travel's +y (−F(q): against the travel), then per
  /// coupler its tension (positive pulling the cars together: the train's quasi-static share
  /// plus the draft gear) and its lateral force on the rear car along +y.
  void suspension_forces(double t, const Vector& u, const Vector& v, std::vector<double>& F) const;
  [[nodiscard]] std::vector<std::string> suspension_force_names() const;
  /// Whether a bump stop touches in the state u: the equations are then nonlinear in u.
  [[nodiscard]] bool stops_engaged(const Vector& u) const;
  /// Where the running tyres' patches stick while the train stands (below kSlipFadeSpeed):
  /// between t_begin and t_end each carcass spring acts on its patch's lateral displacement
  /// relative to the surface (g_c, carcass_compressions) minus `patch[j]`, the displacement at
  /// which it stuck. Without one the springs act from the unknowns' zero. The application sets
  /// them from the static state where the train stands (docs/vehicle.md, "Limits of the
  /// suspension"): the physics keeps no memory of the run.
  struct StandingReference {
    double t_begin = 0.0, t_end = 0.0;  // s
    std::vector<double> patch;          // m, per rolling tyre
  };
  void set_standing_references(std::vector<StandingReference> references);
  /// g_c of every rolling tyre at t in the state u (m): the surface's lateral displacement at
  /// the patch relative to the tyre's, reference not subtracted.
  [[nodiscard]] std::vector<double> carcass_compressions(double t, const Vector& u) const;
  std::string unknown_name(Index i) const override;

  [[nodiscard]] const Bridge& bridge() const { return *bridge_; }
  /// The reduction the bridge's unknowns are coordinates of; null for the full model.
  [[nodiscard]] const ReducedBridge* reduced() const { return reduced_.get(); }
  [[nodiscard]] const VehicleModel& vehicle() const { return vehicle_; }
  /// Index of the vehicle's first unknown in the system.
  [[nodiscard]] Index vehicle_begin() const { return bridge_unknowns_; }
  /// Station of contact k at time t, m.
  [[nodiscard]] double station(std::size_t k, double t) const {
    return vehicle_.motion.station(t) - vehicle_.contacts[k].offset;
  }
  /// Below this speed (m/s) the rolling tyres' slip forces fade out linearly, to none at rest
  /// (docs/theory.md §4.1): the slip model's damping K_α/v has no meaning at a standstill.
  static constexpr double kSlipFadeSpeed = 1.0;
  /// Whether the train's speed changes (a ≠ 0 somewhere): the running tyres' longitudinal
  /// forces are then in interaction_forces(), after the rolling tyres' lateral ones.
  [[nodiscard]] bool changes_speed() const { return changes_speed_; }
  [[nodiscard]] TrackGeometry track_geometry(double s) const;
  /// The curve terms on the vehicle's unknowns at time t (N, N·m), added to f, whose
  /// vehicle unknowns start at index `first` (the residual subtracts them: scale −1).
  void add_curve_loads(double t, Vector& f, Index first, double scale = 1.0) const;

 private:
  /// The bridge surface's part of contact k's compression g = L·u at time t: its row over
  /// the bridge unknowns (values) and the row L' of the convective rate (slopes), so that
  /// ġ = L·v + speed·L'·u; the vehicle's part is −B from its weights.
  void contact_row(std::size_t k, double t, SurfaceRow& row) const;
  /// A section point's row at station s over the bridge's unknowns, full or reduced.
  void surface_row(double s, const SectionPoint& point, SurfaceRow& row) const;
  /// The surface's offset (m) from the body's frame at contact k's station, and its rate
  /// (m/s): a curve's chord offset −κa²/2, the cant's turn θ₀'a over the lever a, and the
  /// track irregularity of the contact's surface along its direction.
  [[nodiscard]] std::pair<double, double> geometric_offset(std::size_t k, double t) const;
  /// A rolling tyre's rows at time t: the running surface's lateral displacement at its
  /// patch, and the girder axis' lateral displacement there (whose slope is the rotation
  /// about the surface normal that the aligning torque works on).
  struct RollingRows {
    SurfaceRow patch, axis;
  };
  void rolling_rows(std::size_t j, double t, RollingRows& rows) const;
  /// Everything the contacts read at time t that does not depend on the state (the system
  /// is linear in (u, v) at a given t). The solvers evaluate the equations several times at
  /// one t — Newton iterations, coupling passes, the tangent, the output — and the rows'
  /// element search, shape functions and rotations, the alignment and the irregularity were
  /// most of a residual's cost, so they are computed once per t.
  struct Kinematics {
    double t = std::numeric_limits<double>::quiet_NaN();  // NaN: nothing computed yet
    std::vector<SurfaceRow> rows;                    // per contact: contact_row
    std::vector<std::pair<double, double>> offsets;  // per contact: geometric_offset
    std::vector<RollingRows> rolling;                // per rolling tyre: rolling_rows
    std::vector<double> frame_turn;                  // per rolling tyre: κ·lever at its body, rad
    std::vector<TrackGeometry> bodies;               // per curving body, at its station
    std::vector<ReducedBridge::StationFields> fields;  // reduced bridge: per distinct station
    std::size_t fields_used = 0;
    double speed = 0.0, acceleration = 0.0;  // the train's, m/s and m/s²
    // The rolling tyres' slip at this speed: α = gain·(ẏ_rel/slip_speed − ψ − κ·lever).
    double slip_gain = 1.0, slip_speed = 0.0;
    /// A standing tyre's carcass spring weight, 1 − slip_gain: its lateral stiffness takes
    /// over as the slip fades (0 at and above the fade speed).
    double standing_weight = 0.0;
    /// Per rolling tyre while standing_weight > 0: the running surface's lateral offset from the
    /// body's frame at its patch (m), a curve's chord offset and the cant's turn.
    std::vector<double> patch_offsets;
    /// The standing reference in force at this time (null: none), per rolling tyre.
    const std::vector<double>* stuck_at = nullptr;
    /// Per coupler: the relative lateral offset of the ends' frames at the joint (front minus
    /// rear, m) and its rate (m/s), and each end's frame turn κ·lever (rad, front and rear).
    struct CouplerGeometry {
      double offset = 0.0, rate = 0.0, front_turn = 0.0, rear_turn = 0.0;
    };
    std::vector<CouplerGeometry> couplers;
    std::vector<SurfaceRow> longitudinal;  // per longitudinal_contacts_ entry: its patch along x
  };
  /// The kinematics at time t, recomputed only when t differs from the last call's.
  [[nodiscard]] const Kinematics& kinematics(double t) const;
  /// Contact k's radial law now: F = P + k·g + c·ġ along its surface's direction while it
  /// touches (g its compression, ġ the rate), nothing once it has lifted off. The residual,
  /// both tangents, the vehicle's own coupling block, girder_loads, interaction_forces and
  /// the switching functions read a contact's force from here alone, so that a new tyre law
  /// is one edit. Linear in (g, ġ): its derivatives ∂F/∂g and ∂F/∂ġ are its coefficients.
  struct RadialLaw {
    double preload = 0.0;    // P, N
    double stiffness = 0.0;  // ∂F/∂g, N/m
    double damping = 0.0;    // ∂F/∂ġ, N·s/m
    bool lifted = false;
    /// A spring–damper: without one (a moving force) the force is P whatever the state.
    [[nodiscard]] bool stiff() const { return stiffness != 0.0 || damping != 0.0; }
    /// In the equations' derivatives now: stiff and touching.
    [[nodiscard]] bool active() const { return stiff() && !lifted; }
    /// F − P while touching, at compression g (m) and rate ġ (m/s).
    [[nodiscard]] double spring(double g, double g_dot) const { return stiffness * g + damping * g_dot; }
  };
  [[nodiscard]] RadialLaw radial_law(std::size_t k) const;
  /// Contact k's compression g (m) and its rate ġ (m/s) in the state (u, v): ∂g/∂u is its
  /// bridge row L and −w on the vehicle, ġ = L·v + speed·L'·u − w·v plus the geometry's rates.
  [[nodiscard]] std::pair<double, double> compression(std::size_t k, const Kinematics& now, const Vector& u,
                                                      const Vector& v) const;
  /// Contact k's force in the state (u, v): F (N, compression positive, P included) and
  /// F − P, the part that moves the vehicle (its weight balances P).
  struct RadialForce {
    double total = 0.0, dynamic = 0.0;
  };
  [[nodiscard]] RadialForce radial_force(std::size_t k, const Kinematics& now, const Vector& u, const Vector& v) const;
  /// k·g + c·ġ whether the contact touches or not: its force would be P plus this.
  [[nodiscard]] double spring_force(std::size_t k, const RadialLaw& law, const Kinematics& now, const Vector& u,
                                    const Vector& v) const;
  /// Whether contact k has a spring–damper (RadialLaw::stiff).
  [[nodiscard]] bool is_stiff(std::size_t k) const { return radial_law(k).stiff(); }
  /// Rolling tyre j's slip law now (docs/theory.md §4.1): while it grips, the surface pushes
  /// it with F = −K_α·α along the patch's lateral direction and twists it with M = K'_α·α
  /// about the surface normal; the beam takes both back. As RadialLaw, the one source of
  /// its forces for every reader; linear in α, so K_α and K'_α are their derivatives.
  struct SlipLaw {
    double cornering = 0.0;  // K_α, N/rad
    double aligning = 0.0;   // K'_α, N·m/rad
    bool grips = false;      // not lifted off (at rest the slip's gain is zero)
    double carcass = 0.0;    // N/m, a standing tyre's lateral stiffness (weighted as it stands)
  };
  [[nodiscard]] SlipLaw slip_law(std::size_t j) const;
  /// Rolling tyre j's carcass spring now, k_c (1 − gain) while it grips (N/m): the force on the
  /// tyre along +y is k·g_c, g_c the surface's lateral displacement at the patch relative to
  /// the tyre's (the patch sticks), the beam takes −k·g_c; ∂g_c/∂u is (patch row, −lateral weights).
  [[nodiscard]] double carcass_stiffness(std::size_t j, const Kinematics& now) const;
  [[nodiscard]] double carcass_compression(std::size_t j, const Kinematics& now, const Vector& u) const;
  /// r += the bump stops' forces (vehicle rows); terms += their tangent where they touch.
  void add_stop_forces(const Vector& u, Vector& r) const;
  /// r += the frame's Coriolis and gyroscopic forces on the curving bodies (VehicleModel::coriolis).
  void add_frame_rate_forces(const Kinematics& now, const Vector& v, Vector& r) const;
  /// Visits (row, column, ∂r/∂v) of the forces above, every one whether zero or not (a fixed pattern).
  template <class Visit>
  void for_each_frame_rate_term(const Kinematics& now, Visit&& visit) const;
  /// α of rolling tyre j (rad), docs/theory.md §4.1.
  [[nodiscard]] double slip_angle(std::size_t j, const Kinematics& now, const Vector& u, const Vector& v) const;
  /// The slip's gain and speed at train speed v (kSlipFadeSpeed).
  static std::pair<double, double> slip_fade(double v);
  /// ∂r/∂α of rolling tyre j: r gains α times these terms (system indices). Without the
  /// bridge's rows (empty `rows`), its terms on the vehicle alone.
  template <class Visit>
  void for_each_slip_reaction(std::size_t j, const RollingRows& rows, Visit&& visit) const;
  /// ∂α/∂v (per system index) of rolling tyre j at the slip's gain and speed; ∂α/∂u is
  /// −gain on its heading. Without the bridge's rows, its terms on the vehicle alone.
  template <class Visit>
  void for_each_slip_rate(std::size_t j, const RollingRows& rows, double gain, double speed, Visit&& visit) const;
  /// The surface's push m·a along the track on the tyre of longitudinal_contacts_[m], N.
  [[nodiscard]] double longitudinal_force(std::size_t m, const Kinematics& now) const {
    return vehicle_.contacts[longitudinal_contacts_[m]].longitudinal_mass * now.acceleration;
  }
  /// The section point contact k reads at station s: the axis itself for an axis contact.
  [[nodiscard]] SectionPoint contact_point(std::size_t k, double s) const;

  // The constructor's parts, in the order it calls them.
  void assemble_structure();
  void place_contacts();
  void place_rolling_patches();
  void find_longitudinal_contacts();
  /// The contacts' springs and the rolling tyres' slip seen from the vehicle alone.
  void assemble_vehicle_coupling();
  void list_coupled_vehicle_unknowns();

  std::shared_ptr<const Bridge> bridge_;
  std::shared_ptr<const ReducedBridge> reduced_;
  Index bridge_unknowns_ = 0;
  VehicleModel vehicle_;
  std::vector<SectionPoint> section_points_;  // per contact; unused for the axis
  std::vector<SectionPoint> rolling_patches_;  // per rolling tyre: the running surface, lateral
  std::vector<std::size_t> longitudinal_contacts_;  // the contacts with a longitudinal mass
  std::vector<SectionPoint> longitudinal_points_;   // per entry: its patch, read along the axis
  bool changes_speed_ = false;
  bool rigid_bridge_ = false;
  std::shared_ptr<const TrackIrregularity> irregularity_;
  Vector mass_;
  SparseMatrix mass_matrix_, stiffness_, damping_;  // block diagonal: structure and suspension
  SparseMatrix vehicle_contact_stiffness_, vehicle_contact_damping_;  // Σ k·BᵀB, Σ c·BᵀB
  /// subsystems_' entries: the bridge's unknowns, then the vehicles' (when there are any).
  enum Part : std::size_t { kBridgePart = 0, kVehiclesPart = 1 };
  std::vector<Subsystem> subsystems_;
  std::vector<std::size_t> unilateral_;  // the contacts that can lift off, one mode each
  /// The tangent's pattern for the contacts now in the equations — M, C, K and the coupling
  /// terms the contacts add, in the order tangent() generates them — with the position of
  /// every term in the pattern's values, so that assembling is scattering, not sorting. It is
  /// rebuilt when the sequence of coupling positions changes (a contact entering another
  /// element, a tyre lifting off), which tangent() checks term by term.
  struct TangentPattern {
    std::vector<std::pair<Index, Index>> coupling;  // (row, column) of each coupling term
    std::vector<Index> coupling_slot, mass_slot, damping_slot, stiffness_slot;
    SparseMatrix matrix;  // the pattern (values zero)
  };
  /// A term the contacts add to the tangent at (row, column): its parts of ∂r/∂u and ∂r/∂v.
  struct CouplingTerm {
    Index row, column;
    double by_u, by_v;
  };
  /// The state's and the switches' vehicle-only terms, appended to terms: the bump stops
  /// where they touch (their tangent depends on u) and the frame's Coriolis terms.
  void add_suspension_terms(const Kinematics& now, const Vector& u, std::vector<CouplingTerm>& terms) const;
  /// The contacts' terms at t into coupling_terms_, with the pattern rebuilt if they moved.
  void generate_coupling_terms(double t, const Vector& u) const;
  /// A reduced bridge's terms: every contact couples every coordinate, so the coordinate
  /// blocks are summed as dense products (Lᵀ·D·L) and each of their entries is one term.
  void generate_reduced_coupling_terms(const Kinematics& now) const;
  /// G = c.mass·M + c.damping·∂r/∂v + c.stiffness·∂r/∂u from the terms last generated.
  void assemble_tangent(TangentCoefficients c, SparseMatrix& G) const;
  void rebuild_tangent_pattern(const std::vector<CouplingTerm>& terms) const;
  /// r += the contacts' forces, the rolling tyres' slip forces and the curve terms (r = … − f).
  void add_interaction_terms(double t, const Vector& u, const Vector& v, Vector& r) const;

  // The system's state: its modes (per contact, changed by set_modes() alone), and caches in
  // mutable members — the last time's kinematics, the tangent's pattern and scratch. A
  // CoupledSystem is not to be shared by two runs or threads at once (each sweep case builds
  // its own).
  std::vector<char> lifted_;
  std::vector<StandingReference> standing_references_;
  mutable Kinematics kinematics_;
  mutable TangentPattern tangent_pattern_;
  mutable std::vector<CouplingTerm> coupling_terms_;
  mutable std::vector<std::pair<Index, std::pair<double, double>>> support_;  // one contact's (L, L')
  /// Reduced bridge: the vehicle unknowns any contact or rolling tyre reads, and scratch for
  /// the dense coupling blocks.
  std::vector<Index> coupled_vehicle_unknowns_;
  std::vector<int> coupled_index_;  // per vehicle unknown: its place in the list above, or −1
  struct DenseCoupling {
    Eigen::MatrixXd left, right_u, right_v;          // one row per contact or rolling tyre
    Eigen::MatrixXd bridge_u, bridge_v;              // coordinates × coordinates
    Eigen::MatrixXd to_vehicle_u, to_vehicle_v;      // coordinates × coupled vehicle unknowns
    Eigen::MatrixXd from_vehicle_u, from_vehicle_v;  // coupled vehicle unknowns × coordinates
  };
  mutable DenseCoupling dense_;
};

}  // namespace monovbi
