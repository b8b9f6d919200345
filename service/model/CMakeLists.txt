# granflow_model: the physics library (Eigen only: no DDS, no HDF5, no logging sinks).
file(GLOB MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(granflow_model STATIC ${MODEL_SOURCES})
target_include_directories(granflow_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(granflow_model PUBLIC Eigen3::Eigen)
