#pragma once
// The processes sharing one sweep: this process alone, or the ranks of an `mpirun`. Only
// `monovbi sweep` asks for them, so `monovbi run` never touches MPI.

#include <memory>

namespace monovbi {

class SweepProcesses {
 public:
  virtual ~SweepProcesses() = default;
  [[nodiscard]] virtual int rank() const { return 0; }
  [[nodiscard]] virtual int size() const { return 1; }
  /// Ranks on this machine (to share its cores among them).
  [[nodiscard]] virtual int local_size() const { return 1; }
  /// The largest of every rank's value, on every rank (also a barrier).
  [[nodiscard]] virtual int max_over_ranks(int value) { return value; }
  /// Rank 0's value, on every rank.
  [[nodiscard]] virtual int from_rank0(int value) { return value; }
};

/// MPI when this process was launched by mpirun (OMPI_COMM_WORLD_SIZE in the environment)
/// and the build has MONOVBI_MPI; else this process alone. Throws ScenarioError when
/// launched by mpirun with several ranks but built without MPI: the ranks would all run
/// every case into the same folder.
std::unique_ptr<SweepProcesses> join_sweep_processes();

#if MONOVBI_MPI
/// MPI_Init_thread on construction (only the main thread calls MPI), MPI_Finalize on
/// destruction. Defined in sweep_mpi.cpp, the one file that includes mpi.h.
std::unique_ptr<SweepProcesses> make_mpi_processes();
#endif

}  // namespace monovbi
