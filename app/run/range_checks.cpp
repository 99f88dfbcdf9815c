#include "app/run/range_checks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "app/run/tyre_forces.hpp"

namespace monovbi {

namespace {

/// The time each output sample stands for: half the intervals on either side of it (at the
/// ends the one beside it), so that a condition holding at every sample lasts the whole run.
std::vector<double> sample_durations(const History& h) {
  const std::size_t n = h.rows.size();
  std::vector<double> durations(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double half = 0.5 * (h.rows[i + 1][0] - h.rows[i][0]);
    durations[i] += half, durations[i + 1] += half;
  }
  return durations;
}

/// Where one tyre's radial force meets a condition (in tension, lifted off) at the output
/// times: for how long in all and at the longest stretch, when first, and its lowest force.
struct Stretch {
  double total_s = 0.0, longest_s = 0.0;
  double first_time_s = std::numeric_limits<double>::quiet_NaN();
  double lowest_N = std::numeric_limits<double>::infinity(), lowest_time_s = 0.0;
  [[nodiscard]] bool found() const { return total_s > 0.0 || !std::isnan(first_time_s); }
};

/// Over every tyre's radial force: how many met the condition, with the extremes and whose.
struct TyreSurvey {
  int count = 0;
  std::array<int, 3> by_kind{};  // running, guide, stabilising
  double total_s = 0.0, longest_s = 0.0, lowest_N = std::numeric_limits<double>::infinity();
  double first_time_s = std::numeric_limits<double>::infinity(), lowest_time_s = 0.0;
  std::string longest_tyre, lowest_tyre, first_tyre;

  /// "4 guide, 8 stabilising": each kind's share of the count.
  [[nodiscard]] std::string kinds() const {
    static constexpr std::array<const char*, 3> names{"running", "guide", "stabilising"};
    std::vector<std::string> parts;
    for (std::size_t k = 0; k < names.size(); ++k)
      if (by_kind[k] > 0) parts.push_back(fmt::format("{} {}", by_kind[k], names[k]));
    return fmt::format("{}", fmt::join(parts, ", "));
  }
};

std::size_t kind_of(const std::string& tyre) {
  if (tyre.find(".guide.") != std::string::npos) return 1;
  if (tyre.find(".stabilising.") != std::string::npos) return 2;
  return 0;
}

/// Every radial tyre force of the run against `holds` (true where the condition is met).
template <class Condition>
TyreSurvey survey_tyres(const History& tyres, Condition holds) {
  const std::vector<double> durations = sample_durations(tyres);
  TyreSurvey survey;
  for (std::size_t j = 1; j < tyres.columns.size(); ++j) {
    if (tyre_force_of(tyres.columns[j]) != TyreForce::radial) continue;
    Stretch s;
    double stretch = 0.0;
    for (std::size_t i = 0; i < tyres.rows.size(); ++i) {
      const double force = tyres.rows[i][j], t = tyres.rows[i][0];
      if (!holds(force)) {
        stretch = 0.0;
        continue;
      }
      if (std::isnan(s.first_time_s)) s.first_time_s = t;
      if (force < s.lowest_N) s.lowest_N = force, s.lowest_time_s = t;
      s.total_s += durations[i];
      s.longest_s = std::max(s.longest_s, stretch += durations[i]);
    }
    if (!s.found()) continue;
    const std::string& tyre = tyres.columns[j];
    ++survey.count, ++survey.by_kind[kind_of(tyre)];
    survey.total_s += s.total_s;
    if (s.longest_s > survey.longest_s || survey.longest_tyre.empty())
      survey.longest_s = s.longest_s, survey.longest_tyre = tyre;
    if (s.lowest_N < survey.lowest_N)
      survey.lowest_N = s.lowest_N, survey.lowest_time_s = s.lowest_time_s, survey.lowest_tyre = tyre;
    if (s.first_time_s < survey.first_time_s) survey.first_time_s = s.first_time_s, survey.first_tyre = tyre;
  }
  return survey;
}

/// A tyre warning's fields: what every kind of them gives, `time_s` and `tyre` its own event's.
nlohmann::ordered_json tyre_warning(const char* kind, std::string message, const TyreSurvey& s, double time,
                                    const std::string& tyre) {
  return {{"kind", kind},
          {"message", std::move(message)},
          {"count", s.count},
          {"time_s", time},
          {"tyre", tyre},
          {"total_duration_s", s.total_s},
          {"longest_duration_s", s.longest_s},
          {"longest_tyre", s.longest_tyre}};
}

nlohmann::ordered_json tyre_tension(const History& tyres) {
  const TyreSurvey s = survey_tyres(tyres, [](double force) { return force < RangeLimits::radial_force_N; });
  if (s.count == 0) return nullptr;
  nlohmann::ordered_json warning = tyre_warning(
      "tyre_tension",
      fmt::format("tyres: {} tyres pulled ({}; bilateral contact in tension), down to {:.1f} kN at t = {:.3f} s "
                  "({}), {:.3g} s summed over them, {:.3g} s the longest ({}); the model holds for compression "
                  "only: set vehicle.unilateral_tyres = true to let them lift off (docs/theory.md §4.2), "
                  "or raise the estimated preloads (vehicle.parameters.guide_preload, "
                  "stabilising_preload; docs/vehicle.md)",
                  s.count, s.kinds(), s.lowest_N / 1e3, s.lowest_time_s, s.lowest_tyre, s.total_s, s.longest_s,
                  s.longest_tyre),
      s, s.lowest_time_s, s.lowest_tyre);
  warning["min_force_N"] = s.lowest_N;
  warning["limit_N"] = RangeLimits::radial_force_N;
  return warning;
}

nlohmann::ordered_json tyre_lift_off(const History& tyres) {
  // A lifted unilateral tyre carries exactly nothing (docs/theory.md §4.2).
  const TyreSurvey s = survey_tyres(tyres, [](double force) { return force <= RangeLimits::radial_force_N; });
  if (s.count == 0) return nullptr;
  return tyre_warning(
      "tyre_lift_off",
      fmt::format("tyres: {} tyres lifted off ({}; unilateral contact), the first at t = {:.3f} s ({}), "
                  "{:.3g} s summed over them, {:.3g} s the longest ({}); a lifted guide or stabilising tyre no "
                  "longer holds its bogie on the beam, and a lifted running tyre keeps its share of a speed "
                  "change's longitudinal force (docs/theory.md §4.3): check the estimated preloads "
                  "(vehicle.parameters.guide_preload, stabilising_preload; docs/vehicle.md)",
                  s.count, s.kinds(), s.first_time_s, s.first_tyre, s.total_s, s.longest_s, s.longest_tyre),
      s, s.first_time_s, s.first_tyre);
}

nlohmann::ordered_json suspension_travel(const std::vector<Peak>& travel) {
  struct Axis {
    const char* suffix;
    double limit;
    const Peak* largest = nullptr;
  };
  std::array<Axis, 2> axes{Axis{".lateral_travel", RangeLimits::lateral_travel_m},
                           Axis{".roll_travel", RangeLimits::roll_travel_rad}};
  std::vector<std::string> beyond;  // bogies beyond either limit
  for (const Peak& peak : travel)
    for (Axis& axis : axes) {
      if (!peak.name.ends_with(axis.suffix)) continue;
      if (!axis.largest || std::abs(peak.value) > std::abs(axis.largest->value)) axis.largest = &peak;
      const std::string bogie = peak.name.substr(0, peak.name.size() - std::string_view(axis.suffix).size());
      if (std::abs(peak.value) > axis.limit && std::find(beyond.begin(), beyond.end(), bogie) == beyond.end())
        beyond.push_back(bogie);
    }
  if (beyond.empty()) return nullptr;
  const Peak &lateral = *axes[0].largest, &roll = *axes[1].largest;
  const auto bogie_of = [](const Peak& p) { return p.name.substr(0, p.name.rfind('.')); };
  // The message names the axes beyond their stops; the numbers give both.
  std::vector<std::string> parts;
  if (std::abs(lateral.value) > RangeLimits::lateral_travel_m)
    parts.push_back(fmt::format("{:.1f} mm lateral ({}, t = {:.3f} s; stops at ±{:.0f} mm)", 1e3 * lateral.value,
                                bogie_of(lateral), lateral.time, 1e3 * RangeLimits::lateral_travel_m));
  if (std::abs(roll.value) > RangeLimits::roll_travel_rad)
    parts.push_back(fmt::format("{:.1f} mrad of roll ({}, t = {:.3f} s; stops at ±{:.0f} mrad)", 1e3 * roll.value,
                                bogie_of(roll), roll.time, 1e3 * RangeLimits::roll_travel_rad));
  return {{"kind", "suspension_travel"},
          {"message", fmt::format("suspension: the car body travelled beyond the estimated stops of the secondary "
                                  "suspension over {} bogies, up to {} relative to the bogie: laterally the body then rides on its "
                                  "modelled bump stops (vehicle.parameters.lateral_stop_*, whose forces output.suspension "
                                  "writes), in roll beyond the air springs' stroke, which the model does not limit "
                                  "(docs/output.md, \"Warnings\")",
                                  beyond.size(), fmt::join(parts, " and "))},
          {"count", beyond.size()},
          {"lateral_travel_m", lateral.value},
          {"lateral_time_s", lateral.time},
          {"lateral_bogie", bogie_of(lateral)},
          {"lateral_limit_m", RangeLimits::lateral_travel_m},
          {"roll_travel_rad", roll.value},
          {"roll_time_s", roll.time},
          {"roll_bogie", bogie_of(roll)},
          {"roll_limit_rad", RangeLimits::roll_travel_rad}};
}

nlohmann::ordered_json speed_outside_studies(double top_speed) {
  constexpr double lo = RangeLimits::studied_speed_min_m_per_s, hi = RangeLimits::studied_speed_max_m_per_s;
  if (top_speed >= lo && top_speed <= hi) return nullptr;
  return {
      {"kind", "speed_outside_studies"},
      {"message", fmt::format("speed: the train's top speed is {:.1f} km/h ({:.2f} m/s), {} the {:.0f}–{:.0f} km/h of "
                              "the studies that chose the defaults (the reduced bridge's cutoff, the time step; "
                              "docs/validation.md): check the result at this speed with --error-estimate and "
                              "bridge.reduction = \"none\"",
                              3.6 * top_speed, top_speed, top_speed > hi ? "above" : "below", 3.6 * lo, 3.6 * hi)},
      {"max_speed_m_per_s", top_speed},
      {"studied_min_m_per_s", lo},
      {"studied_max_m_per_s", hi}};
}

}  // namespace

nlohmann::ordered_json range_warnings(const Simulation& simulation, const RunResult& result) {
  nlohmann::ordered_json warnings = nlohmann::ordered_json::array();
  const auto add = [&](nlohmann::ordered_json warning) {
    if (!warning.is_null()) warnings.push_back(std::move(warning));
  };
  const VehicleSpec& vehicle = simulation.scenario().vehicle;
  if (!result.tyres.columns.empty())
    add(vehicle.unilateral_tyres ? tyre_lift_off(result.tyres) : tyre_tension(result.tyres));
  add(suspension_travel(result.suspension_travel));
  // The crawl runs no speed term: its speed is no speed of the studies.
  if (vehicle.type == VehicleType::monorail && result.solver_name != "quasi-static")
    add(speed_outside_studies(simulation.system().vehicle().motion.max_speed()));
  return warnings;
}

void print_warnings(std::ostream& out, const nlohmann::ordered_json& warnings, std::string_view prefix) {
  for (const auto& warning : warnings)
    fmt::print(out, "{}warning: {}\n", prefix, warning.at("message").get<std::string>());
}

}  // namespace monovbi
