# The monovbi command: scenario files in, the output contract out.
add_library(monovbi_app
  # Scenario files read and checked, and the model they describe built.
  scenario/data_directory.cpp scenario/input_keys.cpp scenario/scenario.cpp scenario/model_from_scenario.cpp
  # A run: the coupled model in time, its probes and forces, its range checks; modes and samples.
  run/simulation.cpp run/sensitivities.cpp run/bridge_forces.cpp run/range_checks.cpp run/progress_line.cpp run/studies.cpp
  # The files a run writes.
  output/output.cpp output/output_file.cpp output/comfort_summary.cpp output/vtk_writer.cpp output/provenance.cpp
  # Checks against closed forms, measured records, other codes and a refined rerun.
  validate/measured.cpp validate/validate.cpp validate/history_check.cpp validate/error_estimate.cpp
  # Many runs: the sweep table, threads, processes and MPI.
  sweep/sweep.cpp sweep/sweep_table.cpp sweep/sweep_run.cpp sweep/sweep_processes.cpp
  # Fitting scenario keys to a measured record.
  calibrate/calibrate.cpp)
monovbi_layer(monovbi_app app app)
# The closed forms that `monovbi validate` checks against (validation/closed_forms/).
target_include_directories(monovbi_app PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(monovbi_app
  PUBLIC monovbi_model monovbi_solvers monovbi_analysis nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus)
target_compile_options(monovbi_app PRIVATE ${MONOVBI_WARNINGS})
# The data files' place relative to the installed command, bin/ -> share/monovbi (a relative
# path: the installed tree may be moved as a whole).
file(RELATIVE_PATH monovbi_data_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/monovbi)
target_compile_definitions(monovbi_app PRIVATE MONOVBI_DATA_FROM_BINDIR="${monovbi_data_from_bindir}")

# The source commit that `monovbi --version` and summary.json's provenance report, read once at
# configure time (nothing runs at build time); "unknown" outside a git checkout, e.g. a tarball.
set(monovbi_commit unknown)
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE git_status
                  OUTPUT_VARIABLE git_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(git_status EQUAL 0 AND git_describe)
    set(monovbi_commit ${git_describe})
  endif()
  # A commit or checkout (a new line in logs/HEAD) reconfigures, so that the commit stays current.
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --absolute-git-dir WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE git_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(git_dir AND EXISTS ${git_dir}/logs/HEAD)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${git_dir}/logs/HEAD)
  endif()
endif()
# On the one file that uses them, so that a new commit recompiles that file alone.
set_source_files_properties(output/provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "MONOVBI_VERSION=\"${PROJECT_VERSION}\";MONOVBI_COMMIT=\"${monovbi_commit}\"")

# `monovbi sweep` under mpirun (docs/sweep.md): optional, on when MPI's C API and mpiexec are found.
# MONOVBI_MPI (0/1) and MONOVBI_MPIEXEC are public so that the tests know what was built.
option(MONOVBI_MPI "Build the MPI path of monovbi sweep when MPI is found" ON)
if(MONOVBI_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(MONOVBI_MPI AND MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  target_sources(monovbi_app PRIVATE sweep/sweep_mpi.cpp)
  target_link_libraries(monovbi_app PRIVATE MPI::MPI_C)
  target_compile_definitions(monovbi_app PUBLIC MONOVBI_MPI=1 MONOVBI_MPIEXEC="${MPIEXEC_EXECUTABLE}")
else()
  target_compile_definitions(monovbi_app PUBLIC MONOVBI_MPI=0)
endif()

# output.format = "hdf5" (results.h5, docs/output.md): optional, on when HDF5's C API is found
# (Debian's libhdf5-dev). MONOVBI_HDF5 (0/1) is public so that the tests know what was built.
option(MONOVBI_HDF5 "Build the HDF5 output format when HDF5's C API is found" ON)
set(monovbi_hdf5 OFF)
if(MONOVBI_HDF5)
  find_package(HDF5 COMPONENTS C)
  if(HDF5_FOUND AND TARGET hdf5::hdf5)
    set(monovbi_hdf5 ON)
    if(HDF5_IS_PARALLEL)
      # A parallel HDF5's hdf5.h includes mpi.h: its headers are needed, its library is not
      # called (results.h5 is written by one process, through HDF5's default file driver).
      if(NOT MPI_C_FOUND)
        find_package(MPI COMPONENTS C)
      endif()
      if(MPI_C_FOUND)
        target_include_directories(monovbi_app PRIVATE ${MPI_C_INCLUDE_DIRS})
      else()
        message(STATUS "HDF5 is a parallel build and MPI's headers were not found: output.format = \"hdf5\" is not built")
        set(monovbi_hdf5 OFF)
      endif()
    endif()
  else()
    message(STATUS "HDF5's C API (libhdf5-dev) not found: output.format = \"hdf5\" is not built")
  endif()
endif()
if(monovbi_hdf5)
  target_sources(monovbi_app PRIVATE output/hdf5_file.cpp)
  target_link_libraries(monovbi_app PRIVATE hdf5::hdf5)
  target_compile_definitions(monovbi_app PUBLIC MONOVBI_HDF5=1)
else()
  target_compile_definitions(monovbi_app PUBLIC MONOVBI_HDF5=0)
endif()

add_executable(monovbi main.cpp)
target_link_libraries(monovbi PRIVATE monovbi_app CLI11::CLI11 fmt::fmt)
target_compile_options(monovbi PRIVATE ${MONOVBI_WARNINGS})
# build/monovbi, where the README and the tests expect it, and beside it the file that points
# the build tree's command at the source tree's data files (app/scenario/data_directory.hpp; not installed).
set_target_properties(monovbi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/monovbi-data-dir CONTENT "${PROJECT_SOURCE_DIR}\n")
