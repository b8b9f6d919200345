# granflow_dds: Fast DDS participant with loopback-first transports, topic
# names and QoS (DESIGN.md §4), DDS-Security files (OpenSSL checks them first),
# stale shared-memory cleanup, and the
# conversion between the IDL types and the model. The daemon and the clients
# link it.
find_package(OpenSSL REQUIRED)  # Debian libssl-dev
add_library(granflow_dds STATIC
  transport_config.cc
  security_files.cc
  topic_names.cc
  topic_qos.cc
  participant.cc
  shm_cleanup.cc
  seq_history.cc
  command_validation.cc
  field_frame_builder.cc
  reply_readers.cc)
target_include_directories(granflow_dds PUBLIC ${CMAKE_SOURCE_DIR}/service)
target_link_libraries(granflow_dds PUBLIC granflow_idl granflow_io granflow_model fastrtps fastcdr
  OpenSSL::Crypto tomlplusplus::tomlplusplus fmt::fmt)
