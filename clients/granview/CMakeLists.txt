# granview: the browser dashboard (docs/granview.md). granview_lib holds
# everything but main(); the page (web/*) is compiled in from a header
# generated at build time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json 3 REQUIRED)

set(granview_web_files
  ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/web/granview.js
  ${CMAKE_CURRENT_SOURCE_DIR}/web/granview.css)
set(granview_web_header ${CMAKE_CURRENT_BINARY_DIR}/generated/granview_web_assets.hh)
add_custom_command(
  OUTPUT ${granview_web_header}
  COMMAND ${CMAKE_COMMAND} "-DINPUTS=${granview_web_files}" -DOUTPUT=${granview_web_header}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  DEPENDS ${granview_web_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  COMMENT "Embedding granview's page (web/*)"
  VERBATIM)

add_library(granview_lib STATIC
  command_line.cc
  event_board.cc
  frame_json.cc
  command_channel.cc
  command_request.cc
  status_history.cc
  unit_discovery.cc
  unit_feed.cc
  bridge.cc
  dashboard_server.cc
  web_assets.cc
  ${granview_web_header})
target_include_directories(granview_lib PUBLIC ${CMAKE_SOURCE_DIR}/clients PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(granview_lib PUBLIC granctl_lib granflow_dds PkgConfig::CPP_HTTPLIB nlohmann_json::nlohmann_json
  spdlog::spdlog CLI11::CLI11 fmt::fmt Threads::Threads)

add_executable(granview main.cc)
target_link_libraries(granview PRIVATE granview_lib)
