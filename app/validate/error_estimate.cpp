#include "app/validate/error_estimate.hpp"

#include <chrono>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "app/output/output.hpp"
#include "solvers/integrator_traits.hpp"
#include "solvers/newmark_family.hpp"

namespace monovbi {

namespace {

/// The step the fixed-step integrators really take: Δt shortened to divide the output interval.
double effective_step(double dt, double output_interval_s) {
  return output_interval_s / static_cast<double>(newmark::steps_in_interval(output_interval_s, dt));
}

nlohmann::ordered_json settings_of(const IntegratorOptions& o) {
  const IntegratorTraits traits = integrator_traits(o);
  if (traits.knob == Refinement::tolerance)
    return {{"rtol", o.rtol}, {"atol_m", o.atol}, {"atol_velocity_m_per_s", o.atol_velocity}};
  // Each step under its own option's name.
  const char* key = traits.step == &IntegratorOptions::fixed_step ? "fixed_step_s" : "dt_s";
  nlohmann::ordered_json s = {{key, o.*traits.step}};
  if (traits.iterates_coupling) s["coupling_tolerance"] = o.coupling_tolerance;
  return s;
}

/// |d| at round-off of the peak: the sequence says nothing about an order.
bool negligible(double d, double peak) { return std::abs(d) <= 1e-12 * std::max(std::abs(peak), 1e-300); }

using Json = nlohmann::ordered_json;

double elapsed_s(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

Json relative_or_null(double value, double reference) {
  return reference != 0.0 ? Json(value / std::abs(reference)) : Json(nullptr);
}

}  // namespace

RefinementPlan plan_refinement(const IntegratorOptions& base, int runs, double output_interval_s) {
  if (runs != 2 && runs != 3) throw std::invalid_argument(fmt::format("error estimate: {} runs (expected 2 or 3)", runs));
  const IntegratorTraits traits = integrator_traits(base);
  RefinementPlan plan;
  plan.refinement = traits.knob;
  plan.formal_order = traits.order;
  IntegratorOptions first = base;
  if (plan.refinement == Refinement::step) first.*traits.step = effective_step(base.*traits.step, output_interval_s);
  plan.runs.push_back(first);
  for (int k = 1; k < runs; ++k) {
    IntegratorOptions finer = plan.runs.back();
    if (plan.refinement == Refinement::tolerance) {
      finer.rtol /= 10, finer.atol /= 10, finer.atol_velocity /= 10;
    } else {
      finer.*traits.step /= 2;
    }
    plan.runs.push_back(finer);
  }
  if (traits.iterates_coupling) {
    IntegratorOptions tighter = first;
    tighter.coupling_tolerance /= 100;
    plan.coupling_rerun = tighter;
  }
  return plan;
}

PeakErrorEstimate estimate_step_error(const std::vector<double>& peaks, int formal_order) {
  PeakErrorEstimate e;
  const double d1 = peaks[0] - peaks[1];
  // difference: the coarser peak − the finest; the limit lies beyond the finest by difference/(2^p − 1).
  auto extrapolate = [&](double finest, double difference, double order) {
    e.order = order;
    e.extrapolated = finest - difference / (std::pow(2.0, order) - 1.0);
    e.estimate = peaks[0] - e.extrapolated;
  };
  if (peaks.size() == 2) {
    if (negligible(d1, peaks[0])) return {d1, peaks[1], std::nullopt, "", std::nullopt};
    extrapolate(peaks[1], d1, formal_order);
    e.order_source = "formal";
    return e;
  }
  const double d2 = peaks[1] - peaks[2];
  if (negligible(d1, peaks[0]) && negligible(d2, peaks[0])) return {peaks[0] - peaks[2], peaks[2], std::nullopt, "", std::nullopt};
  const double ratio = d2 != 0.0 ? d1 / d2 : 0.0;
  const double observed = ratio > 0.0 ? std::log2(ratio) : std::nan("");
  // Outside [0.5, 8] the sequence is not in its asymptotic range (a peak moving between
  // output samples, or errors of opposite sign): the formal order is the better guess.
  const bool usable = std::isfinite(observed) && observed >= 0.5 && observed <= 8.0;
  extrapolate(peaks[2], d2, usable ? observed : formal_order);
  e.order_source = usable ? "observed" : "formal";
  return e;
}

PeakErrorEstimate estimate_tolerance_error(const std::vector<double>& peaks) {
  PeakErrorEstimate e;
  const double d1 = peaks[0] - peaks[1];
  if (peaks.size() == 2) {
    if (negligible(d1, peaks[0])) return {d1, peaks[1], std::nullopt, "", std::nullopt};
    // error ∝ rtol: e(r) − e(r/10) = 0.9 e(r).
    e.estimate = d1 / 0.9;
    e.extrapolated = peaks[0] - e.estimate;
    e.order = 1.0;
    e.order_source = "formal";
    return e;
  }
  const double d2 = peaks[1] - peaks[2];
  if (negligible(d1, peaks[0]) && negligible(d2, peaks[0])) return {peaks[0] - peaks[2], peaks[2], std::nullopt, "", std::nullopt};
  if (d2 != 0.0) e.ratio = d1 / d2;
  if (e.ratio && *e.ratio > 1.0) {
    e.order = std::log10(*e.ratio);
    e.order_source = "observed";
    e.extrapolated = peaks[2] - d2 / (*e.ratio - 1.0);
  } else {
    // Not shrinking with the tolerance: the finest run stands for the limit.
    e.extrapolated = peaks[2];
    e.order_source = "";
  }
  e.estimate = peaks[0] - e.extrapolated;
  return e;
}

std::vector<PeakSequence> peaks_of(const Json& summary) {
  std::vector<PeakSequence> peaks;
  for (const char* group : {"bridge", "vehicles"}) {
    if (!summary.contains(group)) continue;
    for (const auto& [probe, values] : summary[group].items())
      for (const auto& [key, value] : values.items()) peaks.push_back({group, probe, key, {value.get<double>()}});
  }
  return peaks;
}

namespace {

/// The reduction's share of the peaks' error: the same run, with the same integrator
/// settings, on the finite-element bridge the reduction is built from. A rerun at a higher
/// cutoff was tried and is not enough: on a curve part of the lateral peaks' difference does
/// not shrink with the cutoff (docs/validation.md, "The reduced bridge against the
/// finite-element bridge").
Json reduction_share(const Simulation& simulation, const std::vector<PeakSequence>& peaks, std::ostream* progress) {
  const auto started = std::chrono::steady_clock::now();
  Scenario full = simulation.scenario();
  const ReductionSpec spec = *full.reduction;
  full.reduction.reset();
  if (progress) fmt::print(*progress, "error estimate: rerun on the finite-element bridge (the reduction's share)\n");
  const Simulation reference(full);
  const std::vector<PeakSequence> exact = peaks_of(make_summary(reference, reference.run()));
  if (exact.size() != peaks.size()) throw std::logic_error("the finite-element rerun reports other peaks");
  Json out;
  out["reference"] = "finite-element bridge, the run's integrator settings";
  out["modes_up_to_hz"] = spec.modes_up_to;
  out["correction_points"] = spec.correction_points;
  for (std::size_t j = 0; j < peaks.size(); ++j) {
    const double effect = peaks[j].peaks.front() - exact[j].peaks.front();
    out[peaks[j].group][peaks[j].probe][peaks[j].key] = {
        {"estimate", effect}, {"relative", relative_or_null(effect, exact[j].peaks.front())},
        {"finite_element", exact[j].peaks.front()}};
  }
  out["wall_s"] = elapsed_s(started);
  return out;
}

}  // namespace

Json estimate_errors(const Simulation& simulation, const Json& base_summary, int runs, std::ostream* progress,
                     bool reduction_share_too) {
  const RefinementPlan plan = plan_refinement(simulation.scenario().solver, runs, 1.0 / simulation.scenario().output.rate);
  std::vector<PeakSequence> peaks = peaks_of(base_summary);
  const auto started = std::chrono::steady_clock::now();
  auto rerun = [&](const IntegratorOptions& options, const char* what) {
    if (progress)
      fmt::print(*progress, "error estimate: rerun {} ({})\n", what, settings_of(options).dump());
    return peaks_of(make_summary(simulation, simulation.run(options)));
  };
  for (std::size_t k = 1; k < plan.runs.size(); ++k) {
    const std::vector<PeakSequence> finer = rerun(plan.runs[k], plan.refinement == Refinement::step ? "at a finer step"
                                                                                                     : "at a tighter tolerance");
    for (std::size_t j = 0; j < peaks.size(); ++j) peaks[j].peaks.push_back(finer[j].peaks.front());
  }
  Json out;
  out["refinement"] = plan.refinement == Refinement::step ? "step" : "tolerance";
  out["runs"] = Json::array();
  for (const IntegratorOptions& o : plan.runs) out["runs"].push_back(settings_of(o));
  if (plan.refinement == Refinement::step) out["formal_order"] = plan.formal_order;
  for (const PeakSequence& p : peaks) {
    const PeakErrorEstimate e = plan.refinement == Refinement::step ? estimate_step_error(p.peaks, plan.formal_order)
                                                                    : estimate_tolerance_error(p.peaks);
    Json q = {{"estimate", e.estimate},
              {"relative", relative_or_null(e.estimate, e.extrapolated)},
              {"order", e.order ? Json(*e.order) : Json(nullptr)},
              {"order_source", e.order_source},
              {"extrapolated", e.extrapolated},
              {"peaks", p.peaks}};
    if (e.ratio) q["ratio"] = *e.ratio;
    out[p.group][p.probe][p.key] = std::move(q);
  }
  out["reruns_wall_s"] = elapsed_s(started);
  if (reduction_share_too && simulation.system().reduced())
    out["reduction"] = reduction_share(simulation, peaks, progress);
  if (plan.coupling_rerun) {
    const auto coupling_started = std::chrono::steady_clock::now();
    const std::vector<PeakSequence> tighter = rerun(*plan.coupling_rerun, "at coupling tolerance E/100");
    Json& c = out["coupling"];
    c["coupling_tolerance"] = {plan.runs.front().coupling_tolerance, plan.coupling_rerun->coupling_tolerance};
    for (std::size_t j = 0; j < peaks.size(); ++j) {
      const double effect = peaks[j].peaks.front() - tighter[j].peaks.front();
      c[peaks[j].group][peaks[j].probe][peaks[j].key] = {
          {"effect", effect}, {"relative", relative_or_null(effect, tighter[j].peaks.front())}};
    }
    c["wall_s"] = elapsed_s(coupling_started);
  }
  return out;
}

void print_error_estimate(std::ostream& out, const Json& summary) {
  if (!summary.contains("error_estimate")) return;
  const Json& e = summary["error_estimate"];
  const bool step = e["refinement"] == "step";
  std::vector<std::string> runs;
  for (const Json& r : e["runs"]) {
    if (step)
      runs.push_back(fmt::format("{:.6g} s", r.contains("dt_s") ? r["dt_s"].get<double>() : r["fixed_step_s"].get<double>()));
    else
      runs.push_back(fmt::format("rtol {:.3g}", r["rtol"].get<double>()));
  }
  fmt::print(out, "\nerror estimate ({}, runs at {}){}\n",
             step ? "Richardson extrapolation in the step" : "tolerance refinement", fmt::join(runs, ", "),
             step && e["runs"].size() == 2 ? fmt::format(": formal order {} assumed", e["formal_order"].get<int>()) : "");
  const bool coupling = e.contains("coupling"), reduction = e.contains("reduction");
  // With rtol/10 and rtol/100 the ratio of successive changes: 10 where the error ∝ rtol.
  const bool ratios = !step && e["runs"].size() == 3;
  fmt::print(out, "{:<24}{:<10}{:>14}{:>14}{:>10}{:>8}{}{}{}\n", "peak", "", "value", "est. error", "relative", "order",
             ratios ? fmt::format("{:>10}", "ratio q") : "", coupling ? fmt::format("{:>16}", "coupling E/100") : "",
             reduction ? fmt::format("{:>12}", "reduction") : "");
  for (const char* group : {"bridge", "vehicles"}) {
    if (!e.contains(group)) continue;
    for (const auto& [probe, keys] : e[group].items())
      for (const auto& [key, q] : keys.items()) {
        const double value = q["peaks"].front().get<double>();
        if (value == 0.0) continue;  // a motion this probe does not have
        const std::string order =
            q["order"].is_null() ? "-"
                                 : fmt::format("{:.2f}{}", q["order"].get<double>(), q["order_source"] == "formal" ? "*" : "");
        const std::string relative =
            q["relative"].is_null() ? "-" : fmt::format("{:+.2e}", q["relative"].get<double>());
        std::string ratio;
        if (ratios) ratio = q.contains("ratio") ? fmt::format("{:>10.3g}", q["ratio"].get<double>()) : fmt::format("{:>10}", "-");
        std::string effect;
        if (coupling)
          effect = fmt::format("{:>16.3e}", e["coupling"][group][probe][key]["effect"].get<double>());
        std::string share;
        if (reduction) {
          const Json& r = e["reduction"][group][probe][key]["relative"];
          share = r.is_null() ? fmt::format("{:>12}", "-") : fmt::format("{:>+12.2e}", r.get<double>());
        }
        fmt::print(out, "{:<24}{:<10}{:>14.6g}{:>14.3e}{:>10}{:>8}{}{}{}\n", probe, key, value, q["estimate"].get<double>(),
                   relative, order, ratio, effect, share);
      }
  }
  fmt::print(out, "(SI units as summary.json; * formal order assumed;{} {:.2f} s of reruns)\n",
             reduction ? " reduction: the reduced bridge's peak against the finite-element bridge's, relative;" : "",
             e["reruns_wall_s"].get<double>() + (coupling ? e["coupling"]["wall_s"].get<double>() : 0.0) +
                 (reduction ? e["reduction"]["wall_s"].get<double>() : 0.0));
}

}  // namespace monovbi
