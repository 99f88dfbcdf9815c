#include "app/run/simulation.hpp"
#include "app/scenario/input_keys.hpp"
#include "app/scenario/si_units.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

#include <Eigen/SparseLU>
#include <fmt/format.h>

#include "model/vehicle/monorail.hpp"

namespace monovbi {

std::size_t History::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw std::out_of_range("no history column '" + name + "'");
  return static_cast<std::size_t>(it - columns.begin());
}

double History::max_abs(const std::string& name) const {
  const std::size_t j = column(name);
  double largest = 0.0;
  for (const auto& row : rows) largest = std::max(largest, std::abs(row[j]));
  return largest;
}

namespace {

double total_length(const BridgeSpec& spec) {
  double length = 0.0;
  for (double L : spec.spans) length += L;
  return length;
}

/// Spans 1 … this count are reached: every span, or (SpanWindow "reached") those up to the
/// last one the train's head reaches by the end of the run or an output point is on.
int reached_spans(const Scenario& scenario, const MotionLaw& motion, double duration) {
  const auto& spans = scenario.bridge.spans;
  if (scenario.spans_modelled.all) return static_cast<int>(spans.size());
  const double head = motion.station(duration);  // m, the head's station at the end (from the bridge start)
  int reached = 0;
  for (double start = 0.0; reached < static_cast<int>(spans.size()) && start <= head; ++reached) start += spans[reached];
  for (const ObservationPoint& point : scenario.output.points) reached = std::max(reached, point.span);
  for (const SectionObservation& section : scenario.output.sections) reached = std::max(reached, section.span);
  for (const SupportObservationPoint& point : scenario.output.support_points)
    reached = std::max(reached, point.pier + 1);  // the pier under the end of span `pier`
  return reached;
}

/// The scenario's bridge cut `beyond_reach` spans after the last reached one. Spans further
/// on are left out, as if at rest: the train's excitation reaches them only through the
/// piers, and what it loses at the cut's rigid end comes back to the reached spans only
/// after crossing the spans kept beyond them twice (docs/scenario.md measures it).
BridgeSpec modelled_bridge(const Scenario& scenario, int reached) {
  BridgeSpec spec = scenario.bridge;
  if (scenario.spans_modelled.all) return spec;
  const auto kept = static_cast<std::size_t>(reached + scenario.spans_modelled.beyond_reach);
  spec.spans.resize(std::min(spec.spans.size(), kept));
  return spec;
}

}  // namespace

SectionPoint sensor_reading(const Bridge& bridge, double s, SensorDirection direction) {
  switch (direction) {
    case SensorDirection::vertical: return bridge.axis_point(s, AxisDirection::vertical);
    case SensorDirection::lateral: return bridge.axis_point(s, AxisDirection::lateral);
    case SensorDirection::section_lateral: return {0.0, 0.0, 1.0, 0.0};
    case SensorDirection::section_normal: return {0.0, 0.0, 0.0, 1.0};
    case SensorDirection::tangent: return {0.0, 0.0, 0.0, 0.0, 1.0};
  }
  throw std::logic_error("unknown sensor direction");
}

Simulation::Simulation(const Scenario& scenario, const Simulation* reference) : scenario_(scenario) {
  VehicleModel vehicle = make_vehicle(scenario.vehicle, scenario.bridge);
  if (!scenario.output.car_points.empty()) {
    const std::vector<MonorailCarParameters> cars = monorail_cars(scenario.vehicle);
    for (const CarObservationPoint& point : scenario.output.car_points) {
      const auto k = static_cast<std::size_t>(point.car - 1);
      vehicle.bodies.at(k).points.push_back(
          monorail_body_point(cars.at(k), point.car - 1, point.name, point.x, point.y, point.z));
    }
  }
  const double full_length = total_length(scenario.bridge);
  const double length = vehicle.length();
  // The run's end (duration()) and the stations the contacts travel over, from the train's
  // tail at t = 0 to the head at the end, are those of the whole bridge, whatever spans the
  // model holds: a shorter model changes nothing else (the irregularity profile included).
  const MotionLaw& motion = vehicle.motion;
  const double end = scenario.output.duration.value_or(default_duration(motion, length, full_length));
  const int reached = reached_spans(scenario, motion, end);
  bridge_ = std::make_shared<const Bridge>(modelled_bridge(scenario, reached));
  // A cut bridge's buffer spans carry the cut's error, so they get no columns; a bridge
  // modelled whole reports every span, reached or not.
  const bool whole = bridge_->span_count() == static_cast<int>(scenario.bridge.spans.size());
  reported_spans_ = whole ? bridge_->span_count() : reached;
  if (scenario.reduction) {
    try {
      reduced_ = reference && reference->reduced_
                     ? std::make_shared<const ReducedBridge>(bridge_, *scenario.reduction, *reference->reduced_)
                     : std::make_shared<const ReducedBridge>(bridge_, *scenario.reduction);
    } catch (const ReductionError& e) {
      throw ScenarioError(fmt::format("{}: bridge.modes_up_to = {:g}: {}", scenario.file.string(),
                                      scenario.reduction->modes_up_to, e.what()));
    }
  }
  const double margin = kIrregularityMargin;
  const double travelled = std::max(default_duration(motion, length, full_length), end);
  const double last_station = std::isfinite(travelled) ? motion.station(travelled) : motion.station(end);
  irregularity_ = make_irregularity(scenario, motion.start_station() - length - margin, last_station + margin);
  if (const IrregularitySpec& spec = scenario.irregularity;
      irregularity_ && (spec.vertical_scale != 1.0 || spec.lateral_scale != 1.0))
    irregularity_ =
        std::make_shared<const TrackIrregularity>(irregularity_->scaled(spec.vertical_scale, spec.lateral_scale));
  if (const auto& joints = scenario.irregularity.joints) {
    JointSpec spec{{0.0}, joints->vertical_step, joints->lateral_step, joints->kink, joints->length};
    for (double L : scenario.bridge.spans) spec.span_starts.push_back(spec.span_starts.back() + L);
    irregularity_ = std::make_shared<const TrackIrregularity>(
        (irregularity_ ? *irregularity_ : TrackIrregularity{}).with_joints(spec));
  }
  // A train that stands during the run: where its carcass springs' patches stick.
  const bool has_carcass = std::any_of(vehicle.rolling_tyres.begin(), vehicle.rolling_tyres.end(),
                                       [](const RollingTyre& tyre) { return tyre.carcass_stiffness != 0.0; });
  const std::vector<StandingInterval> standing = has_carcass ? standing_intervals(motion, end)
                                                              : std::vector<StandingInterval>{};
  VehicleModel rolling_only = standing.empty() ? VehicleModel{} : vehicle;
  auto system = std::make_unique<CoupledSystem>(bridge_, std::move(vehicle), scenario.rigid_bridge, irregularity_,
                                                reduced_);
  if (!standing.empty()) {
    for (RollingTyre& tyre : rolling_only.rolling_tyres) tyre.carcass_stiffness = 0.0;
    system->set_standing_references(standing_references(
        CoupledSystem(bridge_, std::move(rolling_only), scenario.rigid_bridge, irregularity_, reduced_), standing));
  }
  system_ = std::move(system);
  // Mode acceleration where the bridge is reduced and loaded (on a rigid track it carries nothing).
  const bool accelerate = reduced_ && !scenario.rigid_bridge &&
                          scenario.output.recovery == ForceRecoveryMethod::mode_acceleration;
  recovery_ = std::make_shared<const ForceRecovery>(
      *bridge_, reduced_.get(), accelerate ? ForceRecoveryMethod::mode_acceleration : ForceRecoveryMethod::mode_displacement);
  add_probes();
  recovered_probes_ = std::any_of(probes_.begin(), probes_.end(),
                                  [](const Probe& probe) { return probe.source == Probe::Source::recovered; });
  add_force_sums();
  add_travel_probes();
  add_suspension_columns();
  if (scenario.output.bridge_forces || !scenario.output.sections.empty())
    bridge_forces_ = std::make_unique<const BridgeForces>(*bridge_, recovery_, reported_spans_,
                                                          scenario.output.bridge_forces, scenario.output.sections);
}

double Simulation::Probe::read(const Vector& u, const Vector& v, const Vector& a) const {
  const Vector& x = quantity == Quantity::velocity ? v : quantity == Quantity::acceleration ? a : u;
  switch (source) {
    case Source::bridge_axis: return axis.apply(x);
    case Source::unknown: return x[unknown];
    case Source::combination:
    case Source::recovered: {
      double sum = 0.0;
      for (auto [i, w] : weights) sum += w * x[i];
      return sum;
    }
    case Source::none: return 0.0;
  }
  return 0.0;
}

double Simulation::Probe::read(const Vector& u, const Vector& v, const Vector& a, const RecoveredBridge* bridge) const {
  if (source == Source::recovered && bridge) return axis.apply(bridge->displacement);
  return read(u, v, a);
}

Simulation::Probe Simulation::axis_probe(std::string column, Probe::Quantity quantity, const AxisInterpolation& row) const {
  if (!reduced_) return {std::move(column), quantity, Probe::Source::bridge_axis, row};
  // The coordinates' field B q read by the same row: a combination of the coordinates; a
  // displacement from the mode-acceleration state instead, where it is recovered.
  const bool recovered = quantity == Probe::Quantity::displacement && recovery_ && recovery_->corrects_displacements();
  Probe probe{std::move(column), quantity, recovered ? Probe::Source::recovered : Probe::Source::combination, row};
  const SurfaceRow projected = reduced_->project(row);
  for (std::size_t j = 0; j < projected.size(); ++j) probe.weights.push_back({projected.unknown[j], projected.value[j]});
  return probe;
}

std::vector<std::pair<Index, double>> Simulation::bridge_reading(const AxisInterpolation& row) const {
  std::vector<std::pair<Index, double>> weights;
  if (!reduced_) {
    for (int k = 0; k < row.count; ++k) weights.push_back({row.unknown[k], row.value[k]});
    return weights;
  }
  const SurfaceRow projected = reduced_->project(row);
  for (std::size_t j = 0; j < projected.size(); ++j) weights.push_back({projected.unknown[j], projected.value[j]});
  return weights;
}

void Simulation::add_probes() {
  using Quantity = Probe::Quantity;
  using Source = Probe::Source;
  for (int i = 0; i < reported_spans_; ++i) {
    const double mid = 0.5 * (bridge_->span_start(i) + bridge_->span_start(i + 1));
    const AxisInterpolation vertical = bridge_->interpolate(mid, AxisDirection::vertical);
    const AxisInterpolation lateral = bridge_->interpolate(mid, AxisDirection::lateral);
    const std::string span = fmt::format("span{}.mid", i + 1);
    probes_.push_back(axis_probe(span + ".uz", Quantity::displacement, vertical));
    probes_.push_back(axis_probe(span + ".uy", Quantity::displacement, lateral));
    probes_.push_back(axis_probe(span + ".az", Quantity::acceleration, vertical));
    probes_.push_back(axis_probe(span + ".ay", Quantity::acceleration, lateral));
  }
  for (const ObservationPoint& point : scenario_.output.points) {
    const double s = bridge_->span_start(point.span - 1) +
                     point.at * (bridge_->span_start(point.span) - bridge_->span_start(point.span - 1));
    // The section point's motion u + θ × r: the lever arm r = (0, y, z) is in every reading.
    const auto at_point = [&](SectionPoint reading) {
      reading.offset_y = point.y, reading.offset_z = point.z;
      return bridge_->interpolate(s, reading);
    };
    const AxisInterpolation vertical = at_point(bridge_->axis_point(s, AxisDirection::vertical));
    const AxisInterpolation lateral = at_point(bridge_->axis_point(s, AxisDirection::lateral));
    probes_.push_back(axis_probe(point.name + ".uz", Quantity::displacement, vertical));
    probes_.push_back(axis_probe(point.name + ".uy", Quantity::displacement, lateral));
    probes_.push_back(axis_probe(point.name + ".az", Quantity::acceleration, vertical));
    probes_.push_back(axis_probe(point.name + ".ay", Quantity::acceleration, lateral));
    if (!point.direction) continue;
    const AxisInterpolation along = at_point(sensor_reading(*bridge_, s, *point.direction));
    probes_.push_back(axis_probe(point.name + ".u", Quantity::displacement, along));
    probes_.push_back(axis_probe(point.name + ".v", Quantity::velocity, along));
    probes_.push_back(axis_probe(point.name + ".a", Quantity::acceleration, along));
  }
  for (const SupportObservationPoint& point : scenario_.output.support_points) {
    const Eigen::Vector3d offset(point.x, point.y, point.z);
    const auto along = [&](const Eigen::Vector3d& direction) {
      return bridge_->support_reading(point.pier, point.location, offset, direction);
    };
    // The pier's level frame: x along the track, y level toward +y, z up.
    const AxisInterpolation vertical = along(Eigen::Vector3d::UnitZ()), lateral = along(Eigen::Vector3d::UnitY());
    probes_.push_back(axis_probe(point.name + ".uz", Quantity::displacement, vertical));
    probes_.push_back(axis_probe(point.name + ".uy", Quantity::displacement, lateral));
    probes_.push_back(axis_probe(point.name + ".az", Quantity::acceleration, vertical));
    probes_.push_back(axis_probe(point.name + ".ay", Quantity::acceleration, lateral));
    if (!point.direction) continue;
    const AxisInterpolation reading = *point.direction == SensorDirection::tangent ? along(Eigen::Vector3d::UnitX())
                                      : *point.direction == SensorDirection::lateral ? lateral
                                                                                    : vertical;
    probes_.push_back(axis_probe(point.name + ".u", Quantity::displacement, reading));
    probes_.push_back(axis_probe(point.name + ".v", Quantity::velocity, reading));
    probes_.push_back(axis_probe(point.name + ".a", Quantity::acceleration, reading));
  }
  const Index v0 = system_->vehicle_begin();
  for (const VehicleBody& body : system_->vehicle().bodies) {
    for (auto [suffix, unknown] : {std::pair{".az", body.vertical}, std::pair{".ay", body.lateral}}) {
      const Source source = unknown < 0 ? Source::none : Source::unknown;
      probes_.push_back({body.name + suffix, Quantity::acceleration, source, {}, unknown < 0 ? -1 : v0 + unknown});
    }
    // Displacements relative to the track frame at the body's station (its equilibrium on a
    // rigid, smooth track): the paper's VVD and LVD, and the roll.
    for (auto [suffix, unknown, quantity] :
         {std::tuple{".uz", body.vertical, Quantity::displacement}, std::tuple{".uy", body.lateral, Quantity::displacement},
          std::tuple{".roll", body.roll, Quantity::rotation}}) {
      const Source source = unknown < 0 ? Source::none : Source::unknown;
      probes_.push_back({body.name + suffix, quantity, source, {}, unknown < 0 ? -1 : v0 + unknown});
    }
    // A speed change pitches the bodies (the nose dives under braking): reported with a motion law.
    if (scenario_.vehicle.motion_given && body.pitch >= 0)
      probes_.push_back({body.name + ".pitch", Quantity::rotation, Source::unknown, {}, v0 + body.pitch});
    for (const VehicleBody::Point& point : body.points)
      for (const auto& [suffix, local] : {std::pair{".az", &point.vertical}, std::pair{".ay", &point.lateral}}) {
        Probe probe{body.name + "." + point.name + suffix, Quantity::acceleration, Source::combination};
        for (auto [i, w] : *local) probe.weights.push_back({v0 + i, w});
        probes_.push_back(std::move(probe));
      }
  }
}

void Simulation::add_travel_probes() {
  if (scenario_.vehicle.type != VehicleType::monorail) return;
  const Index v0 = system_->vehicle_begin();
  const std::vector<MonorailCarParameters> cars = monorail_cars(scenario_.vehicle);
  const auto probe = [&](std::string name, Probe::Quantity quantity, const std::vector<std::pair<Index, double>>& local) {
    Probe reading{std::move(name), quantity, Probe::Source::combination};
    for (auto [i, w] : local) reading.weights.push_back({v0 + i, w});
    travel_probes_.push_back(std::move(reading));
  };
  for (int car = 0; car < static_cast<int>(cars.size()); ++car)
    for (int bogie = 0; bogie < 2; ++bogie) {
      const SecondaryTravel travel = monorail_secondary_travel(cars[static_cast<std::size_t>(car)], car, bogie);
      const std::string name = BogieId{car + 1, bogie + 1}.name();
      probe(name + ".lateral_travel", Probe::Quantity::displacement, travel.lateral);
      probe(name + ".roll_travel", Probe::Quantity::rotation, travel.roll);
    }
}

void Simulation::add_suspension_columns() {
  if (scenario_.vehicle.type != VehicleType::monorail) return;
  if (!scenario_.output.suspension.value_or(scenario_.vehicle.coupling.couplers.has_value())) return;
  suspension_columns_ = system_->suspension_force_names();
}

std::vector<std::string> Simulation::probe_columns() const {
  std::vector<std::string> columns;
  for (const Probe& probe : probes_) columns.push_back(probe.column);
  return columns;
}

std::vector<double> Simulation::read_probes(const Vector& u, const Vector& v, const Vector& a) const {
  std::vector<double> values;
  for (const Probe& probe : probes_) values.push_back(probe.read(u, v, a));
  return values;
}

double Simulation::duration() const {
  if (scenario_.output.duration) return *scenario_.output.duration;
  return default_duration(system_->vehicle().motion, system_->vehicle().length(), total_length(scenario_.bridge));
}

std::vector<double> Simulation::output_times() const {
  const double dt = 1.0 / scenario_.output.rate, end = duration();
  const auto count = static_cast<std::size_t>(std::floor(end / dt * (1 + 1e-12)));
  std::vector<double> times;
  times.reserve(count + 2);
  for (std::size_t k = 0; k <= count; ++k) times.push_back(static_cast<double>(k) * dt);
  if (end - times.back() > 1e-9 * dt) times.push_back(end);
  return times;
}

namespace {

/// Static equilibria of one system, K(t) u = f(t) (at rest), its LU's ordering kept while
/// the tangent's pattern stays (the crawl solves thousands of them). With unilateral tyres, a
/// tyre that would pull is lifted and the equilibrium found again, until the modes agree
/// with the forces (each pass lifts or lands at least one tyre).
class StaticSolver {
 public:
  explicit StaticSolver(CoupledSystem& system) : system_(system) {}

  Vector solve(double t) {
    const Index n = system_.size();
    const Vector zero = Vector::Zero(n);
    Vector r(n), u = zero;
    system_.set_modes(std::vector<int>(system_.mode_count(), 1));  // every tyre down: nothing left from before
    for (std::size_t pass = 0; pass <= system_.mode_count(); ++pass) {
      system_.residual(t, zero, zero, zero, r);
      if (r.lpNorm<Eigen::Infinity>() == 0.0) return zero;
      system_.tangent(t, zero, zero, {0.0, 0.0, 1.0}, K_);
      if (const std::uint64_t epoch = system_.pattern_epoch(t); epoch != epoch_ || K_.nonZeros() != pattern_size_) {
        lu_.analyzePattern(K_);
        epoch_ = epoch, pattern_size_ = K_.nonZeros();
      }
      lu_.factorize(K_);
      if (lu_.info() != Eigen::Success)
        throw SolverError(t, "", "STATIC_EQUILIBRIUM", fmt::format("static equilibrium at t = {} s: singular stiffness", t));
      u = lu_.solve(-r);
      if (system_.stops_engaged(u)) u = newton(t, u);
      if (!modes_from_signs(system_, t, u, zero)) return u;
    }
    throw SolverError(t, "", "STATIC_EQUILIBRIUM",
                      fmt::format("static equilibrium at t = {} s: the unilateral tyres' contact set does not settle", t));
  }

 private:
  /// Newton's method from the linear solution u once a bump stop touches: the stops' force is
  /// C¹ and convex in the travel, so it converges from there in a few iterations.
  Vector newton(double t, Vector u) {
    const Index n = system_.size();
    const Vector zero = Vector::Zero(n);
    Vector r(n);
    for (int iteration = 0; iteration < kMaxNewtonIterations; ++iteration) {
      system_.residual(t, u, zero, zero, r);
      system_.tangent(t, u, zero, {0.0, 0.0, 1.0}, K_);
      lu_.factorize(K_);
      if (lu_.info() != Eigen::Success)
        throw SolverError(t, "", "STATIC_EQUILIBRIUM", fmt::format("static equilibrium at t = {} s: singular stiffness", t));
      const Vector step = lu_.solve(-r);
      u += step;
      if (step.lpNorm<Eigen::Infinity>() <= 1e-12 * std::max(u.lpNorm<Eigen::Infinity>(), 1e-3)) return u;
    }
    throw SolverError(t, "", "STATIC_EQUILIBRIUM",
                      fmt::format("static equilibrium at t = {} s: Newton's method on the bump stops did not converge "
                                  "in {} iterations", t, kMaxNewtonIterations));
  }
  static constexpr int kMaxNewtonIterations = 50;

  CoupledSystem& system_;
  SparseMatrix K_;
  Eigen::SparseLU<SparseMatrix> lu_;
  std::uint64_t epoch_ = std::numeric_limits<std::uint64_t>::max();
  Index pattern_size_ = -1;
};

}  // namespace

std::vector<Simulation::StandingInterval> Simulation::standing_intervals(const MotionLaw& motion, double end) {
  // The law's speed sampled every millisecond: a stop lasts longer.
  std::vector<StandingInterval> intervals;
  if (!std::isfinite(end)) return intervals;
  constexpr double sampling = 1e-3;  // s
  const auto samples = static_cast<long>(std::ceil(end / sampling));
  std::optional<double> begin;
  double slowest = 0.0;
  for (long k = 0; k <= samples; ++k) {
    const double t = std::min(end, static_cast<double>(k) * sampling);
    const bool standing = motion.speed(t) < CoupledSystem::kSlipFadeSpeed;
    if (standing && !begin) {
      begin = k == 0 ? -INFINITY : t - sampling;  // from the sample before: the crossing lies between
      slowest = t;
    }
    if (standing && motion.speed(t) < motion.speed(slowest)) slowest = t;
    if (!standing && begin) {
      intervals.push_back({*begin, t, slowest});
      begin.reset();
    }
  }
  if (begin) intervals.push_back({*begin, INFINITY, slowest});
  return intervals;
}

std::vector<CoupledSystem::StandingReference> Simulation::standing_references(
    CoupledSystem rolling, const std::vector<StandingInterval>& intervals) {
  // In each interval the patches stick where the train's static state without carcass springs
  // puts them at its slowest: the carcass then carries what moves the train from there, not
  // the loads it stood under as it stopped.
  std::vector<CoupledSystem::StandingReference> references;
  for (const StandingInterval& interval : intervals)
    references.push_back({interval.begin, interval.end,
                          rolling.carcass_compressions(interval.slowest, StaticSolver(rolling).solve(interval.slowest))});
  return references;
}

Vector Simulation::initial_state() const {
  CoupledSystem system = *system_;  // the static solve sets the tyres' contact modes
  return initial_state(system);
}

Vector Simulation::initial_state(CoupledSystem& system) {
  // At rest in the static equilibrium at t = 0. Zero for the validation vehicles (the
  // contact sits on a support); for a train, its steady-curving state on the rigid approach
  // track, so that no transient starts with the run.
  return StaticSolver(system).solve(0.0);
}

Vector Simulation::static_state(double t) const {
  CoupledSystem system = *system_;
  return StaticSolver(system).solve(t);
}

std::string_view Simulation::Probe::unit() const {
  switch (quantity) {
    case Quantity::displacement: return si::metre;
    case Quantity::rotation: return si::radian;
    case Quantity::velocity: return si::metre_per_second;
    case Quantity::acceleration: return si::metre_per_second_squared;
  }
  return {};
}

std::vector<std::pair<std::string, std::string_view>> Simulation::history_layout() const {
  std::vector<std::pair<std::string, std::string_view>> layout{{"t", si::second}};
  for (const Probe& probe : probes_) layout.emplace_back(probe.column, probe.unit());
  if (scenario_.vehicle.motion_given)
    layout.insert(layout.end(), {{"train.s", si::metre}, {"train.v", si::metre_per_second},
                                 {"train.a", si::metre_per_second_squared}});
  for (const ForceSum& sum : force_sums_) layout.emplace_back(sum.column, si::newton);
  if (bridge_forces_)
    for (std::size_t k = 0; k < bridge_forces_->columns().size(); ++k)
      layout.emplace_back(bridge_forces_->columns()[k], bridge_forces_->units()[k]);
  if (!suspension_columns_.empty()) {
    for (const Probe& probe : travel_probes_) layout.emplace_back(probe.column, probe.unit());
    for (const std::string& column : suspension_columns_) layout.emplace_back(column, si::newton);
  }
  return layout;
}

std::vector<std::string> Simulation::history_columns() const {
  std::vector<std::string> columns;
  for (auto& [column, unit] : history_layout()) columns.push_back(std::move(column));
  return columns;
}

std::vector<std::string> Simulation::history_units() const {
  std::vector<std::string> units;
  for (const auto& [column, unit] : history_layout()) units.emplace_back(unit);
  return units;
}

void Simulation::add_force_sums() {
  const auto& contacts = system_->vehicle().contacts;
  if (contacts.empty() || contacts.front().name.empty()) return;  // the validation vehicles: no tyres
  // Per bogie, sums of the lateral forces its tyres put on the beam along the section's +y,
  // N: the guide tyres' (guide_fy), and every tyre's (lateral_fy: guide, stabilising and the
  // running tyres' cornering forces). A face tyre pushes the beam against its outward normal.
  const auto add = [&](const std::string& column, std::size_t k, double sign) {
    auto sum = std::find_if(force_sums_.begin(), force_sums_.end(), [&](const ForceSum& f) { return f.column == column; });
    if (sum == force_sums_.end()) sum = force_sums_.insert(force_sums_.end(), {column, {}});
    sum->terms.push_back({k, sign});
  };
  const std::vector<std::string> names = system_->interaction_force_names();
  const auto& rolling_tyres = system_->vehicle().rolling_tyres;
  const std::size_t lateral_end = contacts.size() + rolling_tyres.size();
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k >= lateral_end) continue;  // the longitudinal forces: summed per car below
    // Forces k ≥ contacts.size() are the rolling tyres', on their radial contact's bogie.
    const std::size_t radial = k < contacts.size() ? k : rolling_tyres[k - contacts.size()].contact;
    const std::string bogie = contacts[radial].bogie.name();
    if (k >= contacts.size()) {
      add(bogie + ".lateral_fy", k, 1.0);  // a running tyre's cornering force, already along +y
      continue;
    }
    const ContactSurface::Kind kind = contacts[k].surface.kind;
    if (kind != ContactSurface::Kind::guide_face && kind != ContactSurface::Kind::stabilising_face) continue;
    const double sign = contacts[k].surface.side == Side::left ? -1.0 : 1.0;
    if (kind == ContactSurface::Kind::guide_face) add(bogie + ".guide_fy", k, sign);
    add(bogie + ".lateral_fy", k, sign);
  }
  // Per car, the surface's longitudinal forces on its running tyres along +x, N (m·a: the
  // car's braking or traction force), in the order of the cars.
  if (!system_->changes_speed()) return;
  std::size_t k = lateral_end;
  for (std::size_t c = 0; c < contacts.size(); ++c)
    if (contacts[c].longitudinal_mass != 0.0) add(fmt::format("car{}.running_fx", contacts[c].bogie.car), k++, 1.0);
}

void Simulation::record(const CoupledSystem& system, double t, const Vector& u, const Vector& v, const Vector& a,
                        RunResult& result) const {
  std::vector<double> row{t};
  row.reserve(result.history.columns.size());
  // The bridge recovered once per row, for its sensors' displacements and its forces.
  RecoveredBridge recovered;
  const bool recover = recovered_probes_ || bridge_forces_;
  if (recover) recovery_->recover(system, t, u, v, a, recovered);
  for (const Probe& probe : probes_) row.push_back(probe.read(u, v, a, recover ? &recovered : nullptr));
  if (scenario_.vehicle.motion_given) {
    const MotionLaw& motion = system.vehicle().motion;
    row.insert(row.end(), {motion.station(t), motion.speed(t), motion.acceleration(t)});
  }
  if (!force_sums_.empty()) {
    Vector forces;
    system.interaction_forces(t, u, v, forces);
    std::vector<double> tyres{t};
    tyres.insert(tyres.end(), forces.data(), forces.data() + forces.size());
    result.tyres.rows.push_back(std::move(tyres));
    for (const ForceSum& sum : force_sums_) {
      double total = 0.0;
      for (auto [k, sign] : sum.terms) total += sign * forces[static_cast<Index>(k)];
      row.push_back(total);
    }
  }
  if (bridge_forces_) bridge_forces_->read(recovered, row);
  if (!suspension_columns_.empty()) {
    for (const Probe& probe : travel_probes_) row.push_back(probe.read(u, v, a));
    std::vector<double> forces;
    system.suspension_forces(t, u, v, forces);
    row.insert(row.end(), forces.begin(), forces.end());
  }
  result.history.rows.push_back(std::move(row));
  for (std::size_t j = 0; j < travel_probes_.size(); ++j)
    if (const double value = travel_probes_[j].read(u, v, a); std::abs(value) > std::abs(result.suspension_travel[j].value))
      result.suspension_travel[j].value = value, result.suspension_travel[j].time = t;
}

RunResult Simulation::start_result(std::string solver_name) const {
  RunResult result;
  result.solver_name = std::move(solver_name);
  result.history.columns = history_columns();
  result.history.units = history_units();
  if (!force_sums_.empty()) {
    result.tyres.columns.push_back("t");
    for (std::string& name : system_->interaction_force_names()) result.tyres.columns.push_back(std::move(name));
    // The interaction forces are forces: the radial, cornering and longitudinal ones alike.
    result.tyres.units.assign(result.tyres.columns.size(), std::string(si::newton));
    result.tyres.units.front() = si::second;
  }
  for (const Probe& probe : travel_probes_)
    result.suspension_travel.push_back({probe.column, std::string(probe.unit()), 0.0, 0.0});
  return result;
}

RunResult Simulation::run(const IntegratorOptions& solver, const Observer& also) const {
  // A system of the run's own: the static solve and the integrator set its tyres' contact
  // modes and fill its caches, and one Simulation may run on several threads at once.
  CoupledSystem system = *system_;
  RunResult result = start_result(solver.name);
  const Observer observe = [&](double t, const Vector& u, const Vector& v, const Vector& a) {
    record(system, t, u, v, a, result);
    if (also) also(t, u, v, a);
  };
  const Vector zero = Vector::Zero(system.size());
  auto integrator = make_integrator(solver);
  const Vector start = initial_state(system);
  result.counters = integrator->integrate(system, start, zero, output_times(), observe);
  return result;
}

RunResult Simulation::run_with_sensitivities(const std::vector<const Simulation*>& neighbours, double step,
                                             std::vector<History>& derivatives) const {
  const auto integrator = make_integrator(scenario_.solver);
  if (!integrator->has_sensitivities())
    throw std::invalid_argument(fmt::format("solver.name = \"{}\" has no forward sensitivities", scenario_.solver.name));
  CoupledSystem system = *system_;
  RunResult result = start_result(scenario_.solver.name);
  const Vector zero = Vector::Zero(system.size());
  const Vector start = initial_state(system);
  // Each neighbour's own model, its static start, and a result to read its rows into.
  std::vector<CoupledSystem> models;
  models.reserve(neighbours.size());
  std::vector<ParameterNeighbour> parts;
  std::vector<RunResult> rows;
  for (const Simulation* neighbour : neighbours) {
    if (neighbour->system_->size() != system.size())
      throw ScenarioError(fmt::format("{}: the changed parameter changes the model's unknowns ({} against {})",
                                      scenario_.file.string(), neighbour->system_->size(), system.size()));
    models.push_back(*neighbour->system_);
    const Vector neighbour_start = initial_state(models.back());
    parts.push_back({&models.back(), step, (neighbour_start - start) / step, zero});
    rows.push_back(neighbour->start_result(""));
  }
  derivatives.assign(neighbours.size(), History{result.history.columns, result.history.units, {}});
  Vector moved_u, moved_v, moved_a(system.size());
  const SensitivityObserver observe = [&](double t, const Vector& u, const Vector& v, const Vector& a,
                                          const std::vector<Vector>& du, const std::vector<Vector>& dv) {
    record(system, t, u, v, a, result);
    const std::vector<double>& row = result.history.rows.back();
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      // The neighbour's row in the state moved along the sensitivity: the directional
      // difference that gives the column's total derivative, its own dependence on p included.
      moved_u = u + step * du[i];
      moved_v = v + step * dv[i];
      accelerations_from_equations_of_motion(models[i], t, moved_u, moved_v, moved_a);
      neighbours[i]->record(models[i], t, moved_u, moved_v, moved_a, rows[i]);
      std::vector<double> derivative = std::move(rows[i].history.rows.back());
      rows[i].history.rows.clear();
      rows[i].tyres.rows.clear();
      derivative[0] = t;
      for (std::size_t k = 1; k < derivative.size(); ++k) derivative[k] = (derivative[k] - row[k]) / step;
      derivatives[i].rows.push_back(std::move(derivative));
    }
  };
  result.counters = integrator->integrate_with_sensitivities(system, parts, start, zero, output_times(), observe);
  return result;
}

RunResult Simulation::crawl(const Observer& also) const {
  RunResult result = start_result("quasi-static");
  const auto start = std::chrono::steady_clock::now();
  // The same train standing at each time where the run's is: every speed term — the
  // centrifugal and frame loads (v², a), the dampers' convective part (v·L'), the rolling
  // tyres' slip (faded out at rest) — is zero, the stations are the run's.
  VehicleModel vehicle = system_->vehicle();
  vehicle.motion = vehicle.motion.frozen();
  CoupledSystem crawling(bridge_, std::move(vehicle), scenario_.rigid_bridge, irregularity_, reduced_);
  const Vector zero = Vector::Zero(crawling.size());
  StaticSolver statics(crawling);
  for (double t : output_times()) {
    const Vector u = statics.solve(t);
    // At rest: the probes' velocities and accelerations are zero.
    record(crawling, t, u, zero, zero, result);
    if (also) also(t, u, zero, zero);
    ++result.counters.steps, ++result.counters.factorizations;
  }
  result.counters.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace monovbi
