# Integration tests: the real granflow binary as a child process.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_executable(granflow_integration_tests cli_test.cc coupled_run_test.cc compare_test.cc)
target_compile_definitions(granflow_integration_tests PRIVATE
  GRANFLOW_BIN="$<TARGET_FILE:granflow>"
  GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PYTHON3="${Python3_EXECUTABLE}")
target_link_libraries(granflow_integration_tests PRIVATE granflow_io granflow_test_support GTest::gtest_main)
add_dependencies(granflow_integration_tests granflow)
gtest_discover_tests(granflow_integration_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120 LABELS integration)

# DDS tests: real participants in separate processes, every one inside a
# private network namespace (deploy/netns-launch runs the test binary,
# for discovery and for each case).
add_executable(dds_frame_source ${CMAKE_SOURCE_DIR}/tests/support/dds_frame_source.cc)
target_link_libraries(dds_frame_source PRIVATE granflow_dds)
add_executable(granflow_dds_tests dds_transport_test.cc)
target_compile_definitions(granflow_dds_tests PRIVATE DDS_FRAME_SOURCE="$<TARGET_FILE:dds_frame_source>")
target_link_libraries(granflow_dds_tests PRIVATE granflow_dds granflow_model granflow_test_support GTest::gtest_main)
add_dependencies(granflow_dds_tests dds_frame_source)
set_target_properties(granflow_dds_tests PROPERTIES
  CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/deploy/netns-launch)
gtest_discover_tests(granflow_dds_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120 LABELS "integration;dds")
