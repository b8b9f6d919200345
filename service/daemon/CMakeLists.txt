# granflowd: the service (docs/daemon.md). granflow_daemon holds everything
# but main().
add_library(granflow_daemon STATIC
  daemon_options.cc
  pacer.cc
  session_recorder.cc
  daemon.cc)
target_include_directories(granflow_daemon PUBLIC ${CMAKE_SOURCE_DIR}/service)
target_link_libraries(granflow_daemon PUBLIC granflow_cli granflow_dds Threads::Threads)
target_compile_definitions(granflow_daemon PRIVATE GRANFLOW_VERSION="${PROJECT_VERSION}")

add_executable(granflowd main.cc)
target_compile_definitions(granflowd PRIVATE GRANFLOW_VERSION="${PROJECT_VERSION}")
target_link_libraries(granflowd PRIVATE granflow_daemon)
