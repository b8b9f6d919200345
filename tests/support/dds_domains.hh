// The DDS domain id of every test that opens a participant. Shared memory is
// shared across network namespaces, so tests that ctest runs in parallel
// must not share a domain: each gets its own number here.
#pragma once

namespace granflow::test::dds_domain {

inline constexpr int transport_frames = 101;
inline constexpr int transport_profiles = 102;
inline constexpr int transport_reply_readers = 103;

// granflowd (tests/integration/daemon_*_test.cc, tests/bench/bench_dds_frames.cc)
inline constexpr int daemon_commands = 110;
inline constexpr int daemon_late_joiner = 111;
inline constexpr int daemon_units = 112;
inline constexpr int daemon_failure = 113;
inline constexpr int daemon_pacing = 114;
inline constexpr int daemon_signals = 115;
inline constexpr int daemon_idle = 116;
inline constexpr int daemon_shm = 117;
inline constexpr int daemon_killed_client = 118;
inline constexpr int daemon_fuzz = 119;  // tests/integration/command_fuzz_test.cc
inline constexpr int daemon_systemd = 120;  // tests/integration/daemon_systemd_test.cc
inline constexpr int daemon_restore_latest = 121;
inline constexpr int daemon_metrics = 122;  // tests/integration/daemon_metrics_test.cc
inline constexpr int daemon_plate = 131;
inline constexpr int bench_frames = 130;  // and its secured run

// DDS-Security (tests/integration/dds_security_test.cc).
inline constexpr int security_unauthenticated = 123;
inline constexpr int security_viewer = 124;
inline constexpr int security_operator = 125;
inline constexpr int security_bad_files = 126;
inline constexpr int security_capture = 127;
inline constexpr int security_granview = 128;
inline constexpr int security_granreplay = 129;

// granflowd restored from a checkpoint (tests/integration/daemon_checkpoint_test.cc).
inline constexpr int daemon_checkpoint_restore = 170;

// granctl against the in-test fake daemon (tests/integration/granctl_fake_test.cc).
inline constexpr int granctl_fake_accept = 140;
inline constexpr int granctl_fake_reject = 141;
inline constexpr int granctl_fake_absent = 142;
inline constexpr int granctl_fake_silent = 143;
inline constexpr int granctl_fake_foreign = 144;
inline constexpr int granctl_fake_state = 145;
inline constexpr int granctl_fake_config = 146;
inline constexpr int granctl_fake_watch = 147;
inline constexpr int granctl_fake_concurrent = 148;
inline constexpr int granctl_fake_slow = 149;
inline constexpr int granctl_fake_killed = 150;
inline constexpr int granctl_fake_big_frames = 151;
inline constexpr int granctl_fake_plate = 157;

// granctl against the real granflowd (tests/integration/granctl_daemon_test.cc).
inline constexpr int granctl_daemon_orifice = 152;
inline constexpr int granctl_daemon_push = 153;
inline constexpr int granctl_daemon_invalid = 154;
inline constexpr int granctl_daemon_concurrent = 155;
inline constexpr int granctl_daemon_killed = 156;

// granflowd --record (tests/integration/daemon_recording_test.cc).
inline constexpr int recording_tables = 160;
inline constexpr int recording_rollover = 161;
inline constexpr int recording_sigkill = 162;
inline constexpr int recording_unwritable = 163;
inline constexpr int recording_size_limit = 164;
inline constexpr int recording_sidecar = 165;
inline constexpr int recording_sidecar_failure = 166;

// granreplay (tests/integration/granreplay_test.cc): 180-189.
inline constexpr int granreplay_frames = 180;
inline constexpr int granreplay_control = 181;
inline constexpr int granreplay_granctl = 182;
inline constexpr int granreplay_v2 = 183;
inline constexpr int granreplay_recorded = 184;

// granview (tests/integration/granview_server_test.cc, granview_browser_test.py).
inline constexpr int granview_hostile = 190;
inline constexpr int granview_read_only = 191;
inline constexpr int granview_fake_frames = 192;
inline constexpr int granview_fake_commands = 193;
inline constexpr int granview_all = 195;
inline constexpr int granview_browser = 194;  // the browser test (a Python script: keep in step with tests/integration/CMakeLists.txt)

}  // namespace granflow::test::dds_domain
