# On-demand long runs of the stability suite (docs/stability.md): built with the
# tests, never registered with ctest.
add_executable(stress_random_boundaries stress_random_boundaries.cc)
target_include_directories(stress_random_boundaries PRIVATE ${CMAKE_SOURCE_DIR}/tests/physics)
target_link_libraries(stress_random_boundaries PRIVATE granflow_model CLI11::CLI11)
set_target_properties(stress_random_boundaries PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
