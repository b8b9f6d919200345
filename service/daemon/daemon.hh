// Daemon: granflowd's service loop (DESIGN.md §1, §4, issue 5). One thread
// steps the model at the requested pace and, between steps, applies the
// boundary commands (validated first, acked one by one), publishes Status and
// BoundaryState at status-hz and hands FieldFrames / ParticleFrames to
// publisher threads at fields-hz while a reader is matched. A numerical
// failure stops the stepping but not the service ("failed" until reset); a
// silo at rest with the orifice closed stops stepping ("idle") until a
// command arrives.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "run/checkpoints.hh"
#include "run/run_model.hh"
#include "dds/match_counter.hh"
#include "dds/reply_inbox.hh"
#include "daemon/daemon_metrics.hh"
#include "daemon/daemon_options.hh"
#include "daemon/pacer.hh"
#include "daemon/sample_handoff.hh"
#include "daemon/service_notifier.hh"
#include "daemon/session_recorder.hh"
#include "dds/command_validation.hh"
#include "dds/participant.hh"
#include "granflow.h"
#include "model/scene.hh"

namespace granflow {

class Daemon {
 public:
  /// Builds the model (packing and static equilibrium; or takes `restored`,
  /// a model continued from a checkpoint) and then the DDS entities. Throws
  /// ConfigError for a bad scene, pace, unit or domain; NumericalError if the
  /// initial equilibrium fails.
  Daemon(const DaemonOptions& options, const Scene& scene, const dds::TransportConfig& transport,
         std::unique_ptr<RunModel> restored = nullptr);
  /// Stops the publisher threads, then deletes the DDS entities (reverse order).
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  /// Serves until `stop` becomes true (a signal) or --duration is reached.
  void run(const std::atomic<bool>& stop);

 private:
  using Clock = std::chrono::steady_clock;
  enum class Mode { running, paused, idle, failed };

  /// The scene's model at t = 0, or `restored` (a checkpoint's) when given.
  void build_model(std::unique_ptr<RunModel> restored = nullptr);
  /// A checkpoint when one is due (or now, when `final`); a failure is logged, never fatal.
  void checkpoint(bool final);
  /// The recording of --record (SessionRecorder), started once the model is built.
  void start_recording();
  Mode mode() const;
  /// Steps once; a numerical failure switches to "failed".
  void step();
  /// Whether the silo is at rest with nothing to move it (updates the rest clock).
  void check_rest();

  void handle_commands();
  void apply(const granflow::BoundaryCommand& command);
  void acknowledge(const granflow::BoundaryCommand& command, bool accepted, const std::string& reason);
  dds::CommandContext command_context() const;

  void publish_state();
  void publish_status(Clock::time_point now);
  void offer_frames();
  /// Test hook: while the file named by GRANFLOWD_TEST_STALL_FILE exists, the
  /// loop stands still (no steps, no answers, no watchdog pings) until `stop`.
  void stall_for_test(const std::atomic<bool>& stop) const;
  std::string health(std::string& message) const;

  DaemonOptions options_;
  Scene scene_;
  double seconds_per_tau_;
  Pacer pacer_;
  std::unique_ptr<RunModel> model_;
  std::unique_ptr<Checkpointer> checkpoints_;  ///< --checkpoint-every, or null
  std::vector<double> velocity_scratch_;  ///< cell-centre velocity of the frame being assembled
  std::unique_ptr<SessionRecorder> recorder_;  ///< --record; null without
  std::unique_ptr<DaemonMetrics> metrics_;     ///< --metrics; null without
  ServiceNotifier notifier_;                   ///< systemd's READY / WATCHDOG / STOPPING (no-op outside systemd)

  // boundary state kept by the daemon
  bool paused_ = false;
  std::string failure_;           ///< non-empty after a numerical failure: what and where
  double rest_since_ = -1;        ///< sim time since which the silo has been at rest; < 0 not at rest
  bool idle_ = false;
  dds::SeqHistory seqs_;
  std::string last_accepted_source_, last_rejected_source_, last_rejected_reason_;
  uint64_t last_accepted_seq_ = 0, last_rejected_seq_ = 0;

  // pacing and status bookkeeping
  Clock::time_point started_ = Clock::now();
  Clock::time_point status_wall_ = started_;  ///< wall time of the last Status
  double status_sim_ = 0;                     ///< sim time at the last Status
  long status_discharged_ = 0;                ///< discharged count at the last Status
  bool lagged_ = false;                       ///< dropped a backlog since the last Status
  long backlogs_dropped_ = 0;                 ///< backlogs dropped since the start
  bool interval_running_ = false;             ///< stepping (not paused/idle/failed) all since the last Status
  long last_frame_step_ = -1;                 ///< continuum step of the last FieldFrame offered

  // DDS: listeners outlive the entities (declared first, destroyed last)
  dds::ReplyInbox<granflow::BoundaryCommand> inbox_;  ///< commands in, released once their sender can hear the ack
  dds::MatchCounter fields_readers_, particles_readers_;
  std::unique_ptr<dds::Participant> participant_;
  eprosima::fastdds::dds::DataReader* command_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* ack_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* state_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;
  std::unique_ptr<SampleHandoff<granflow::FieldFrame>> fields_;
  std::unique_ptr<SampleHandoff<granflow::ParticleFrame>> particles_;
};

}  // namespace granflow
