// What reading the track irregularity under every tyre costs: CoupledSystem::residual of
// the default run (scenarios/jiaoxin.toml: 4 cars, 80 tyres) with irregularity-2 against
// the same system on a smooth track, at a time with the train on the bridge. A run's
// fixed-step cost is residuals, tangents and factorizations, so the residual's overhead
// bounds the run's (docs/benchmarks.md).
//
//   build/benchmarks/bench_irregularity

#include <benchmark/benchmark.h>

#include "app/run/simulation.hpp"

namespace {

using namespace monovbi;

const Simulation& simulation(bool irregular) {
  static const auto make = [](bool rough) {
    std::vector<Override> sets{parse_override("irregularity.vertical=" + std::string(rough ? "irregularity-2" : "none")),
                               parse_override("irregularity.lateral=" + std::string(rough ? "irregularity-2" : "none"))};
    return Simulation(load_scenario(MONOVBI_SOURCE_DIR "/scenarios/jiaoxin.toml", sets));
  };
  static const Simulation rough = make(true), smooth = make(false);
  return irregular ? rough : smooth;
}

void BM_Residual(benchmark::State& state) {
  const SecondOrderSystem& system = simulation(state.range(0) == 1).system();
  const Index n = system.size();
  const Vector u = Vector::Random(n) * 1e-4, v = Vector::Random(n) * 1e-3, a = Vector::Random(n) * 1e-2;
  Vector r(n);
  double t = 4.0;  // the train on the viaduct at 50 km/h
  for (auto _ : state) {
    if (t > 5.0) t = 4.0;
    system.residual(t, u, v, a, r);
    benchmark::DoNotOptimize(r.data());
    t += 1e-6;
  }
  state.SetLabel(state.range(0) == 1 ? "irregularity-2" : "smooth");
}
BENCHMARK(BM_Residual)->Arg(0)->Arg(1)->Repetitions(5)->ReportAggregatesOnly(true);

/// The irregularity reads one residual adds: every tyre's surface profile at its station.
void BM_ProfilesUnderAllTyres(benchmark::State& state) {
  const Simulation& rough = simulation(true);
  const TrackIrregularity& irregularity = *rough.irregularity();
  const auto& contacts = rough.system().vehicle().contacts;
  double t = 4.0, sink = 0.0;
  for (auto _ : state) {
    if (t > 5.0) t = 4.0;  // stay on the run's stations (and the profiles' grid)
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      const double s = rough.system().station(k, t);
      const ProfilePoint p = contacts[k].surface.kind == ContactSurface::Kind::running ? irregularity.vertical(s)
                             : contacts[k].surface.kind == ContactSurface::Kind::guide_face ? irregularity.lateral(s)
                                                                                           : irregularity.stabilising(s);
      sink += p.value + p.slope;
    }
    benchmark::DoNotOptimize(sink);
    t += 1e-4;  // tyres moving as in a run
  }
  state.counters["tyres"] = static_cast<double>(contacts.size());
}
BENCHMARK(BM_ProfilesUnderAllTyres)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_Tangent(benchmark::State& state) {
  const SecondOrderSystem& system = simulation(false).system();
  const Vector zero = Vector::Zero(system.size());
  SparseMatrix G;
  for (auto _ : state) {
    system.tangent(4.0, zero, zero, {1.0, 1e-2, 1e-8}, G);
    benchmark::DoNotOptimize(G.valuePtr());
  }
}
BENCHMARK(BM_Tangent)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
