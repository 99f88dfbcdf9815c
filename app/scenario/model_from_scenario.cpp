#include "app/scenario/model_from_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "app/scenario/input_keys.hpp"

namespace monovbi {

std::vector<MonorailCarParameters> monorail_cars(const VehicleSpec& spec) {
  std::vector<MonorailCarParameters> cars;
  for (int k = 0; k < spec.cars; ++k) {
    const bool head = k == 0 || k == spec.cars - 1;
    MonorailCarParameters car = chongqing_jiaoxin_car(head, spec.passenger_density, spec.passenger_mass);
    for (const auto& [name, value] : spec.parameters) *monorail_parameter(car, name) = value;
    cars.push_back(car);
  }
  return cars;
}

VehicleModel make_vehicle(const VehicleSpec& spec, const BridgeSpec& bridge) {
  VehicleModel vehicle = [&] {
    switch (spec.type) {
      case VehicleType::monorail: {
        VehicleModel train = make_monorail_train(monorail_cars(spec), spec.speed, bridge.outline.depth / 2, spec.coupling);
        for (ContactPoint& contact : train.contacts) contact.unilateral = spec.unilateral_tyres;
        train.coriolis = spec.coriolis;
        return train;
      }
      case VehicleType::moving_force: return make_moving_force(spec.force, spec.speed);
      case VehicleType::sprung_mass: return make_sprung_mass(spec.mass, spec.stiffness, spec.damping, spec.speed);
    }
    throw std::logic_error("unknown vehicle type");
  }();
  vehicle.motion = spec.motion;
  return vehicle;
}

double default_duration(const MotionLaw& motion, double train_length, double bridge_length) {
  return motion.time_at(bridge_length + train_length).value_or(INFINITY);
}

namespace {

ScenarioError irregularity_error(const Scenario& scenario, const std::string& key, const std::string& why) {
  return ScenarioError(fmt::format("{}: {}: {}", scenario.file.string(), key, why));
}

}  // namespace

Spectrum profile_spectrum(const Scenario& scenario, ProfileKind kind) {
  const IrregularitySpec& spec = scenario.irregularity;
  const bool vertical = kind == ProfileKind::vertical;
  const std::string& name = vertical ? spec.vertical : spec.lateral;
  const auto& table = vertical ? spec.vertical_table : spec.lateral_table;
  const auto& rational = vertical ? spec.vertical_rational : spec.lateral_rational;
  try {
    if (name == "table") {
      check_file_size(*table, "PSD table");
      check_csv_header_typos(*table, {"omega_rad_per_m", "psd_m2_per_rad_per_m"});
      return Spectrum(TabulatedSpectrum::read_csv(*table), "table " + table->string());
    }
    if (name == "rational")
      return Spectrum(RationalSpectrum::make((*rational)[0], (*rational)[1], (*rational)[2]),
                      fmt::format("α/(Ω^n + β^n), α = {}, β = {}, n = {}", (*rational)[0], (*rational)[1], (*rational)[2]));
    return spectrum_by_name(name, kind);
  } catch (const std::exception& e) {
    throw irregularity_error(scenario, vertical ? "irregularity.vertical" : "irregularity.lateral", e.what());
  }
}

std::shared_ptr<const TrackIrregularity> make_irregularity(const Scenario& scenario, double x_start, double x_end) {
  const IrregularitySpec& spec = scenario.irregularity;
  if (spec.smooth()) return nullptr;
  auto fail = [&](const std::string& key, const std::string& why) { return irregularity_error(scenario, key, why); };
  if (spec.measured) {
    MeasuredProfiles profiles;
    try {
      check_file_size(*spec.measured, "measured profile");
      check_csv_header_typos(*spec.measured, {"x", "vertical", "lateral"});
      profiles = read_measured_profiles(*spec.measured);
    } catch (const std::exception& e) {
      throw fail("irregularity.measured", e.what());
    }
    const double lo = std::max(profiles.vertical->x_min(), profiles.lateral->x_min());
    const double hi = std::min(profiles.vertical->x_max(), profiles.lateral->x_max());
    if (lo > x_start || hi < x_end)
      throw fail("irregularity.measured", fmt::format("the profile covers x = {} … {} m; the tyres travel over {:.3f} … "
                                                      "{:.3f} m (stations from the bridge start)", lo, hi, x_start, x_end));
    return std::make_shared<const TrackIrregularity>(TrackIrregularity::measured(profiles));
  }
  SamplingSpec sampling;
  sampling.wavelength_min = spec.wavelength_min;
  sampling.wavelength_max = spec.wavelength_max;
  sampling.components = spec.components;
  sampling.x_start = x_start;
  sampling.x_end = x_end;
  const Spectrum vertical = profile_spectrum(scenario, ProfileKind::vertical);
  const Spectrum lateral = profile_spectrum(scenario, ProfileKind::lateral);
  std::optional<Spectrum> stabilising;
  if (spec.stabilising) stabilising = spectrum_by_name(*spec.stabilising, ProfileKind::lateral);
  try {
    sampling.validate();
    return std::make_shared<const TrackIrregularity>(
        TrackIrregularity::sample(vertical, lateral, spec.seed, sampling, stabilising));
  } catch (const std::invalid_argument& e) {
    throw fail("irregularity", e.what());
  }
}

}  // namespace monovbi
