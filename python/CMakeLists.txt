# The Python module monovbi (docs/python.md): the package python/monovbi/ around the compiled
# _monovbi, both laid out in build/python/monovbi/, so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import monovbi"
# works from the repository root without installing anything.
set(MONOVBI_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "Where the Python package is laid out")

# The libraries are linked into the module too: position-independent code (the command and
# the tests are built from the same objects).
set_target_properties(monovbi_model monovbi_solvers monovbi_analysis monovbi_app PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(_monovbi MODULE module.cpp)
target_link_libraries(_monovbi PRIVATE monovbi_app monovbi_analysis fmt::fmt tomlplusplus::tomlplusplus)
target_compile_options(_monovbi PRIVATE ${MONOVBI_WARNINGS})
set_target_properties(_monovbi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MONOVBI_PYTHON_DIR}/monovbi)

# The pure-Python files, copied again whenever they change.
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/monovbi/*.py)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${MONOVBI_PYTHON_DIR}/monovbi/${name} COPYONLY)
endforeach()

if(MONOVBI_BUILD_TESTS)
  # Label python, and fast: the README's test command runs them. Each runs /usr/bin/python3
  # with the package on PYTHONPATH and the CLI it is compared with in MONOVBI.
  set(python_env "PYTHONPATH=${MONOVBI_PYTHON_DIR}" "MONOVBI=$<TARGET_FILE:monovbi>"
                 "MONOVBI_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test ${python_tests})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME Python.${name} COMMAND ${Python3_EXECUTABLE} ${test} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    # Exit 77: skipped (a test whose optional package, e.g. h5py, is missing).
    set_tests_properties(Python.${name} PROPERTIES LABELS "python;fast" ENVIRONMENT "${python_env}" TIMEOUT 300
                         SKIP_RETURN_CODE 77)
  endforeach()
  # The documented example, end to end: the main job and a short speed sweep, plotted.
  add_test(NAME Python.example_main_job
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/main_job.py
                   --out ${PROJECT_BINARY_DIR}/python-example --speeds 40 50 60 --sweep-duration 2
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Python.example_main_job PROPERTIES LABELS "python;fast" ENVIRONMENT "${python_env}" TIMEOUT 600)
endif()
