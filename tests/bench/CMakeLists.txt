# Benchmarks (run on demand, not under ctest): Google Benchmark.
find_package(benchmark REQUIRED)
add_executable(bench_continuum bench_continuum.cc)
target_link_libraries(bench_continuum PRIVATE granflow_io granflow_model benchmark::benchmark)
set_target_properties(bench_continuum PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_executable(bench_discrete bench_discrete.cc)
target_link_libraries(bench_discrete PRIVATE granflow_model benchmark::benchmark)
set_target_properties(bench_discrete PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
