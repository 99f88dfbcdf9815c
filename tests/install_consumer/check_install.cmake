# The installed package end to end (cmake -P; tests/CMakeLists.txt, InstallTree.ConsumerAndCommand):
# installs BUILD_DIR into a prefix, moves the prefix elsewhere (nothing may point back at the
# build or the source tree), builds tests/install_consumer against it with find_package(monovbi)
# and runs it, then runs the installed command from another working directory on an installed
# scenario and on `validate`'s analytical cases, whose scenarios it finds in share/monovbi.
#
# -D arguments: BUILD_DIR, SOURCE_DIR, WORK_DIR, GENERATOR, CXX_COMPILER, BUILD_TYPE, and
# LAUNCHER (may be empty).

function(run_checked)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "WORKING_DIRECTORY;OUTPUT" "COMMAND")
  if(NOT arg_WORKING_DIRECTORY)
    set(arg_WORKING_DIRECTORY ${WORK_DIR})
  endif()
  execute_process(COMMAND ${arg_COMMAND} WORKING_DIRECTORY ${arg_WORKING_DIRECTORY}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(JOIN " " line ${arg_COMMAND})
    message(FATAL_ERROR "failed (${rc}): ${line}\n${out}\n${err}")
  endif()
  if(arg_OUTPUT)
    set(${arg_OUTPUT} "${out}" PARENT_SCOPE)
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/elsewhere)
run_checked(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/installed)
file(RENAME ${WORK_DIR}/installed ${WORK_DIR}/moved)
set(prefix ${WORK_DIR}/moved)

foreach(file bin/monovbi lib/cmake/monovbi/monovbiConfig.cmake lib/cmake/monovbi/monovbiConfigVersion.cmake
             include/monovbi/core/second_order_system.hpp include/monovbi/model/coupled_system.hpp
             include/monovbi/solvers/integrator.hpp include/monovbi/app/run/simulation.hpp
             share/monovbi/scenarios/yang-yau.toml share/monovbi/scripts/plot_irregularity.py
             share/monovbi/validation/example.toml share/doc/monovbi/install.md)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
if(EXISTS ${prefix}/bin/monovbi-data-dir)
  message(FATAL_ERROR "the build tree's monovbi-data-dir was installed")
endif()

# The consumer, configured and built against the moved prefix only.
set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run_checked(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install_consumer -B ${WORK_DIR}/consumer
                    -G ${GENERATOR} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
                    ${launcher} -DCMAKE_PREFIX_PATH=${prefix})
run_checked(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run_checked(COMMAND ${WORK_DIR}/consumer/consumer ${prefix}/share/monovbi/scenarios/yang-yau.toml
            OUTPUT consumer_out)
# Yang & Yau's peak mid-span deflection, 2.408 mm (docs/validation.md).
if(NOT consumer_out MATCHES "span1\\.mid\\.uz peak 2\\.4[0-9]+ mm")
  message(FATAL_ERROR "consumer: unexpected output: ${consumer_out}")
endif()
message(STATUS "consumer: ${consumer_out}")

# The installed command, run from a directory of its own.
run_checked(COMMAND ${prefix}/bin/monovbi run ${prefix}/share/monovbi/scenarios/yang-yau.toml --out run --quiet
            WORKING_DIRECTORY ${WORK_DIR}/elsewhere)
if(NOT EXISTS ${WORK_DIR}/elsewhere/run/history.csv)
  message(FATAL_ERROR "monovbi run wrote no run/history.csv")
endif()
run_checked(COMMAND ${prefix}/bin/monovbi validate --no-plot --out validate
            WORKING_DIRECTORY ${WORK_DIR}/elsewhere OUTPUT validate_out)
if(NOT EXISTS ${WORK_DIR}/elsewhere/validate/validation.csv)
  message(FATAL_ERROR "monovbi validate wrote no validate/validation.csv:\n${validate_out}")
endif()
message(STATUS "installed monovbi: run and validate passed")
