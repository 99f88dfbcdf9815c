#include "solvers/integrator.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "solvers/integrator_factories.hpp"
#include "solvers/newmark_family.hpp"

namespace monovbi {

std::string SolverError::report() const {
  return fmt::format("solver failure at t = {:.9g} s{}{}: {}", time, component.empty() ? "" : " in " + component,
                     flag.empty() ? "" : " [" + flag + "]", what());
}

const std::vector<std::string>& integrator_names() {
  static const std::vector<std::string> names{"newmark-staggered", "newmark", "generalized-alpha",
                                              "ida", "arkode"};
  return names;
}

double fixed_step_in_interval(double interval, double max_dt) {
  return interval / static_cast<double>(newmark::steps_in_interval(interval, max_dt));
}

std::unique_ptr<Integrator> make_integrator(const IntegratorOptions& options) {
  const std::string& name = options.name;
  if (name == "newmark-staggered") return make_staggered_newmark(options);
  if (name == "newmark") return make_newmark(options);
  if (name == "generalized-alpha") return make_generalized_alpha(options);
  if (name == "ida") return make_ida(options);
  if (name == "arkode") return make_arkode(options);
  throw std::invalid_argument("unknown integrator '" + name + "'");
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
