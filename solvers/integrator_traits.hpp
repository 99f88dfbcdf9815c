#pragma once
// What the rest of the code may know of an integrator without naming it: whether it takes
// fixed steps or adapts them, its order of accuracy, and what refines its solution. Written
// once per integrator, next to its constructor (integrator.cpp).

#include "solvers/integrator.hpp"

namespace monovbi {

enum class IntegratorFamily { fixed_step, adaptive };

/// What refines a solution: the fixed step Δt (halved), or the tolerances rtol, atol and
/// atol_velocity together (tightened).
enum class Refinement { step, tolerance };

struct IntegratorTraits {
  IntegratorFamily family = IntegratorFamily::fixed_step;
  /// Of accuracy in Δt: Newmark's 2 at γ = ½ and 1 otherwise, the Butcher table's as SUNDIALS
  /// defines it, IDA's highest BDF order (it varies the order up to it).
  int order = 0;
  Refinement knob = Refinement::step;
  /// The option holding Δt (dt, or arkode's fixed_step); null where the knob is the tolerance.
  double IntegratorOptions::*step = nullptr;
  /// The subsystems' coupling iterated to options.coupling_tolerance in each step: a second
  /// error source beside Δt.
  bool iterates_coupling = false;
};

/// The properties of the integrator options.name with these options; throws
/// std::invalid_argument for an unknown name or ARKODE table, std::logic_error where a table
/// states no order.
[[nodiscard]] IntegratorTraits integrator_traits(const IntegratorOptions& options);

}  // namespace monovbi
