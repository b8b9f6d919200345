# granflow_io: scene files (TOML) and HDF5 session files.
add_library(granflow_io STATIC
  scene_keys.cc
  scene_overrides.cc
  scene_file.cc
  scene_toml.cc
  quoted_string.cc
  text_lines.cc
  hdf5_errors.cc
  hdf5_abandon.cc
  packing_file.cc
  packing_cache.cc
  session_writer.cc
  session_writer_thread.cc
  session_reader.cc
  xdmf_sidecar.cc
  live_sidecar.cc
  checkpoint_file.cc
  write_journal.cc
  dem_reference.cc
  dem_comparison.cc)
target_include_directories(granflow_io PUBLIC ${CMAKE_SOURCE_DIR}/service)
target_link_libraries(granflow_io
  PUBLIC granflow_model tomlplusplus::tomlplusplus HDF5::HDF5 fmt::fmt Threads::Threads)
