# granflowd: the service (docs/daemon.md). granflow_daemon holds everything
# but main().
add_library(granflow_daemon STATIC
  daemon_options.cc
  pacer.cc
  session_recorder.cc
  service_notifier.cc
  daemon_metrics.cc
  latest_checkpoint.cc
  daemon.cc)
target_include_directories(granflow_daemon PUBLIC ${CMAKE_SOURCE_DIR}/service)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)  # sd_notify (Debian libsystemd-dev)
find_package(prometheus-cpp REQUIRED)  # --metrics (Debian prometheus-cpp-dev)
target_link_libraries(granflow_daemon PUBLIC granflow_run granflow_dds Threads::Threads prometheus-cpp::pull
  PRIVATE PkgConfig::LIBSYSTEMD)
target_compile_definitions(granflow_daemon PRIVATE GRANFLOW_VERSION="${PROJECT_VERSION}")

add_executable(granflowd main.cc)
target_compile_definitions(granflowd PRIVATE GRANFLOW_VERSION="${PROJECT_VERSION}")
target_link_libraries(granflowd PRIVATE granflow_daemon)
