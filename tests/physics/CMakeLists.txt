# Physics verification of the continuum solver: each file one property
# (DESIGN.md §7: orders and invariants), each a ctest case that can fail.
file(GLOB PHYSICS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
foreach(source ${PHYSICS_TESTS})
  get_filename_component(name ${source} NAME_WE)
  string(REPLACE "test_" "physics_" target ${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE granflow_model granflow_io GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${target} TEST_PREFIX "physics." DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics)
endforeach()
