#pragma once
// The curved viaduct the assembly benchmarks build: N simply supported spans of 20 m,
// 20 elements each, on one circular arc (R = 150 m, right-hand, 12 % superelevation), with
// the PC track beam on the piers, cap beams and bearings of scenarios/jiaoxin.toml, and no
// damping (ζ = 0: no modal analysis runs in the constructor).

#include <memory>
#include <vector>

#include "model/track/alignment.hpp"
#include "model/bridge/bridge.hpp"
#include "tests/support/sections.hpp"

namespace monovbi::bench {

inline constexpr double kSpanLength = 20.0;  // m
inline constexpr int kElementsPerSpan = 20;
inline constexpr double kRadius = 150.0;  // m
inline constexpr double kSuperelevation = 0.12;

inline BridgeSpec curved_viaduct(int spans) {
  BridgeSpec spec;
  spec.spans.assign(static_cast<std::size_t>(spans), kSpanLength);
  spec.elements_per_span = kElementsPerSpan;
  spec.section = testing::pc_track_beam();
  spec.alignment = std::make_shared<const Alignment>(
      Alignment::circular_arc(spans * kSpanLength, kRadius, CurveDirection::right, kSuperelevation));
  spec.damping_ratio = 0.0;
  SectionProperties pier;  // 1.6 m square RC column, as in scenarios/jiaoxin.toml
  pier.E = 3.25e10, pier.G = 1.354e10, pier.A = 2.56, pier.I_vertical = pier.I_lateral = 0.5461;
  pier.J = 0.9216, pier.mass_per_length = 2500 * pier.A;
  spec.supports.piers = true;
  spec.supports.pier.height = 10.0;
  spec.supports.pier.elements = 5;
  spec.supports.pier.section = pier;
  spec.supports.pier.cap_length = 2.4;
  spec.supports.pier.cap_section = pier;
  spec.supports.bearing_offset = 1.0;
  return spec;
}

}  // namespace monovbi::bench
