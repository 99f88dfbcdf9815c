// Runs a scenario file through the installed libraries: consumer SCENARIO prints the peak
// mid-span deflection of span 1, in mm.
#include <cstdio>
#include <exception>

#include "app/run/simulation.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer SCENARIO\n");
    return 2;
  }
  try {
    const monovbi::Simulation simulation(monovbi::load_scenario(argv[1]));
    const monovbi::RunResult result = simulation.run();
    std::printf("span1.mid.uz peak %.3f mm over %zu samples\n", 1e3 * result.history.max_abs("span1.mid.uz"),
                result.history.rows.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
