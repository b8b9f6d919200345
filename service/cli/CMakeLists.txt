# granflow: the headless batch runner. granflow_cli holds everything but main()
# so the unit tests can reach the progress and summary code.
add_library(granflow_cli STATIC
  progress.cc
  summary_json.cc
  boundary_schedule.cc
  run_command.cc
  scene_command.cc
  compare_command.cc
  plot_fields.cc
  plot_render.cc
  plot_command.cc
  xdmf_command.cc)
target_include_directories(granflow_cli PUBLIC ${CMAKE_SOURCE_DIR}/service)
target_compile_definitions(granflow_cli PRIVATE GRANFLOW_VERSION="${PROJECT_VERSION}")
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(granflow_cli PUBLIC granflow_run spdlog::spdlog CLI11::CLI11 fmt::fmt
  PRIVATE PkgConfig::CAIRO)

add_executable(granflow main.cc)
target_compile_definitions(granflow PRIVATE GRANFLOW_VERSION="${PROJECT_VERSION}")
target_link_libraries(granflow PRIVATE granflow_cli)
