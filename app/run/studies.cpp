#include "app/run/studies.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "app/run/simulation.hpp"

namespace monovbi {

NamedModes<Mode> bridge_modes(const Scenario& scenario, int count) {
  BridgeSpec undamped = scenario.bridge;
  undamped.damping_ratio = 0.0;
  const Bridge bridge(undamped);
  NamedModes<Mode> result;
  result.modes = modal_analysis(bridge, count);
  result.unknown_names.reserve(static_cast<std::size_t>(bridge.unknowns()));
  for (Index i = 0; i < bridge.unknowns(); ++i) result.unknown_names.push_back(bridge.unknown_name(i));
  return result;
}

NamedModes<VehicleMode> vehicle_modes_on_rigid_track(const Scenario& scenario) {
  const VehicleModel vehicle = make_vehicle(scenario.vehicle, scenario.bridge);
  if (vehicle.unknowns() == 0)
    throw ScenarioError(fmt::format("{}: vehicle.type: a moving force has no modes", scenario.file.string()));
  return {vehicle.unknown_names, vehicle_modes(vehicle)};
}

IrregularitySample sample_irregularity(const Scenario& scenario, double spacing) {
  const IrregularitySpec& spec = scenario.irregularity;
  if (spec.smooth())
    throw ScenarioError(fmt::format("{}: irregularity: the track is smooth (no [irregularity] profiles)",
                                    scenario.file.string()));
  IrregularitySample sample;
  // Stations: the bridge, or 40 λ_max of sample (within one period of the cosine sum) so
  // that Welch averages several segments of 8 λ_max.
  double bridge_length = 0.0;
  for (double L : scenario.bridge.spans) bridge_length += L;
  SamplingSpec band;
  band.wavelength_min = spec.wavelength_min, band.wavelength_max = spec.wavelength_max, band.components = spec.components;
  sample.length = std::max(bridge_length, std::min(40 * spec.wavelength_max, 0.99 * band.period()));
  const auto irregularity = make_irregularity(scenario, 0.0, sample.length);
  const double dx = sample.spacing = spacing > 0 ? spacing : spec.wavelength_min / 8;
  const auto samples = static_cast<std::size_t>(std::floor(sample.length / dx)) + 1;
  sample.x.resize(samples), sample.vertical.resize(samples), sample.lateral.resize(samples);
  for (std::size_t i = 0; i < samples; ++i) {
    sample.x[i] = static_cast<double>(i) * dx;
    sample.vertical[i] = irregularity->vertical(sample.x[i]).value;
    sample.lateral[i] = irregularity->lateral(sample.x[i]).value;
  }
  // Welch segments of 8 λ_max (at least) resolve the long-wavelength end of the band.
  std::size_t segment = 8;
  while (static_cast<double>(segment) * dx < 8 * spec.wavelength_max && segment * 2 <= samples) segment *= 2;
  sample.vertical_psd = welch_psd(sample.vertical, dx, segment);
  sample.lateral_psd = welch_psd(sample.lateral, dx, segment);
  const Spectrum vt = spec.measured ? Spectrum::none() : profile_spectrum(scenario, ProfileKind::vertical);
  const Spectrum lt = spec.measured ? Spectrum::none() : profile_spectrum(scenario, ProfileKind::lateral);
  for (const double omega : sample.vertical_psd.omega) {
    const bool in_band = omega >= 2 * std::numbers::pi / spec.wavelength_max &&
                         omega <= 2 * std::numbers::pi / spec.wavelength_min;
    sample.vertical_target.push_back(in_band ? vt.density(omega) : 0.0);
    sample.lateral_target.push_back(in_band ? lt.density(omega) : 0.0);
  }
  double rms_v = 0.0, rms_l = 0.0;
  for (std::size_t i = 0; i < samples; ++i)
    rms_v += sample.vertical[i] * sample.vertical[i], rms_l += sample.lateral[i] * sample.lateral[i];
  sample.rms_vertical = std::sqrt(rms_v / static_cast<double>(samples));
  sample.rms_lateral = std::sqrt(rms_l / static_cast<double>(samples));
  if (!spec.measured) {
    sample.target_rms_vertical = vt.rms(spec.wavelength_min, spec.wavelength_max);
    sample.target_rms_lateral = lt.rms(spec.wavelength_min, spec.wavelength_max);
  }
  return sample;
}

}  // namespace monovbi
