// Bridge: granview's DDS side. One participant on the domain (loopback
// transports unless --dds-config), a UnitFeed per unit (the --units list,
// plus every unit discovered with --all), and one thread that polls them
// every tick: status and state as they come, frames at most --max-fps per
// unit (only the newest), published once to the EventBoard that every
// browser stream reads. Nothing here ever waits for a browser.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dds/participant.hh"
#include "granview/event_board.hh"
#include "granview/granview_options.hh"
#include "granview/unit_discovery.hh"
#include "granview/unit_feed.hh"

namespace granflow::granview {

class Bridge {
 public:
  /// Joins the domain and adds the --units. Throws ConfigError for a bad
  /// --dds-config, std::runtime_error if Fast DDS refuses an entity.
  Bridge(const GranviewOptions& options, EventBoard& board);
  ~Bridge();  ///< stops the thread, then deletes the feeds and the participant
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  void start();
  void stop();

  /// The unit's feed, or nullptr if granview does not show that unit.
  std::shared_ptr<UnitFeed> unit(const std::string& name) const;
  std::vector<std::string> unit_names() const;

  /// Frames published to the board since the start (all units).
  std::uint64_t frames_published() const { return frames_published_; }

 private:
  void run();
  void add_unit(const std::string& name);
  void publish_units();

  GranviewOptions options_;
  EventBoard& board_;
  UnitDiscovery discovery_;
  std::unique_ptr<dds::Participant> participant_;
  mutable std::mutex units_mutex_;
  std::map<std::string, std::shared_ptr<UnitFeed>> units_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> frames_published_{0};
};

}  // namespace granflow::granview
