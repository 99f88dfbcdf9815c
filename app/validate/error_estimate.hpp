#pragma once
// `monovbi run --error-estimate`: the run's peaks rerun on the same built model with a finer
// step (Richardson extrapolation in Δt) or a tighter tolerance (ida, arkode), and the
// base peaks' errors estimated from the sequence, and on a reduced bridge the reduction's
// share apart (docs/output.md, "Error estimate").

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/run/simulation.hpp"
#include "solvers/integrator_traits.hpp"

namespace monovbi {

/// The runs of an error estimate: the base settings first, then each refinement (Δt/2, Δt/4
/// or rtol/10, rtol/100), and for the staggered scheme a rerun at coupling tolerance E/100.
struct RefinementPlan {
  Refinement refinement = Refinement::step;
  std::vector<IntegratorOptions> runs;               ///< runs[0]: the base run's settings
  std::optional<IntegratorOptions> coupling_rerun;   ///< integrators that iterate the coupling only
  int formal_order = 2;  ///< the integrator's order in Δt (integrator_traits; used by step refinement)
};

/// The plan for `runs` = 2 or 3 runs in all. Fixed steps are the ones the integrator really
/// takes (Δt shortened to divide the output interval), so that each rerun halves them exactly.
RefinementPlan plan_refinement(const IntegratorOptions& base, int runs, double output_interval_s);

/// One peak of summary.json along the refinement sequence.
struct PeakSequence {
  std::string group, probe, key;  ///< e.g. "bridge", "span1.mid", "uz_max"
  std::vector<double> peaks;      ///< one per run, base first
};

/// The estimate of the base run's peak error from its sequence.
struct PeakErrorEstimate {
  double estimate = 0.0;         ///< base peak − extrapolated peak, in the peak's unit
  double extrapolated = 0.0;     ///< the limit Δt → 0 (or rtol → 0) the sequence points to
  std::optional<double> order;   ///< in Δt, or the exponent k of error ∝ rtol^k; unset: not observable
  std::string order_source;      ///< "observed", "formal" (assumed) or "" (the peaks did not change)
  std::optional<double> ratio;   ///< tolerance refinement with 3 runs: (P0 − P1)/(P1 − P2), 10 when proportional
};

/// Richardson in Δt (halved per run): with 3 runs the observed order p = log2(d1/d2) where it
/// lies in [0.5, 8], otherwise (and with 2 runs) the formal order.
PeakErrorEstimate estimate_step_error(const std::vector<double>& peaks, int formal_order);

/// Tolerance refinement (÷10 per run): error ∝ rtol assumed with 2 runs; with 3 the observed
/// ratio q = d1/d2 extrapolates where q > 1, otherwise the finest run stands for the limit.
PeakErrorEstimate estimate_tolerance_error(const std::vector<double>& peaks);

/// The peaks of a run's summary.json (bridge and vehicles), in its order.
std::vector<PeakSequence> peaks_of(const nlohmann::ordered_json& summary);

/// Runs the plan's reruns on `simulation` (the model is not rebuilt) and returns the
/// summary.json section "error_estimate"; on a reduced bridge it adds "reduction", the
/// peaks' differences from a rerun on the finite-element bridge (built for it), unless
/// `reduction_share` is false.
/// `progress` receives one line per rerun (may be null).
nlohmann::ordered_json estimate_errors(const Simulation& simulation, const nlohmann::ordered_json& base_summary,
                                       int runs, std::ostream* progress, bool reduction_share = true);

/// The table printed beside the peaks: each peak with its estimated error and order.
void print_error_estimate(std::ostream& out, const nlohmann::ordered_json& summary);

}  // namespace monovbi
