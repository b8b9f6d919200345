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
