#pragma once
// The computations behind `monovbi modes` and `monovbi irregularity`, apart from the files
// and tables those commands write: shared by the command and the Python module.

#include <string>
#include <vector>

#include "analysis/welch.hpp"
#include "app/scenario/scenario.hpp"
#include "model/track/irregularity.hpp"
#include "model/bridge/modal_analysis.hpp"
#include "model/vehicle/vehicle_modes.hpp"

namespace monovbi {

/// Modes over named unknowns: the rows of each mode's shape.
template <class ModeType>
struct NamedModes {
  std::vector<std::string> unknown_names;
  std::vector<ModeType> modes;
};

/// The bridge's `count` lowest modes, undamped (no Rayleigh fit, which on a long viaduct
/// needs hundreds of modes). Throws ModeLimitError when the request is beyond the search.
NamedModes<Mode> bridge_modes(const Scenario& scenario, int count);

/// The vehicle's own modes on a rigid track, all of them, ascending. Throws ScenarioError
/// for a moving force (it has none).
NamedModes<VehicleMode> vehicle_modes_on_rigid_track(const Scenario& scenario);

/// The scenario's irregularity sampled along the track with its Welch PSD beside the target.
struct IrregularitySample {
  double length = 0.0;   ///< m: the bridge, or 40 λ_max when longer (within one period of the cosine sum)
  double spacing = 0.0;  ///< m
  std::vector<double> x, vertical, lateral;  ///< m
  PsdEstimate vertical_psd, lateral_psd;
  /// The target PSD at each of vertical_psd.omega within the band (0 outside it, and for a
  /// measured profile, which has no target).
  std::vector<double> vertical_target, lateral_target;
  double rms_vertical = 0.0, rms_lateral = 0.0;                ///< m, of the sample
  double target_rms_vertical = 0.0, target_rms_lateral = 0.0;  ///< m, in the band (0 when measured)
};

/// Samples at `spacing` m (0: λ_min/8). Throws ScenarioError for a smooth track.
IrregularitySample sample_irregularity(const Scenario& scenario, double spacing);

}  // namespace monovbi
