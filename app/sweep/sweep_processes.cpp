#include "app/sweep/sweep_processes.hpp"

#include <cstdlib>
#include <string>

#include <fmt/format.h>

#include "app/scenario/scenario.hpp"

namespace monovbi {

std::unique_ptr<SweepProcesses> join_sweep_processes() {
  const char* world = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!world) return std::make_unique<SweepProcesses>();
#if MONOVBI_MPI
  return make_mpi_processes();
#else
  if (std::atoi(world) > 1)
    throw ScenarioError(fmt::format("launched by mpirun with {} ranks, but this monovbi was built without MPI "
                                    "(install libopenmpi-dev and rebuild: docs/sweep.md)", world));
  return std::make_unique<SweepProcesses>();
#endif
}

}  // namespace monovbi
