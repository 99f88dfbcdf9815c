// Google Benchmark micro-benchmarks of what one time step of the coupled train–bridge
// system costs, on the default scenario (scenarios/jiaoxin.toml: 3 curved 20 m spans on
// piers, irregularity-2) with 1 and 4 cars, and with 4 cars on 30 and 100 spans (the same
// span, section and piers; the arc follows the bridge), all on the finite-element bridge
// (a reduced bridge of 100 spans would keep more coordinates than a reduction may):
// CoupledSystem::residual, tangent,
// interaction_forces, switching_functions (unilateral tyres), and KLU's symbolic analysis,
// numeric factorization (fresh and with reused pivots) and solve of the Newton matrix.
//
//   build-bench/benchmarks/bench_coupled --benchmark_counters_tabular=true
//
// Every case is evaluated at t = 4 s (50 km/h: the leading tyre 55.6 m in, so a 4-car
// train is almost wholly on the 3 spans; `on_bridge` counts the contacts there). Each case
// runs 5 repetitions; quote the median. Counters: n (unknowns), tyres (contacts), and the
// time per tyre (s) where the work is a loop over the tyres.

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "app/run/simulation.hpp"
#include "solvers/klu_solver.hpp"

namespace {

using namespace monovbi;

constexpr double kTime = 4.0;  // s

// The spans of the 3-span scenario have their first vertical and lateral modes at these
// frequencies; larger bridges get the same Rayleigh damping instead of the dense modal
// analysis the fit would run (O(n³): hours at 100 spans). Filled from the 3-span model.
std::array<double, 2> three_span_damping_hz() {
  static const std::array<double, 2> hz = [] {
    const Simulation sim(load_scenario(MONOVBI_SOURCE_DIR "/scenarios/jiaoxin.toml",
                                       {parse_override("bridge.reduction=\"none\"")}));
    return sim.system().bridge().damping_frequencies();
  }();
  return hz;
}

/// The scenario with `cars` cars on `spans` 20 m spans, built once per combination.
const Simulation& simulation(int cars, int spans, bool unilateral = false) {
  static std::map<std::tuple<int, int, bool>, std::unique_ptr<Simulation>> cache;
  auto& slot = cache[{cars, spans, unilateral}];
  if (!slot) {
    std::vector<Override> sets{parse_override("vehicle.cars=" + std::to_string(cars)),
                               parse_override("bridge.reduction=\"none\"")};
    if (unilateral) sets.push_back(parse_override("vehicle.unilateral_tyres=true"));
    if (spans != 3) {
      std::string list = "[";
      for (int i = 0; i < spans; ++i) list += (i ? ", " : "") + std::string("20.0");
      sets.push_back(parse_override("bridge.spans=" + list + "]"));
      const auto hz = three_span_damping_hz();
      sets.push_back(parse_override("bridge.damping.frequencies=[" + std::to_string(hz[0]) + ", " +
                                    std::to_string(hz[1]) + "]"));
      // The default 2000 components repeat within 2041 m: 100 spans and a train are longer.
      // The profile is tabulated, so its cost per reading does not depend on this.
      sets.push_back(parse_override("irregularity.components=2500"));
    }
    slot = std::make_unique<Simulation>(load_scenario(MONOVBI_SOURCE_DIR "/scenarios/jiaoxin.toml", sets));
  }
  return *slot;
}

/// A state of the right size: the system is linear in (u, v) for a given t, so its cost
/// does not depend on the values.
struct State {
  Vector u, v, a;
  explicit State(Index n)
      : u(Vector::Random(n) * 1e-4), v(Vector::Random(n) * 1e-3), a(Vector::Random(n) * 1e-2) {}
};

/// IDA's Newton matrix G = cj²·M + cj·C + K (TangentCoefficients), at cj = 1/h for a step
/// h = 1 ms: representative of the default run's steps (about 0.26 ms on average, 8.41 s
/// in 32 563 steps) within a factor of 4, which changes the values, not the pattern.
constexpr TangentCoefficients kIdaCoefficients{1e6, 1e3, 1.0};

void describe(benchmark::State& state, const CoupledSystem& system) {
  const auto& contacts = system.vehicle().contacts;
  int on_bridge = 0;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const double s = system.station(k, kTime);
    on_bridge += s >= 0.0 && s <= system.bridge().length();
  }
  state.counters["cars"] = static_cast<double>(state.range(0));
  state.counters["spans"] = static_cast<double>(state.range(1));
  state.counters["n"] = static_cast<double>(system.size());
  state.counters["tyres"] = static_cast<double>(contacts.size());
  state.counters["on_bridge"] = on_bridge;
}

/// Time per tyre: the iteration time divided by the contacts (s).
void per_tyre(benchmark::State& state, std::size_t tyres) {
  state.counters["s_per_tyre"] = benchmark::Counter(
      static_cast<double>(tyres), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void Cases(benchmark::internal::Benchmark* b) {
  b->ArgNames({"cars", "spans"});
  for (auto [cars, spans] : std::vector<std::pair<int, int>>{{1, 3}, {4, 3}, {4, 30}, {4, 100}}) b->Args({cars, spans});
  b->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);
}

/// The contacts' state-free kinematics are computed once per time (CoupledSystem::kinematics):
/// the "same time" cases measure a Newton iteration's or a coupling pass's evaluation, the
/// "new time" ones (two times 1 µs apart, alternating) a new stage's or step's.
double evaluation_time(bool new_time, std::int64_t iteration) {
  return new_time && iteration % 2 == 1 ? kTime + 1e-6 : kTime;
}

void residual_case(benchmark::State& state, bool new_time) {
  const CoupledSystem& system = simulation(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))).system();
  const State x(system.size());
  Vector r(system.size());
  std::int64_t iteration = 0;
  for (auto _ : state) {
    system.residual(evaluation_time(new_time, iteration++), x.u, x.v, x.a, r);
    benchmark::DoNotOptimize(r.data());
  }
  describe(state, system);
  per_tyre(state, system.vehicle().contacts.size());
}
void BM_Residual(benchmark::State& state) { residual_case(state, false); }
void BM_ResidualNewTime(benchmark::State& state) { residual_case(state, true); }
BENCHMARK(BM_Residual)->Apply(Cases);
BENCHMARK(BM_ResidualNewTime)->Apply(Cases);

/// Same time: the kinematics and the pattern cached (a second tangent in one Jacobian call);
/// new time, 1 µs on (the elements unchanged): the kinematics recomputed, the pattern kept —
/// a fixed-step scheme's every step. A pattern rebuilt (a tyre entering another element)
/// costs more again; it is counted in the runs, not here.
void tangent_case(benchmark::State& state, bool new_time) {
  const CoupledSystem& system = simulation(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))).system();
  const State x(system.size());
  SparseMatrix G;
  std::int64_t iteration = 0;
  for (auto _ : state) {
    system.tangent(evaluation_time(new_time, iteration++), x.u, x.v, kIdaCoefficients, G);
    benchmark::DoNotOptimize(G.valuePtr());
  }
  describe(state, system);
  state.counters["nnz_G"] = static_cast<double>(G.nonZeros());
}
void BM_Tangent(benchmark::State& state) { tangent_case(state, false); }
void BM_TangentNewTime(benchmark::State& state) { tangent_case(state, true); }
BENCHMARK(BM_Tangent)->Apply(Cases);
BENCHMARK(BM_TangentNewTime)->Apply(Cases);

void interaction_forces_case(benchmark::State& state, bool new_time) {
  const CoupledSystem& system = simulation(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))).system();
  const State x(system.size());
  Vector F;
  std::int64_t iteration = 0;
  for (auto _ : state) {
    system.interaction_forces(evaluation_time(new_time, iteration++), x.u, x.v, F);
    benchmark::DoNotOptimize(F.data());
  }
  describe(state, system);
  per_tyre(state, system.vehicle().contacts.size());
  state.counters["forces"] = static_cast<double>(F.size());  // radial, then rolling tyres' lateral
}
void BM_InteractionForces(benchmark::State& state) { interaction_forces_case(state, false); }
void BM_InteractionForcesNewTime(benchmark::State& state) { interaction_forces_case(state, true); }
BENCHMARK(BM_InteractionForces)->Apply(Cases);
BENCHMARK(BM_InteractionForcesNewTime)->Apply(Cases);

void BM_SwitchingFunctions(benchmark::State& state) {
  const CoupledSystem& system =
      simulation(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), true).system();
  const State x(system.size());
  std::vector<double> g(system.mode_count());
  for (auto _ : state) {
    system.switching_functions(kTime, x.u, x.v, g);
    benchmark::DoNotOptimize(g.data());
  }
  describe(state, system);
  per_tyre(state, g.size());
  state.counters["modes"] = static_cast<double>(g.size());
}
BENCHMARK(BM_SwitchingFunctions)->Apply(Cases);

/// G at t = 4 s, assembled once for the KLU cases.
SparseMatrix newton_matrix(const CoupledSystem& system) {
  const State x(system.size());
  SparseMatrix G;
  system.tangent(kTime, x.u, x.v, kIdaCoefficients, G);
  return G;
}

/// Symbolic analysis (BTF + AMD ordering): paid when a tyre enters another element.
void BM_KluAnalyze(benchmark::State& state) {
  const CoupledSystem& system = simulation(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))).system();
  const SparseMatrix G = newton_matrix(system);
  KluSolver klu;
  for (auto _ : state) klu.analyze(G);
  describe(state, system);
  state.counters["nnz_G"] = static_cast<double>(G.nonZeros());
}
BENCHMARK(BM_KluAnalyze)->Apply(Cases);

/// Analysis plus the first factorization after it, with its pivot search (klu_l_factor):
/// the fresh factorization costs this minus BM_KluAnalyze.
void BM_KluAnalyzeAndFactor(benchmark::State& state) {
  const CoupledSystem& system = simulation(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))).system();
  const SparseMatrix G = newton_matrix(system);
  KluSolver klu;
  for (auto _ : state) {
    klu.analyze(G);
    klu.factor(G);
  }
  describe(state, system);
}
BENCHMARK(BM_KluAnalyzeAndFactor)->Apply(Cases);

/// A numeric factorization reusing the pivots (klu_l_refactor): what each new step size or
/// new time costs while the pattern stays.
void BM_KluRefactor(benchmark::State& state) {
  const CoupledSystem& system = simulation(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))).system();
  const SparseMatrix G = newton_matrix(system);
  KluSolver klu;
  klu.analyze(G);
  klu.factor(G);  // the fresh one, outside the loop
  for (auto _ : state) klu.factor(G);
  describe(state, system);
}
BENCHMARK(BM_KluRefactor)->Apply(Cases);

/// One solve with the factors: what each Newton iteration costs.
void BM_KluSolve(benchmark::State& state) {
  const CoupledSystem& system = simulation(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))).system();
  const SparseMatrix G = newton_matrix(system);
  KluSolver klu;
  klu.analyze(G);
  klu.factor(G);
  const Vector b = Vector::Random(system.size());
  Vector x(system.size());
  for (auto _ : state) {
    x = b;  // solve() works in place: the copy is timed too (one vector, small beside the solve)
    klu.solve(x);
    benchmark::DoNotOptimize(x.data());
  }
  describe(state, system);
}
BENCHMARK(BM_KluSolve)->Apply(Cases);

}  // namespace

BENCHMARK_MAIN();
