# The DDS contract: C++ types generated from granflow.idl by fastddsgen at build
# time (into the build tree; never committed), as the library granflow_idl.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(GRANFLOW_IDL ${CMAKE_CURRENT_SOURCE_DIR}/granflow.idl)
set(IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(IDL_SOURCES
  ${IDL_OUT}/granflow.cxx ${IDL_OUT}/granflow.h
  ${IDL_OUT}/granflowPubSubTypes.cxx ${IDL_OUT}/granflowPubSubTypes.h)

add_custom_command(
  OUTPUT ${IDL_SOURCES}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${IDL_OUT} ${IDL_OUT}/tmp
  COMMAND ${FASTDDSGEN} -replace -d ${IDL_OUT} -t ${IDL_OUT}/tmp ${GRANFLOW_IDL}
  DEPENDS ${GRANFLOW_IDL}
  COMMENT "fastddsgen granflow.idl"
  VERBATIM)

add_library(granflow_idl STATIC ${IDL_SOURCES})
# Generated code is not ours to warn about.
target_compile_options(granflow_idl PRIVATE -w)
target_include_directories(granflow_idl SYSTEM PUBLIC ${IDL_OUT})
target_link_libraries(granflow_idl PUBLIC fastrtps fastcdr)
set_target_properties(granflow_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
