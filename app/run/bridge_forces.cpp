#include "app/run/bridge_forces.hpp"

#include <fmt/format.h>

#include "app/scenario/si_units.hpp"
#include "model/vehicle/vehicle.hpp"

namespace monovbi {

BridgeForces::BridgeForces(const Bridge& bridge, std::shared_ptr<const ForceRecovery> recovery, int reported_spans,
                           bool supports, const std::vector<SectionObservation>& sections)
    : bridge_(bridge), recovery_(std::move(recovery)) {
  const auto add = [&](std::string column, bool moment) {
    columns_.push_back(std::move(column));
    units_.push_back(moment ? si::newton_metre : si::newton);
  };
  const auto add_section = [&](const std::string& prefix, int span, double at, std::array<bool, 6> reported) {
    sections_.push_back({span, at, reported});
    for (std::size_t c = 0; c < kSectionComponentNames.size(); ++c)  // N, Vy, Vz: forces; T, My, Mz: moments
      if (reported[c]) add(fmt::format("{}.{}", prefix, kSectionComponentNames[c]), c >= 3);
  };
  if (supports) {
    for (const SupportSite& site : bridge.support_sites()) {
      const bool bearing = site.kind == SupportSite::Kind::bearing;
      // A pier between two reported spans; the buffer spans of a cut viaduct carry its error.
      if (bearing ? site.span >= reported_spans : site.line >= reported_spans) continue;
      sites_.push_back(site);
      const std::string prefix = bearing ? fmt::format("span{}.bearing_{}", site.span + 1, site.span_end ? "end" : "start")
                                         : fmt::format("pier{}.base", site.line);
      for (const char* component : {"fx", "fy", "fz"}) add(prefix + "." + component, false);
      add(prefix + ".mx", true);
      if (!bearing)
        for (const char* component : {"my", "mz"}) add(prefix + "." + component, true);
    }
  }
  // The sites' columns first, then the sections'.
  if (supports)
    for (int span = 0; span < reported_spans; ++span)
      add_section(fmt::format("span{}.mid", span + 1), span, 0.5, {true, true, true, true, true, true});
  for (const SectionObservation& section : sections) add_section(section.name, section.span - 1, section.at, section.components);

  // The weight's static state, on the finite-element bridge also when the run is reduced;
  // the weight is lumped at the nodes, so no load lies inside an element.
  const Vector f = bridge.self_weight_load(kGravity);
  const Vector zero = Vector::Zero(bridge.full_dofs());
  append_all({bridge.expand(bridge.self_weight_state(kGravity)), zero, zero}, f, {}, self_weight_);
}

void BridgeForces::append_all(const FullBridgeState& state, const Vector& f_full, const std::vector<GirderLoad>& loads,
                              std::vector<double>& values) const {
  for (const SupportSite& site : sites_) {
    const SupportReaction reaction = bridge_.reaction(site, state.u, state.v, state.a, f_full);
    values.insert(values.end(), reaction.force.data(), reaction.force.data() + 3);
    values.push_back(reaction.moment.x());
    if (site.kind == SupportSite::Kind::pier_base) values.insert(values.end(), {reaction.moment.y(), reaction.moment.z()});
  }
  for (const Section& section : sections_) {
    const SectionForces forces = bridge_.section_forces(section.span, section.at, state.u, state.v, loads);
    for (int c = 0; c < 6; ++c)
      if (section.reported[static_cast<std::size_t>(c)]) values.push_back(c < 3 ? forces.force[c] : forces.moment[c - 3]);
  }
}

void BridgeForces::read(const CoupledSystem& system, double t, const Vector& u, const Vector& v, const Vector& a,
                        std::vector<double>& values) const {
  RecoveredBridge recovered;  // of this call alone: a const BridgeForces is shared between runs
  recovery_->recover(system, t, u, v, a, recovered);
  read(recovered, values);
}

void BridgeForces::read(const RecoveredBridge& bridge, std::vector<double>& values) const {
  std::size_t k = values.size();
  append_all(bridge.state, bridge.f_full, bridge.loads, values);
  // The weight's forces on top of the train's (the displacements are from that state).
  for (double w : self_weight_) values[k++] += w;
}

}  // namespace monovbi
