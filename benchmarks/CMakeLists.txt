# Google Benchmark micro-benchmarks and the work–precision driver (see docs/benchmarks.md).
#
# bench_assembly   Google Benchmark: constructing the curved viaduct (1–100 spans) and
#                  Bridge::interpolate() per call.
# assembly_memory  one construction size per process: time and peak RSS for
#                  run_assembly_scaling.sh, which writes results/assembly_scaling.csv.
find_package(benchmark REQUIRED)

add_executable(bench_assembly bench_assembly.cpp)
target_include_directories(bench_assembly PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_assembly PRIVATE monovbi_model fmt::fmt benchmark::benchmark)
target_compile_options(bench_assembly PRIVATE ${MONOVBI_WARNINGS})

add_executable(assembly_memory assembly_memory.cpp)
target_include_directories(assembly_memory PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(assembly_memory PRIVATE monovbi_model)
target_compile_options(assembly_memory PRIVATE ${MONOVBI_WARNINGS})

# bench_irregularity  Google Benchmark: the residual of the default run with and without
#                     track irregularity (its cost under all 80 tyres), and the tangent.
add_executable(bench_irregularity bench_irregularity.cpp)
target_include_directories(bench_irregularity PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_irregularity PRIVATE monovbi_app benchmark::benchmark)
target_compile_definitions(bench_irregularity PRIVATE MONOVBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_irregularity PRIVATE ${MONOVBI_WARNINGS})

# bench_coupled  Google Benchmark: one step's pieces on the default scenario (1 and 4 cars;
#                4 cars on 30 and 100 spans): residual, tangent, tyre forces, switching
#                functions, KLU analysis, factorization and solve of the Newton matrix.
add_executable(bench_coupled bench_coupled.cpp)
target_include_directories(bench_coupled PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_coupled PRIVATE monovbi_app benchmark::benchmark)
target_compile_definitions(bench_coupled PRIVATE MONOVBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_coupled PRIVATE ${MONOVBI_WARNINGS})
