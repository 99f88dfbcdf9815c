// Time and peak memory of constructing the curved viaduct of benchmarks/viaduct.hpp with N
// spans. Run one process per N (benchmarks/run_assembly_scaling.sh does) so that the peak
// resident set is that of this N alone.
//
//   assembly_memory N
//
// stdout, one CSV line:  spans,unknowns,nonzeros,assembly_s,peak_rss_kib
//   assembly_s    median over 5 constructions of Bridge (steady_clock), s
//   peak_rss_kib  getrusage(RUSAGE_SELF).ru_maxrss at exit, KiB: the whole process (binary,
//                 shared libraries, heap), so it has an N-independent part; the slope over N
//                 is the model's memory per span.
// stderr: the resident peak before any construction (the process' baseline) and the five
//   times, for the record.

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "benchmarks/viaduct.hpp"
#include "model/bridge/bridge.hpp"

namespace {

long peak_rss_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;  // KiB on Linux
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SPANS\n", argv[0]);
    return 2;
  }
  int spans = 0;
  try {
    spans = std::stoi(argv[1]);
  } catch (const std::exception&) {
    spans = 0;
  }
  if (spans < 1) {
    std::fprintf(stderr, "assembly_memory: SPANS must be a positive integer, got '%s'\n", argv[1]);
    return 2;
  }

  try {
    const monovbi::BridgeSpec spec = monovbi::bench::curved_viaduct(spans);
    const long baseline_kib = peak_rss_kib();

    constexpr int kRepeats = 5;
    std::vector<double> seconds;
    monovbi::Index unknowns = 0, nonzeros = 0;
    for (int r = 0; r < kRepeats; ++r) {
      const auto start = std::chrono::steady_clock::now();
      const monovbi::Bridge bridge(spec);
      const auto stop = std::chrono::steady_clock::now();
      seconds.push_back(std::chrono::duration<double>(stop - start).count());
      unknowns = bridge.unknowns();
      nonzeros = bridge.stiffness().nonZeros();
    }  // each bridge is destroyed before the next is built: the peak is one bridge's
    std::vector<double> sorted = seconds;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];

    std::fprintf(stderr, "assembly_memory: spans=%d baseline_rss_kib=%ld times_s=", spans, baseline_kib);
    for (std::size_t i = 0; i < seconds.size(); ++i)
      std::fprintf(stderr, "%s%.6f", i == 0 ? "" : ";", seconds[i]);
    std::fprintf(stderr, "\n");
    std::printf("%d,%lld,%lld,%.6f,%ld\n", spans, static_cast<long long>(unknowns),
                static_cast<long long>(nonzeros), median, peak_rss_kib());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "assembly_memory: %s\n", error.what());
    return 1;
  }
  return 0;
}
