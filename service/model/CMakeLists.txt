# granflow_model: the physics library (Eigen only: no DDS, no HDF5, no logging sinks).
# Rooms: continuum/ (the elastoplastic grid solver), discrete/ (the particles
# and their relaxation), packing/ (generating and measuring packings); what
# both halves share (grid, scene, errors, timing, threads, the coupling) here.
file(GLOB MODEL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/continuum/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/discrete/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/packing/*.cc)
add_library(granflow_model STATIC ${MODEL_SOURCES})
target_include_directories(granflow_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(granflow_model PUBLIC Eigen3::Eigen)
# The packing generator promises the same bits for the same seed on every
# platform: no fused multiply-add contraction (aarch64 GCC contracts by default).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(packing/packing_generator.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
