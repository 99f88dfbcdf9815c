#pragma once
// Forward sensitivities across the seam: the model at a parameter's neighbouring value.
//
// A run's sensitivity to a parameter p is s = ∂(u, v)/∂ε with p = p₀(1 + ε), the change per
// relative change of p, so that s has the units and the size of the state and an integrator's
// error weights apply to it as they stand. It obeys the run's equations linearised about it,
//
//     M ∂a/∂ε + ∂r/∂u·s_u + ∂r/∂v·s_v + ∂r/∂ε = 0,
//
// whose every term a directional difference of the residual gives at once:
//
//     [r_{ε=h}(t, u + h·s_u, v + h·s_v, a + h·s_a) − r(t, u, v, a)] / h.
//
// The model at ε = h is built from its description like the model itself, so that whatever a
// parameter changes — a matrix, a static state, a fitted damping, a reduced basis — enters the
// sensitivity as it enters a rerun; an integrator needs no physics to form it.

#include <vector>

#include "core/second_order_system.hpp"

namespace monovbi {

/// The same model built with one parameter changed by the relative step `step`: the same
/// unknowns in the same order, which may differ in any coefficient.
struct ParameterNeighbour {
  SecondOrderSystem* system = nullptr;  ///< its modes are kept equal to the model's by the integrator
  double step = 1e-6;                   ///< h, the relative change of the parameter (dimensionless)
  Vector du0, dv0;                      ///< ∂u₀/∂ε and ∂v₀/∂ε: the initial state's sensitivity
};

}  // namespace monovbi
