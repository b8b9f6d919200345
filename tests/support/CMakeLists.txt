# granflow_test_support: temp dirs, child processes, HDF5 reading for the tests.
add_library(granflow_test_support STATIC temp_dir.cc process.cc child_process.cc forked.cc h5_read.cc h5_contents.cc
  write_journal_reader.cc)
target_include_directories(granflow_test_support PUBLIC ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(granflow_test_support PUBLIC HDF5::HDF5)
