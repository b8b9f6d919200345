# Unit tests: fast, no child processes except python3 as an independent JSON reader.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_executable(granflow_unit_tests
  scene_validation_test.cc
  scene_overrides_test.cc
  scene_round_trip_test.cc
  session_writer_test.cc
  progress_test.cc
  summary_json_test.cc
  packing_file_test.cc
  packing_cache_test.cc
  dem_reference_test.cc
  dem_comparison_test.cc
  field_frame_builder_test.cc
  double_pair_test.cc
  command_validation_test.cc
  shm_cleanup_test.cc
  worker_pool_test.cc
  plane_fold_test.cc
  equilibrium_damping_test.cc
  hdf5_abandon_test.cc)
target_compile_definitions(granflow_unit_tests PRIVATE
  GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PYTHON3="${Python3_EXECUTABLE}")
target_link_libraries(granflow_unit_tests PRIVATE granflow_cli granflow_dds granflow_io granflow_test_support GTest::gtest_main)
gtest_discover_tests(granflow_unit_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 60 LABELS unit)
