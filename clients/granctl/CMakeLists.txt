# granctl: the operator's command-line tool (docs/granctl.md). granctl_lib
# holds everything but main().
add_library(granctl_lib STATIC
  command_line.cc
  connection.cc
  command_client.cc
  report.cc
  json_object.cc
  field_slice.cc
  heat_map.cc
  watch_view.cc)
target_include_directories(granctl_lib PUBLIC ${CMAKE_SOURCE_DIR}/clients)
target_link_libraries(granctl_lib PUBLIC granflow_dds CLI11::CLI11 fmt::fmt)

add_executable(granctl main.cc)
target_link_libraries(granctl PRIVATE granctl_lib)
