cmake_minimum_required(VERSION 3.25)
project(monovbi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MONOVBI_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(MONOVBI_BUILD_TESTS "Build the unit and validation tests" ON)
option(MONOVBI_SLOW_TESTS "Register the slower validation tests (label slow)" OFF)
option(MONOVBI_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(MONOVBI_FUZZ "Build the libFuzzer targets in fuzz/ (clang; ASan and UBSan)" OFF)
option(MONOVBI_PYTHON "Build the Python module monovbi when pybind11 is found (docs/python.md)" ON)
# Unity builds (several sources compiled as one): for the instrumented trees of scripts/test.sh
# and scripts/fuzz.sh, whose compile time is mostly the same third-party headers parsed again
# in every source. The Release tree keeps one object per source, as a contributor edits them.
option(MONOVBI_UNITY "Compile the libraries and tests in unity batches (the sanitizer and fuzzing trees)" OFF)
set(MONOVBI_UNITY_BATCH 8 CACHE STRING "Sources per unity batch when MONOVBI_UNITY is ON")

if(MONOVBI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(MONOVBI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MONOVBI_FUZZ needs clang: -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Every library instrumented for coverage; the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS idas arkode nvecserial sunmatrixsparse sunlinsolklu)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# Spectra 1.0 (header-only): the shift-invert Lanczos eigensolver of the bridge modes.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h REQUIRED)

# The Python module (python/): for /usr/bin/python3, and not in the sanitizer or fuzzing builds
# (an instrumented module cannot be loaded into an uninstrumented interpreter).
if(MONOVBI_PYTHON AND NOT MONOVBI_SANITIZE AND NOT MONOVBI_FUZZ)
  if(EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(NOT pybind11_FOUND)
    message(STATUS "pybind11 or the Python headers not found: the Python module is not built")
  endif()
endif()

set(MONOVBI_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

include(cmake/monovbi_layers.cmake)
add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(solvers)
add_subdirectory(analysis)
add_subdirectory(app)
# The programs behind docs/validation.md's tables: no test runs them, so the instrumented
# trees do not build them.
if(NOT MONOVBI_SANITIZE AND NOT MONOVBI_FUZZ)
  add_subdirectory(validation)
endif()
# `cmake --install build --prefix P` and find_package(monovbi) (docs/install.md).
include(cmake/monovbi_package.cmake)

if(MONOVBI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(pybind11_FOUND)
  add_subdirectory(python)
endif()
if(MONOVBI_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(MONOVBI_FUZZ)
  add_subdirectory(fuzz)
endif()
if(MONOVBI_UNITY)
  foreach(target monovbi_model monovbi_solvers monovbi_analysis monovbi_app monovbi_tests)
    if(TARGET ${target})
      set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${MONOVBI_UNITY_BATCH})
    endif()
  endforeach()
endif()
