#include "solvers/integrator.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "solvers/integrator_factories.hpp"
#include "solvers/integrator_traits.hpp"
#include "solvers/newmark_family.hpp"

namespace monovbi {

std::string SolverError::report() const {
  return fmt::format("solver failure at t = {:.9g} s{}{}: {}", time, component.empty() ? "" : " in " + component,
                     flag.empty() ? "" : " [" + flag + "]", what());
}

namespace {

/// Newmark's β–γ family: second order at γ = ½, first order otherwise (Hughes 1987, §9.1).
IntegratorTraits newmark_traits(const IntegratorOptions& o) {
  return {IntegratorFamily::fixed_step, o.gamma == 0.5 ? 2 : 1, Refinement::step, &IntegratorOptions::dt};
}

IntegratorTraits staggered_traits(const IntegratorOptions& o) {
  IntegratorTraits traits = newmark_traits(o);
  traits.iterates_coupling = true;
  return traits;
}

/// Chung–Hulbert's γ = ½ − αm + αf keeps it second order at every rho_inf.
IntegratorTraits generalized_alpha_traits(const IntegratorOptions&) {
  return {IntegratorFamily::fixed_step, 2, Refinement::step, &IntegratorOptions::dt};
}

IntegratorTraits ida_traits(const IntegratorOptions& o) {
  return {IntegratorFamily::adaptive, o.max_order, Refinement::tolerance, nullptr};
}

/// ARKODE adapts its step unless given a fixed one, which then is the knob.
IntegratorTraits arkode_traits(const IntegratorOptions& o) {
  const int order = arkode_table_order(o.table);
  if (o.fixed_step > 0.0) return {IntegratorFamily::fixed_step, order, Refinement::step, &IntegratorOptions::fixed_step};
  return {IntegratorFamily::adaptive, order, Refinement::tolerance, nullptr};
}

/// The integrators: each one's name, constructor and properties, listed here only.
struct IntegratorEntry {
  const char* name;
  std::unique_ptr<Integrator> (*make)(const IntegratorOptions&);
  IntegratorTraits (*traits)(const IntegratorOptions&);
};

constexpr IntegratorEntry kIntegrators[] = {
    {"newmark-staggered", make_staggered_newmark, staggered_traits},
    {"newmark", make_newmark, newmark_traits},
    {"generalized-alpha", make_generalized_alpha, generalized_alpha_traits},
    {"ida", make_ida, ida_traits},
    {"arkode", make_arkode, arkode_traits},
};

const IntegratorEntry& entry_of(const std::string& name) {
  for (const IntegratorEntry& e : kIntegrators)
    if (name == e.name) return e;
  throw std::invalid_argument("unknown integrator '" + name + "'");
}

}  // namespace

const std::vector<std::string>& integrator_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const IntegratorEntry& e : kIntegrators) all.emplace_back(e.name);
    return all;
  }();
  return names;
}

IntegratorTraits integrator_traits(const IntegratorOptions& options) { return entry_of(options.name).traits(options); }

double fixed_step_in_interval(double interval, double max_dt) {
  return interval / static_cast<double>(newmark::steps_in_interval(interval, max_dt));
}

SolverCounters Integrator::integrate_with_sensitivities(SecondOrderSystem&, std::vector<ParameterNeighbour>&,
                                                        const Vector&, const Vector&, const std::vector<double>&,
                                                        const SensitivityObserver&) {
  throw std::logic_error("this integrator has no forward sensitivities");
}

std::unique_ptr<Integrator> make_integrator(const IntegratorOptions& options) {
  return entry_of(options.name).make(options);
}

void accelerations_from_equations_of_motion(const SecondOrderSystem& system, double t,
                                            const Vector& u, const Vector& v, Vector& a) {
  const Vector zero = Vector::Zero(system.size());
  system.residual(t, u, v, zero, a);
  a = -a.cwiseQuotient(system.mass_diagonal());
}

bool modes_from_signs(SecondOrderSystem& system, double t, const Vector& u, const Vector& v,
                      ModeUpdate update, ModeScratch& scratch) {
  const std::size_t count = system.mode_count();
  if (count == 0) return false;
  scratch.values.resize(count);
  scratch.directions.resize(count);
  system.switching_functions(t, u, v, scratch.values);
  const int at_zero = update == ModeUpdate::all ? 1 : 0;
  std::transform(scratch.values.begin(), scratch.values.end(), scratch.directions.begin(),
                 [at_zero](double g) { return g > 0.0 ? 1 : g < 0.0 ? -1 : at_zero; });
  return system.set_modes(scratch.directions);
}

bool modes_from_signs(SecondOrderSystem& system, double t, const Vector& u, const Vector& v,
                      ModeUpdate update) {
  ModeScratch scratch;
  return modes_from_signs(system, t, u, v, update, scratch);
}

}  // namespace monovbi
