#pragma once
// The model a scenario describes: its vehicle, its run's default end and its track
// irregularity, built from the scenario's specs. Shared by the scenario's own checks and the run.

#include <memory>
#include <vector>

#include "app/scenario/scenario.hpp"
#include "model/track/irregularity.hpp"
#include "model/vehicle/monorail.hpp"
#include "model/vehicle/vehicle.hpp"

namespace monovbi {

VehicleModel make_vehicle(const VehicleSpec& spec, const BridgeSpec& bridge);
/// s, a run's default end: when the tail of a train `train_length` long leaves a bridge
/// `bridge_length` long (its head then at bridge_length + train_length); +inf if it never does.
double default_duration(const MotionLaw& motion, double train_length, double bridge_length);
/// The monorail train's cars: the preset (head, middle…, head) with [vehicle.parameters].
std::vector<MonorailCarParameters> monorail_cars(const VehicleSpec& spec);

/// m: how far beyond the first and the last contact's stations the irregularity is sampled,
/// at each end (the run's sampling and the scenario's size check read the same margin).
inline constexpr double kIrregularityMargin = 10.0;

/// The target spectrum of the scenario's vertical or lateral profile (none when smooth).
Spectrum profile_spectrum(const Scenario& scenario, ProfileKind kind);

/// The scenario's irregularity sampled (or read) over stations [x_start, x_end]; null for a
/// smooth track. Bad input throws ScenarioError naming the key.
std::shared_ptr<const TrackIrregularity> make_irregularity(const Scenario& scenario, double x_start, double x_end);

}  // namespace monovbi
