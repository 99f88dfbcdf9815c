#include "app/output/provenance.hpp"

#include <cstdint>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>

#ifndef MONOVBI_VERSION
#define MONOVBI_VERSION "unknown"
#endif
#ifndef MONOVBI_COMMIT
#define MONOVBI_COMMIT "unknown"
#endif

namespace monovbi {

namespace {

/// The settings that the chosen integrator reads, and no other: a Newmark run has no rtol.
nlohmann::ordered_json solver_settings(const IntegratorOptions& s, double output_rate) {
  nlohmann::ordered_json solver{{"name", s.name}};
  const bool fixed_step = s.name == "newmark-staggered" || s.name == "newmark" || s.name == "generalized-alpha";
  if (fixed_step) {
    solver["dt_max_s"] = s.dt;
    // The step taken: each output interval split into equal steps no longer than dt.
    solver["dt_s"] = fixed_step_in_interval(1.0 / output_rate, s.dt);
  }
  if (s.name == "newmark-staggered" || s.name == "newmark") {
    solver["beta"] = s.beta;
    solver["gamma"] = s.gamma;
  }
  if (s.name == "newmark-staggered") {
    solver["coupling_tolerance"] = s.coupling_tolerance;
    solver["max_coupling_iterations"] = s.max_coupling_iterations;
  }
  if (s.name == "generalized-alpha") solver["rho_inf"] = s.rho_inf;
  if (s.name == "ida" || s.name == "arkode") {
    solver["rtol"] = s.rtol;
    solver["atol_m"] = s.atol;
    solver["atol_velocity_m_per_s"] = s.atol_velocity;
    solver["linear_solver"] = s.linear_solver;
    solver["at_breakpoints"] = s.at_breakpoints;
    solver["max_steps"] = s.max_steps;
  }
  if (s.name == "ida") solver["max_order"] = s.max_order;
  if (s.name == "arkode") {
    solver["table"] = s.table;
    if (s.fixed_step > 0.0) solver["fixed_step_s"] = s.fixed_step;
  }
  return solver;
}

nlohmann::ordered_json bridge_settings(const Scenario& scenario) {
  if (scenario.rigid_bridge) return {{"rigid", true}};
  nlohmann::ordered_json bridge{{"reduction", scenario.reduction ? "modal" : "none"}};
  if (scenario.reduction) {
    bridge["modes_up_to_hz"] = scenario.reduction->modes_up_to;
    bridge["correction_points"] = scenario.reduction->correction_points;
    bridge["recovery"] = scenario.output.recovery == ForceRecoveryMethod::mode_acceleration ? "mode-acceleration"
                                                                                             : "mode-displacement";
  }
  bridge["spans_modelled"] = scenario.spans_modelled.all ? "all" : "reached";
  if (!scenario.spans_modelled.all) bridge["spans_beyond_reach"] = scenario.spans_modelled.beyond_reach;
  return bridge;
}

}  // namespace

std::string_view program_version() { return MONOVBI_VERSION; }

std::string_view source_commit() { return MONOVBI_COMMIT; }

std::string version_line() { return fmt::format("monovbi {} (commit {})", program_version(), source_commit()); }

std::string fnv1a64_hex(std::string_view bytes) {
  std::uint64_t hash = 0xcbf29ce484222325u;  // the FNV offset basis and prime for 64 bits
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3u;
  }
  return fmt::format("{:016x}", hash);
}

std::string file_fnv1a64_hex(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot be read for its hash", file.string()));
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return fnv1a64_hex(bytes);
}

namespace {

nlohmann::ordered_json provenance(const Scenario& scenario, nlohmann::ordered_json file, const std::string& hash,
                                  const std::vector<std::string>& overrides) {
  return {{"program", "monovbi"},
          {"version", program_version()},
          {"commit", source_commit()},
          {"scenario_file", std::move(file)},
          {"scenario_fnv1a64", hash},
          {"overrides", overrides},
          {"solver", solver_settings(scenario.solver, scenario.output.rate)},
          {"bridge", bridge_settings(scenario)}};
}

}  // namespace

nlohmann::ordered_json provenance_of(const Scenario& scenario, const std::vector<std::string>& overrides) {
  return provenance(scenario, scenario.file.string(), file_fnv1a64_hex(scenario.file), overrides);
}

nlohmann::ordered_json provenance_of_tables(const Scenario& scenario, std::string_view toml_text,
                                            const std::vector<std::string>& overrides) {
  return provenance(scenario, nullptr, fnv1a64_hex(toml_text), overrides);
}

}  // namespace monovbi
