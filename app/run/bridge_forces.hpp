#pragma once
// The forces bridge engineers design for, read off a state of the coupled system: each
// bearing's reaction on its girder end, each pier base's forces and moments, and the stress
// resultants at girder sections, the structure's own weight included (docs/output.md,
// "Bridge forces"). On a reduced bridge they are recovered by the mode-acceleration method
// (ForceRecovery), so that they hold static equilibrium wherever the train stands.

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "app/scenario/scenario.hpp"
#include "model/coupled_system.hpp"
#include "model/force_recovery.hpp"

namespace monovbi {

class BridgeForces {
 public:
  /// `supports`: the bearings of spans 1 … reported_spans and the piers between them, and
  /// the section forces at each of those spans' mid-span; then the `sections` asked for.
  BridgeForces(const Bridge& bridge, std::shared_ptr<const ForceRecovery> recovery, int reported_spans, bool supports,
               const std::vector<SectionObservation>& sections);

  /// "span1.bearing_start.fz", "pier1.base.my", "span2.mid.My", "NAME.Vz", …: four
  /// components per bearing (fx, fy, fz, mx), six per pier base (fx, fy, fz, mx, my, mz),
  /// those asked for per section (N, Vy, Vz, T, My, Mz); N and N·m.
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  /// Their SI units, one per column: N for a force, N*m for a moment.
  [[nodiscard]] const std::vector<std::string_view>& units() const { return units_; }
  /// The same columns under the structure's own weight alone (static).
  [[nodiscard]] const std::vector<double>& self_weight() const { return self_weight_; }
  /// The columns' values at time t in a state (u, v, a) of a system on this bridge, appended
  /// to `values`.
  void read(const CoupledSystem& system, double t, const Vector& u, const Vector& v, const Vector& a,
            std::vector<double>& values) const;
  /// The same from the bridge already recovered at that state.
  void read(const RecoveredBridge& bridge, std::vector<double>& values) const;

 private:
  struct Section {
    int span;  // 0-based
    double at;
    std::array<bool, 6> reported;
  };
  /// The columns of every site and section in a full state under the loads f_full (and,
  /// inside the girder's elements, `loads`), appended to `values`.
  void append_all(const FullBridgeState& state, const Vector& f_full, const std::vector<GirderLoad>& loads,
                  std::vector<double>& values) const;

  const Bridge& bridge_;
  std::shared_ptr<const ForceRecovery> recovery_;
  std::vector<SupportSite> sites_;
  std::vector<Section> sections_;
  std::vector<std::string> columns_;
  std::vector<std::string_view> units_;
  std::vector<double> self_weight_;
};

}  // namespace monovbi
