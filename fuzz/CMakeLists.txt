# libFuzzer targets for the input readers (docs/reliability.md). Built only with
# -DMONOVBI_FUZZ=ON and clang (scripts/fuzz.sh configures build-fuzz/ so).
function(monovbi_fuzz_target name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE monovbi_app monovbi_model fmt::fmt)
  target_compile_definitions(${name} PRIVATE MONOVBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

monovbi_fuzz_target(fuzz_scenario fuzz_scenario.cpp)
monovbi_fuzz_target(fuzz_sweep fuzz_sweep.cpp)
monovbi_fuzz_target(fuzz_measured_history fuzz_measured.cpp)
monovbi_fuzz_target(fuzz_peak_table fuzz_measured.cpp)
monovbi_fuzz_target(fuzz_validation fuzz_validation.cpp)
monovbi_fuzz_target(fuzz_profile fuzz_profile.cpp)
monovbi_fuzz_target(fuzz_spectrum_table fuzz_spectrum_table.cpp)
monovbi_fuzz_target(fuzz_foreign_history fuzz_foreign_history.cpp)
