#pragma once
// Sections used by several tests.

#include "model/bridge/section.hpp"

namespace monovbi::testing {

/// The Jiao-Xin PC track beam, solid 0.85 m × 1.5 m (scenarios/jiaoxin.toml, [bridge.section]).
inline SectionProperties pc_track_beam() {
  SectionProperties s;
  s.E = 3.45e10;
  s.G = s.E / (2 * (1 + 0.2));
  s.A = 1.275;
  s.I_vertical = 0.2391;
  s.I_lateral = 0.0768;
  s.J = 0.198;
  s.mass_per_length = 2500 * s.A;
  return s;
}

/// Yang & Yau (1997) beam: L = 25 m, E = 2.87 GPa, I = 2.9 m⁴, m = 2303 kg/m. The paper
/// gives no area or torsion properties; these stand-ins only affect axial, lateral and
/// torsional motion, which a vertical load on a straight beam does not excite.
inline SectionProperties yang_yau_beam() {
  SectionProperties s;
  s.E = 2.87e9;
  s.G = s.E / 2.4;
  s.A = 2.0;
  s.I_vertical = 2.9;
  s.I_lateral = 2.9;
  s.J = 4.0;
  s.mass_per_length = 2303;
  return s;
}

}  // namespace monovbi::testing
