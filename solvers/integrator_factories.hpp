#pragma once
// Constructors behind make_integrator(); one per integrator family.

#include <memory>
#include <string>

#include "solvers/integrator.hpp"

namespace monovbi {

/// Monolithic Newmark-β (αm = αf = 0, β and γ from options) or Chung–Hulbert
/// generalized-α (from options.rho_inf): one scheme, two parameter sets.
std::unique_ptr<Integrator> make_newmark(const IntegratorOptions& options);
std::unique_ptr<Integrator> make_generalized_alpha(const IntegratorOptions& options);

/// The source paper's scheme: each subsystem advanced by Newmark-β, predictor–corrector
/// iteration on the interaction forces and displacements within each step.
std::unique_ptr<Integrator> make_staggered_newmark(const IntegratorOptions& options);

/// SUNDIALS IDA (variable-order BDF) and ARKODE ARKStep (DIRK/ESDIRK), both with KLU.
std::unique_ptr<Integrator> make_ida(const IntegratorOptions& options);
std::unique_ptr<Integrator> make_arkode(const IntegratorOptions& options);

/// The order of accuracy SUNDIALS gives the DIRK table of this name (its q), or the
/// trapezoid's 2; throws std::invalid_argument for an unknown table.
int arkode_table_order(const std::string& table);

}  // namespace monovbi
