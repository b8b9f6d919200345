# granreplay: replays recorded sessions onto the live topics, and summarises
# them (docs/granreplay.md). granreplay_lib holds everything but main().
add_library(granreplay_lib STATIC
  recording.cc
  playlist.cc
  replay_samples.cc
  replay_options.cc
  terminal_keys.cc
  player.cc
  session_info.cc)
target_include_directories(granreplay_lib PUBLIC ${CMAKE_SOURCE_DIR}/clients)
# granflow_daemon for seconds_per_tau (daemon_options), the one conversion of tau to seconds.
target_link_libraries(granreplay_lib PUBLIC granflow_dds granflow_daemon CLI11::CLI11 fmt::fmt)

add_executable(granreplay main.cc)
target_link_libraries(granreplay PRIVATE granreplay_lib)
