# Benchmarks (run on demand, not under ctest): Google Benchmark.
find_package(benchmark REQUIRED)
add_executable(bench_continuum bench_continuum.cc)
target_link_libraries(bench_continuum PRIVATE granflow_io granflow_model benchmark::benchmark)
set_target_properties(bench_continuum PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_executable(bench_discrete bench_discrete.cc)
target_link_libraries(bench_discrete PRIVATE granflow_model benchmark::benchmark)
set_target_properties(bench_discrete PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_executable(bench_packing bench_packing.cc)
target_link_libraries(bench_packing PRIVATE granflow_model benchmark::benchmark)
set_target_properties(bench_packing PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_executable(bench_coupled bench_coupled.cc)
target_link_libraries(bench_coupled PRIVATE granflow_io granflow_model benchmark::benchmark)
set_target_properties(bench_coupled PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
# granflowd's DDS figures (FieldFrame latency and rate between two processes,
# the daemon's pace and idle CPU); run it inside deploy/netns-launch.
add_executable(bench_dds_frames bench_dds_frames.cc)
target_compile_definitions(bench_dds_frames PRIVATE
  GRANFLOWD_BIN="$<TARGET_FILE:granflowd>" GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(bench_dds_frames PRIVATE granflow_daemon granflow_test_support CLI11::CLI11)
add_dependencies(bench_dds_frames granflowd)
set_target_properties(bench_dds_frames PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
# The flowing zone's width (FWHM of -v_z) and discharge of a drained silo for
# any scene overrides (the figures of test_drainage_w40 off the defaults).
add_executable(drainage_widths drainage_widths.cc)
target_link_libraries(drainage_widths PRIVATE granflow_io granflow_model CLI11::CLI11)
set_target_properties(drainage_widths PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
# The shear band's width over a pushed plate's edge (FWHM of |dv_z/dx| at
# z = 5, 10, 20 d; docs/benchmarks.md, "push_seed: the shear band").
add_executable(push_band_widths push_band_widths.cc)
target_link_libraries(push_band_widths PRIVATE granflow_run granflow_io granflow_model CLI11::CLI11)
set_target_properties(push_band_widths PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
# granflowd's recorder closing a part of N frames: the session file's close and
# its XDMF sidecar, the time frames wait in the handoff (docs/benchmarks.md).
add_executable(bench_recorder_part_close bench_recorder_part_close.cc)
target_link_libraries(bench_recorder_part_close PRIVATE granflow_daemon CLI11::CLI11)
set_target_properties(bench_recorder_part_close PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
