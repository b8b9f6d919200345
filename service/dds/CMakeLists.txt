# granflow_dds: Fast DDS participant with loopback-first transports, topic
# names and QoS (DESIGN.md §4), stale shared-memory cleanup, and the
# conversion between the IDL types and the model. The daemon and the clients
# link it.
add_library(granflow_dds STATIC
  transport_config.cc
  topic_names.cc
  topic_qos.cc
  participant.cc
  shm_cleanup.cc
  seq_history.cc
  command_validation.cc
  field_frame_builder.cc
  reply_readers.cc)
target_include_directories(granflow_dds PUBLIC ${CMAKE_SOURCE_DIR}/service)
target_link_libraries(granflow_dds PUBLIC granflow_idl granflow_io granflow_model fastrtps fastcdr tomlplusplus::tomlplusplus fmt::fmt)
