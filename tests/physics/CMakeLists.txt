# Physics verification of the continuum solver: each file one property
# (DESIGN.md §7: orders and invariants), each a ctest case that can fail.
file(GLOB PHYSICS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
# The DEM accuracy guard runs the real granflow binary (run + compare): one
# ctest case of its own, named as the issue that asked for it names it.
list(REMOVE_ITEM PHYSICS_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/test_dem_accuracy.cc)
add_executable(physics_dem_accuracy test_dem_accuracy.cc)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(physics_dem_accuracy PRIVATE granflow_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(physics_dem_accuracy PRIVATE GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GRANFLOW_BIN="$<TARGET_FILE:granflow>")
set_target_properties(physics_dem_accuracy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(physics_dem_accuracy granflow)
add_test(NAME physics_dem_accuracy COMMAND physics_dem_accuracy)
set_tests_properties(physics_dem_accuracy PROPERTIES LABELS physics TIMEOUT 300)

foreach(source ${PHYSICS_TESTS})
  get_filename_component(name ${source} NAME_WE)
  string(REPLACE "test_" "physics_" target ${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE granflow_model granflow_io GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${target} TEST_PREFIX "physics." DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics)
endforeach()
