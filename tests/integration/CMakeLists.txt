# Integration tests: the real granflow binary as a child process.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# ParaView's pvpython (Debian's paraview + python3-paraview) loads the XDMF
# sidecar in xdmf_test.cc; without it that test fails and says so.
find_program(PVPYTHON_EXECUTABLE pvpython)
if(NOT PVPYTHON_EXECUTABLE)
  message(WARNING "pvpython not found: the XDMF reader test will fail (deploy/install-deps.sh installs paraview)")
  set(PVPYTHON_EXECUTABLE "")
endif()
add_executable(granflow_integration_tests cli_test.cc coupled_run_test.cc compare_test.cc plot_test.cc
  hostile_inputs_test.cc xdmf_test.cc checkpoint_test.cc)
target_compile_definitions(granflow_integration_tests PRIVATE
  GRANFLOW_BIN="$<TARGET_FILE:granflow>"
  GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PYTHON3="${Python3_EXECUTABLE}"
  PVPYTHON="${PVPYTHON_EXECUTABLE}")
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json REQUIRED)
target_link_libraries(granflow_integration_tests PRIVATE granflow_cli granflow_io granflow_test_support
  GTest::gtest_main PkgConfig::CAIRO)
add_dependencies(granflow_integration_tests granflow)
gtest_discover_tests(granflow_integration_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120 LABELS integration)

# DDS tests: real participants in separate processes, every one inside a
# private network namespace (deploy/netns-launch runs the test binary,
# for discovery and for each case).
add_executable(dds_frame_source ${CMAKE_SOURCE_DIR}/tests/support/dds_frame_source.cc)
target_link_libraries(dds_frame_source PRIVATE granflow_dds)
add_executable(granflow_dds_tests dds_transport_test.cc)
target_compile_definitions(granflow_dds_tests PRIVATE DDS_FRAME_SOURCE="$<TARGET_FILE:dds_frame_source>")
target_link_libraries(granflow_dds_tests PRIVATE granflow_dds granflow_model granflow_test_support GTest::gtest_main)
add_dependencies(granflow_dds_tests dds_frame_source)
set_target_properties(granflow_dds_tests PROPERTIES
  CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/deploy/netns-launch)
gtest_discover_tests(granflow_dds_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120 LABELS "integration;dds")

# granflowd with an in-test client (daemon_client.hh): commands, late joiners,
# units, failure; and, serially (they time things), pacing, signals, idle CPU
# and stale shared memory. Each in a private network namespace.
foreach(suite commands timing recording systemd)
  add_executable(granflow_daemon_${suite}_tests daemon_${suite}_test.cc)
  target_compile_definitions(granflow_daemon_${suite}_tests PRIVATE
    GRANFLOWD_BIN="$<TARGET_FILE:granflowd>"
    GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(granflow_daemon_${suite}_tests PRIVATE granflow_dds granflow_test_support GTest::gtest_main)
  add_dependencies(granflow_daemon_${suite}_tests granflowd)
  set_target_properties(granflow_daemon_${suite}_tests PROPERTIES
    CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/deploy/netns-launch)
endforeach()
gtest_discover_tests(granflow_daemon_commands_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES TIMEOUT 120 LABELS "integration;dds")
# The recording's XDMF sidecars against write_xdmf_sidecar() on the closed parts.
target_link_libraries(granflow_daemon_recording_tests PRIVATE granflow_io)
gtest_discover_tests(granflow_daemon_recording_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES TIMEOUT 120 LABELS "integration;dds")
# systemd: the unit file (systemd-analyze), sd_notify and the watchdog (it times pings: serially), --restore-latest.
gtest_discover_tests(granflow_daemon_systemd_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE LABELS "integration;dds")
gtest_discover_tests(granflow_daemon_timing_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE LABELS "integration;dds")

# A test binary that runs granflowd and granctl as child processes, in a
# private network namespace (deploy/netns-launch), serially (issue 13's
# tests: they load both cores or bind fixed loopback ports).
function(granflow_serial_daemon_tests name source timeout)
  add_executable(${name} ${source})
  target_compile_definitions(${name} PRIVATE
    GRANFLOWD_BIN="$<TARGET_FILE:granflowd>"
    GRANCTL_BIN="$<TARGET_FILE:granctl>"
    GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARGN} granflow_test_support GTest::gtest_main)
  add_dependencies(${name} granflowd granctl)
  set_target_properties(${name} PROPERTIES CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/deploy/netns-launch)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES TIMEOUT ${timeout} RUN_SERIAL TRUE LABELS "integration;dds")
endfunction()

# The command path under attack: a hostile flood through real DDS to a
# recording granflowd. 5000 commands here; the 1e5 run on demand
# (GRANFLOW_FUZZ_COMMANDS, the file's head).
granflow_serial_daemon_tests(granflow_command_fuzz_tests command_fuzz_test.cc 400 granflow_dds)
# granflowd --metrics scraped by the real Prometheus server (Debian's
# prometheus), a granctl command counted.
granflow_serial_daemon_tests(granflow_daemon_metrics_tests daemon_metrics_test.cc 120
  PkgConfig::CPP_HTTPLIB nlohmann_json::nlohmann_json fmt::fmt)

# DDS-Security (issue 13, item 1): granflowd secured by a PKI from
# deploy/pki/make-pki.sh, granctl as operator, viewer and without
# certificates; bad files; a tcpdump capture on lo (Debian's tcpdump).
find_package(OpenSSL REQUIRED)
add_executable(granflow_dds_security_tests dds_security_test.cc)
target_compile_definitions(granflow_dds_security_tests PRIVATE
  GRANFLOWD_BIN="$<TARGET_FILE:granflowd>"
  GRANCTL_BIN="$<TARGET_FILE:granctl>"
  GRANVIEW_BIN="$<TARGET_FILE:granview>"
  GRANREPLAY_BIN="$<TARGET_FILE:granreplay>"
  GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(granflow_dds_security_tests PRIVATE granflow_dds granflow_test_support OpenSSL::Crypto
  PkgConfig::CPP_HTTPLIB GTest::gtest_main)
add_dependencies(granflow_dds_security_tests granflowd granctl granview granreplay)
set_target_properties(granflow_dds_security_tests PROPERTIES
  CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/deploy/netns-launch)
gtest_discover_tests(granflow_dds_security_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE LABELS "integration;dds")

# granflowd restored from a checkpoint that `granflow run` wrote (issue 6).
add_executable(granflow_daemon_checkpoint_tests daemon_checkpoint_test.cc)
target_compile_definitions(granflow_daemon_checkpoint_tests PRIVATE
  GRANFLOWD_BIN="$<TARGET_FILE:granflowd>"
  GRANFLOW_BIN="$<TARGET_FILE:granflow>"
  GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(granflow_daemon_checkpoint_tests PRIVATE granflow_io granflow_dds granflow_test_support
  GTest::gtest_main)
add_dependencies(granflow_daemon_checkpoint_tests granflowd granflow)
set_target_properties(granflow_daemon_checkpoint_tests PROPERTIES
  CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/deploy/netns-launch)
gtest_discover_tests(granflow_daemon_checkpoint_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES TIMEOUT 120 LABELS "integration;dds")

# granctl as a real child process, against an in-test fake daemon (DDS
# responder in the test process), and against the real granflowd (serially:
# it runs a daemon and times waits). Each in a private network namespace.
foreach(suite fake daemon)
  add_executable(granctl_${suite}_tests granctl_${suite}_test.cc)
  target_compile_definitions(granctl_${suite}_tests PRIVATE
    GRANCTL_BIN="$<TARGET_FILE:granctl>"
    GRANFLOWD_BIN="$<TARGET_FILE:granflowd>"
    GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    PYTHON3="${Python3_EXECUTABLE}")
  target_link_libraries(granctl_${suite}_tests PRIVATE granflow_dds granflow_test_support GTest::gtest_main)
  add_dependencies(granctl_${suite}_tests granctl granflowd)
  set_target_properties(granctl_${suite}_tests PROPERTIES
    CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/deploy/netns-launch)
endforeach()
gtest_discover_tests(granctl_fake_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120 LABELS "integration;dds")
gtest_discover_tests(granctl_daemon_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE LABELS "integration;dds")

# granreplay as a real child process (with granflow run making its sessions,
# granctl controlling and reading it, and an in-test subscriber), serially:
# it times frames. In a private network namespace.
# make_v2_session.py needs h5py (Debian's python3-h5py): the first python3
# that imports it (a python3 ahead of Debian's on the PATH, e.g. pyenv's, may not).
set(H5PY_PYTHON3 "")
foreach(candidate ${Python3_EXECUTABLE} /usr/bin/python3)
  if(NOT H5PY_PYTHON3)
    execute_process(COMMAND ${candidate} -c "import h5py" RESULT_VARIABLE h5py_rc OUTPUT_QUIET ERROR_QUIET)
    if(h5py_rc EQUAL 0)
      set(H5PY_PYTHON3 ${candidate})
    endif()
  endif()
endforeach()
if(NOT H5PY_PYTHON3)
  message(FATAL_ERROR "no python3 with h5py (install python3-h5py: deploy/install-deps.sh)")
endif()
add_executable(granreplay_tests granreplay_test.cc)
target_compile_definitions(granreplay_tests PRIVATE
  GRANREPLAY_BIN="$<TARGET_FILE:granreplay>"
  GRANCTL_BIN="$<TARGET_FILE:granctl>"
  GRANFLOW_BIN="$<TARGET_FILE:granflow>"
  GRANFLOWD_BIN="$<TARGET_FILE:granflowd>"
  GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PYTHON3="${H5PY_PYTHON3}")
target_link_libraries(granreplay_tests PRIVATE granflow_dds granflow_test_support GTest::gtest_main)
add_dependencies(granreplay_tests granreplay granctl granflow granflowd)
set_target_properties(granreplay_tests PROPERTIES
  CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/deploy/netns-launch)
gtest_discover_tests(granreplay_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE LABELS "integration;dds")

# granview's HTTP side: granview as a child process, an HTTP client and a fake
# daemon in the test (hostile requests, --read-only, decimation, a stalled
# stream, command acks). In a private network namespace.
add_executable(granview_server_tests granview_server_test.cc)
target_compile_definitions(granview_server_tests PRIVATE GRANVIEW_BIN="$<TARGET_FILE:granview>")
target_link_libraries(granview_server_tests PRIVATE granflow_dds granflow_test_support PkgConfig::CPP_HTTPLIB
  GTest::gtest_main)
add_dependencies(granview_server_tests granview)
set_target_properties(granview_server_tests PROPERTIES
  CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/deploy/netns-launch)
gtest_discover_tests(granview_server_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120 LABELS "integration;dds")

# granview in a real browser: headless Debian chromium driven over WebDriver
# (python3-selenium, chromedriver) against granview and a live granflowd, all
# inside one private network namespace (the script starts them). Saves
# build/test-artifacts/granview.png. Domain 194 (tests/support/dds_domains.hh).
# dds_frame_dump is the test's own reader of the FieldFrames the daemon
# publishes (the values the page's pixels are checked against).
add_executable(dds_frame_dump ${CMAKE_SOURCE_DIR}/tests/support/dds_frame_dump.cc)
target_link_libraries(dds_frame_dump PRIVATE granflow_dds fmt::fmt)
set(GRANVIEW_BROWSER_PYTHON /usr/bin/python3 CACHE FILEPATH
  "Python that has selenium (Debian's python3-selenium) for the granview browser test")
add_test(NAME granview_browser
  COMMAND ${CMAKE_SOURCE_DIR}/deploy/netns-launch ${GRANVIEW_BROWSER_PYTHON}
          ${CMAKE_CURRENT_SOURCE_DIR}/granview_browser_test.py
          --granview $<TARGET_FILE:granview> --granflowd $<TARGET_FILE:granflowd> --granctl $<TARGET_FILE:granctl>
          --frame-dump $<TARGET_FILE:dds_frame_dump>
          --scene ${CMAKE_SOURCE_DIR}/config/tests/silo_small.toml --domain 194
          --artifacts ${CMAKE_BINARY_DIR}/test-artifacts)
set_tests_properties(granview_browser PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE LABELS "integration;dds;browser")
