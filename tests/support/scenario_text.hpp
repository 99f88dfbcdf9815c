#pragma once
// The TOML blocks the tests' scenarios are made of, each written once: a test composes its
// scenario by concatenating them (the order is the file's) and writes it with write_temp_file
// (tests/support/temp_files.hpp).

#include <string>

#include "tests/support/temp_files.hpp"

namespace monovbi::testing::toml_text {

/// `name = "NAME"`.
inline std::string name(const std::string& name) { return "name = \"" + name + "\"\n"; }

/// [bridge] with `spans` (a TOML array) of `elements_per_span` elements each.
inline std::string bridge(const std::string& spans, int elements_per_span) {
  return "[bridge]\nspans = " + spans + "\nelements_per_span = " + std::to_string(elements_per_span) + "\n";
}

/// Yang & Yau's girder (scenarios/yang-yau.toml) with the shear modulus `G` (TOML text).
inline std::string yang_yau_section(const std::string& G) {
  return "[bridge.section]\nE = 2.87e9\nG = " + G +
         "\nA = 2.0\nI_vertical = 2.9\nI_lateral = 2.9\nJ = 4.0\nmass_per_length = 2303.0\n";
}

/// The Jiao-Xin track beam's concrete section (scenarios/jiaoxin.toml).
inline const std::string kJiaoxinSection =
    "[bridge.section]\nE = 3.45e10\nG = 1.4375e10\nA = 1.275\nI_vertical = 0.2391\nI_lateral = 0.0768\nJ = 0.198\n"
    "density = 2500.0\n";

/// Yang & Yau's car: one sprung mass at 100 km/h.
inline const std::string kSprungMass =
    "[vehicle]\ntype = \"sprung_mass\"\nspeed_kmh = 100.0\nmass = 5750.0\nstiffness = 1.595e6\n";

/// One car of the Jiao-Xin monorail train.
inline const std::string kOneMonorailCar = "[vehicle]\ntype = \"monorail\"\ncars = 1\n";

/// [solver] naming the integrator `name`.
inline std::string solver(const std::string& name) { return "[solver]\nname = \"" + name + "\"\n"; }

/// A sweep file's first line: the scenario its cases vary.
inline std::string sweep_of(const std::string& scenario) { return "scenario = \"" + scenario + "\"\n"; }

/// Yang & Yau's sprung mass over one 25 m span of their girder, by the Newmark scheme.
inline std::string sprung_mass_on_a_span(int elements_per_span, const std::string& G) {
  return bridge("[25.0]", elements_per_span) + yang_yau_section(G) + kSprungMass + solver("newmark");
}

}  // namespace monovbi::testing::toml_text
