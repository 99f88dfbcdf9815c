include(GoogleTest)
find_package(GTest REQUIRED)

# Fast tests in tests/*.cpp (label "fast": the default). Slower validation cases in
# tests/slow/*.cpp (label "slow") are registered when MONOVBI_SLOW_TESTS is ON, as
# scripts/test.sh and CI do; plain `ctest` in a default build runs the fast subset.
file(GLOB fast_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB slow_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slow/*.cpp)

function(monovbi_test_executable name label)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE monovbi_app monovbi_model monovbi_solvers
                        GTest::gtest_main fmt::fmt)
  target_compile_definitions(${name} PRIVATE
    MONOVBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MONOVBI_BINARY="$<TARGET_FILE:monovbi>")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

monovbi_test_executable(monovbi_tests fast ${fast_sources})
if(slow_sources AND MONOVBI_SLOW_TESTS)
  monovbi_test_executable(monovbi_slow_tests slow ${slow_sources})
endif()

# The paper's studies, cut down (validation/jiaoxin/run_studies.sh --quick): the sweeps,
# the plots and the trend report run end to end.
if(MONOVBI_SLOW_TESTS)
  add_test(NAME JiaoxinStudies.QuickSubset
           COMMAND ${PROJECT_SOURCE_DIR}/validation/jiaoxin/run_studies.sh --quick ${PROJECT_BINARY_DIR}/studies-quick)
  set_tests_properties(JiaoxinStudies.QuickSubset PROPERTIES LABELS slow
                       ENVIRONMENT "MONOVBI=$<TARGET_FILE:monovbi>" FIXTURES_SETUP jiaoxin_studies_quick)
  # Its trend verdicts and their numbers against the expected ones (not only printed).
  add_test(NAME JiaoxinStudies.QuickVerdicts
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/validation/jiaoxin/check_verdicts.py
                   ${PROJECT_BINARY_DIR}/studies-quick/verdicts.json
                   ${PROJECT_SOURCE_DIR}/validation/jiaoxin/quick_verdicts.json)
  set_tests_properties(JiaoxinStudies.QuickVerdicts PROPERTIES LABELS slow FIXTURES_REQUIRED jiaoxin_studies_quick)
endif()

# The layers' include boundary (cmake/monovbi_layers.cmake): a file including solvers/ fails to
# compile in monovbi_model's include context and one including model/ in monovbi_solvers', for
# the missing header (not any other error); the legal includes compile. Each probe is an object
# library outside `all`, built by its test; one at a time, as they share the build tree.
function(monovbi_include_probe name layer)
  add_library(${name} OBJECT EXCLUDE_FROM_ALL include_boundary/${name}.cpp)
  target_include_directories(${name} PRIVATE $<TARGET_PROPERTY:${layer},INCLUDE_DIRECTORIES>)
  add_test(NAME IncludeBoundary.${name}
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --config $<CONFIG> --target ${name})
  set_tests_properties(IncludeBoundary.${name} PROPERTIES LABELS fast RESOURCE_LOCK monovbi_build_tree ${ARGN})
endfunction()
set(missing_header "(No such file or directory|file not found)")
monovbi_include_probe(model_includes_solvers monovbi_model
                      PASS_REGULAR_EXPRESSION "solvers/integrator\\.hpp.*${missing_header}")
monovbi_include_probe(solvers_includes_model monovbi_solvers
                      PASS_REGULAR_EXPRESSION "model/bridge/bridge\\.hpp.*${missing_header}")
monovbi_include_probe(model_legal monovbi_model)
monovbi_include_probe(solvers_legal monovbi_solvers)
# The rooms inside app/ and model/ (tests/include_boundary/check_rooms.py): what each sub-folder
# may include, checked on the sources themselves, and the check's own test on breaches of each kind.
add_test(NAME IncludeBoundary.Rooms
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/include_boundary/check_rooms.py ${PROJECT_SOURCE_DIR})
add_test(NAME IncludeBoundary.RoomCheckFindsBreaches
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/include_boundary/test_check_rooms.py)
set_tests_properties(IncludeBoundary.Rooms IncludeBoundary.RoomCheckFindsBreaches PROPERTIES LABELS fast)

# The installed package (tests/install_consumer/check_install.cmake): install, find_package from
# a program outside the tree, and the installed command run from elsewhere. About 40 s with a
# compile (label slow). Not in sanitized or fuzzing builds, whose libraries need their
# instrumentation's link flags.
if(MONOVBI_SLOW_TESTS AND NOT MONOVBI_SANITIZE AND NOT MONOVBI_FUZZ)
  add_test(NAME InstallTree.ConsumerAndCommand
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_tree -DGENERATOR=${CMAKE_GENERATOR}
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=$<CONFIG>
                   "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/check_install.cmake)
  set_tests_properties(InstallTree.ConsumerAndCommand PROPERTIES LABELS slow TIMEOUT 600 RESOURCE_LOCK monovbi_build_tree)
endif()

# No file of the source tree refers to a folder outside it (tests/check_no_outside_refs.cmake).
add_test(NAME SourceTree.NoOutsideReferences
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_outside_refs.cmake)
set_tests_properties(SourceTree.NoOutsideReferences PROPERTIES LABELS fast)

# Every timing quoted in the README and docs names its date and commit (scripts/check_dated_timings.py),
# and the check itself finds an undated one (tests/docs/test_dated_timings.py).
add_test(NAME Docs.TimingsCarryADateAndACommit
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_dated_timings.py ${PROJECT_SOURCE_DIR})
add_test(NAME Docs.TimingCheckFindsUndatedTimings
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_dated_timings.py)
set_tests_properties(Docs.TimingsCarryADateAndACommit Docs.TimingCheckFindsUndatedTimings PROPERTIES LABELS fast)
