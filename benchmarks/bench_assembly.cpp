// Google Benchmark micro-benchmarks of the bridge model on a long curved viaduct
// (benchmarks/viaduct.hpp): constructing monovbi::Bridge (geometry, numbering, assembly of
// K and M, C's pattern) for 1–100 spans, and Bridge::interpolate() at random stations.
//
//   build/benchmarks/bench_assembly --benchmark_counters_tabular=true
//
// Each case runs 5 repetitions and reports mean, median, stddev and cv; quote the median.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <random>
#include <vector>

#include "benchmarks/viaduct.hpp"
#include "model/bridge/bridge.hpp"

namespace {

using monovbi::AxisDirection;
using monovbi::Bridge;
using monovbi::BridgeSpec;

// Constructing the bridge from its spec. The spec (and the alignment, which the caller
// owns) is built outside the timed loop: what is measured is Bridge's constructor.
void BM_BridgeConstruction(benchmark::State& state) {
  const int spans = static_cast<int>(state.range(0));
  const BridgeSpec spec = monovbi::bench::curved_viaduct(spans);
  monovbi::Index unknowns = 0, nonzeros = 0;
  for (auto _ : state) {
    Bridge bridge(spec);
    unknowns = bridge.unknowns();
    nonzeros = bridge.stiffness().nonZeros();
    benchmark::DoNotOptimize(bridge.stiffness().valuePtr());
    benchmark::ClobberMemory();
  }
  state.counters["spans"] = static_cast<double>(spans);
  state.counters["dofs"] = static_cast<double>(unknowns);
  state.counters["nnz_K"] = static_cast<double>(nonzeros);
  // Time per unknown: flat across N when construction is linear in the size.
  state.counters["s_per_dof"] = benchmark::Counter(static_cast<double>(unknowns),
                                                   benchmark::Counter::kIsIterationInvariantRate |
                                                       benchmark::Counter::kInvert);
}
BENCHMARK(BM_BridgeConstruction)
    ->Arg(1)
    ->Arg(3)
    ->Arg(10)
    ->Arg(30)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// One call of interpolate(s, vertical) at a station drawn uniformly over the bridge (a
// fixed pseudo-random sequence, cycled). The span count is an argument because the span
// that holds s is found by a linear scan (Bridge::element_at): compare 1, 10 and 100.
void BM_InterpolateVertical(benchmark::State& state) {
  const int spans = static_cast<int>(state.range(0));
  const Bridge bridge(monovbi::bench::curved_viaduct(spans));
  constexpr std::size_t kStations = 4096;  // power of two: cheap wrap-around
  std::mt19937_64 generator(20240601);
  std::uniform_real_distribution<double> station(0.0, bridge.length());
  std::vector<double> stations(kStations);
  for (double& s : stations) s = station(generator);
  std::size_t i = 0;
  for (auto _ : state) {
    const monovbi::AxisInterpolation row = bridge.interpolate(stations[i], AxisDirection::vertical);
    benchmark::DoNotOptimize(row);
    i = (i + 1) & (kStations - 1);
  }
  state.counters["spans"] = static_cast<double>(spans);
  state.counters["dofs"] = static_cast<double>(bridge.unknowns());
}
BENCHMARK(BM_InterpolateVertical)
    ->Arg(1)
    ->Arg(10)
    ->Arg(100)
    ->Unit(benchmark::kNanosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
