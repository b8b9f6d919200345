# granflow_run: running a scene, shared by the batch runner (granflow run) and
# the daemon (granflowd): RunModel (scene or checkpoint -> stepping model ->
# frames), checkpoints, logging set-up and the --threads option.
add_library(granflow_run STATIC
  logging.cc
  run_model.cc
  threads_option.cc
  checkpoints.cc)
target_include_directories(granflow_run PUBLIC ${CMAKE_SOURCE_DIR}/service)
target_link_libraries(granflow_run PUBLIC granflow_io granflow_model spdlog::spdlog CLI11::CLI11 fmt::fmt)
