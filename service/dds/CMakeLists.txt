# granflow_dds: Fast DDS participant with loopback-first transports, topic
# names and QoS (DESIGN.md §4). The daemon and the clients link it.
add_library(granflow_dds STATIC
  transport_config.cc
  topic_names.cc
  topic_qos.cc
  participant.cc)
target_include_directories(granflow_dds PUBLIC ${CMAKE_SOURCE_DIR}/service)
target_link_libraries(granflow_dds PUBLIC granflow_idl fastrtps fastcdr tomlplusplus::tomlplusplus fmt::fmt)
