# granflow tests, all under ctest with GoogleTest:
#   unit/         fast tests of single parts (scene files, session writer, CLI pieces)
#   integration/  the real build/bin/granflow run as a child process
#   physics/      verification of the continuum model (built when present)
#   stress/       long stability runs, built but run on demand (docs/stability.md)
include(GoogleTest)

# The tests' Python is Debian's: h5py and ParaView come as Debian packages
# (deploy/install-deps.sh), which a python3 ahead of it on the PATH (pyenv's,
# a venv's) lacks. -DPython3_EXECUTABLE=... still chooses another.
if(NOT DEFINED CACHE{Python3_EXECUTABLE} AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "python3 of the tests (needs h5py)")
endif()

add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(integration)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/physics/CMakeLists.txt)
  add_subdirectory(physics)
endif()
add_subdirectory(stress)
if(GRANFLOW_BUILD_BENCH)
  add_subdirectory(bench)
endif()
