#include "granview/bridge.hh"

#include <spdlog/spdlog.h>

#include <chrono>

#include "dds/transport_config.hh"
#include "granctl/json_object.hh"
#include "granview/command_channel.hh"

namespace granflow::granview {

using Clock = std::chrono::steady_clock;

namespace {

std::unique_ptr<dds::Participant> open_participant(const GranviewOptions& o, UnitDiscovery* discovery) {
  dds::TransportConfig config;
  if (!o.dds_config.empty()) config = dds::read_transport_config(o.dds_config);
  else config.shared_memory = false;  // UDP on 127.0.0.1, as granctl: nothing left in /dev/shm if killed
  return std::make_unique<dds::Participant>(o.domain, granview_source(), config, o.all ? discovery : nullptr);
}

}  // namespace

Bridge::Bridge(const GranviewOptions& options, EventBoard& board)
    : options_(options), board_(board), participant_(open_participant(options, &discovery_)) {
  for (const auto& unit : options_.units) add_unit(unit);
  publish_units();
}

Bridge::~Bridge() {
  stop();
  {
    std::lock_guard lock(units_mutex_);
    units_.clear();  // feeds (their readers and writers) before the participant
  }
  participant_.reset();
}

void Bridge::start() { thread_ = std::thread([this] { run(); }); }

void Bridge::stop() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
}

std::shared_ptr<UnitFeed> Bridge::unit(const std::string& name) const {
  std::lock_guard lock(units_mutex_);
  const auto it = units_.find(name);
  return it == units_.end() ? nullptr : it->second;
}

std::vector<std::string> Bridge::unit_names() const {
  std::lock_guard lock(units_mutex_);
  std::vector<std::string> names;
  for (const auto& [name, feed] : units_) names.push_back(name);
  return names;
}

void Bridge::add_unit(const std::string& name) {
  std::shared_ptr<UnitFeed> feed;
  try {
    feed = std::make_shared<UnitFeed>(*participant_, name, !options_.read_only);
  } catch (const dds::PermissionDenied& e) {
    // A viewer's identity (DDS-Security): the unit is shown, its commands refused (403).
    spdlog::warn("granview: unit {}: {}; its commands are refused", name, e.what());
    feed = std::make_shared<UnitFeed>(*participant_, name, false);
  }
  std::lock_guard lock(units_mutex_);
  units_.emplace(name, std::move(feed));
}

void Bridge::publish_units() {
  std::string list = "[";
  for (const auto& name : unit_names()) list += (list.size() > 1 ? "," : "") + granctl::json_quote(name);
  list += "]";
  granctl::JsonObject j;
  j.add_raw("units", list).add("read_only", options_.read_only).add("max_fps", options_.max_fps);
  board_.publish("units", sse_event("units", j.str()));
}

void Bridge::run() {
  const auto frame_period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options_.max_fps));
  const auto tick = std::min<Clock::duration>(std::chrono::milliseconds(50), frame_period);
  std::map<std::string, Clock::time_point> last_frame;
  auto next = Clock::now();
  while (!stopping_) {
    if (options_.all) {
      bool added = false;
      for (const auto& name : discovery_.units())
        if (!unit(name)) {
          spdlog::info("granview: discovered unit {}", name);
          add_unit(name);
          added = true;
        }
      if (added) publish_units();
    }
    std::vector<std::shared_ptr<UnitFeed>> feeds;
    {
      std::lock_guard lock(units_mutex_);
      for (const auto& [name, feed] : units_) feeds.push_back(feed);
    }
    const auto now = Clock::now();
    for (const auto& feed : feeds) {
      auto& last = last_frame[feed->name()];
      const bool due = now - last >= frame_period;
      if (feed->poll(board_, due)) {
        last = now;
        ++frames_published_;
      }
    }
    next += tick;
    if (next < Clock::now()) next = Clock::now();  // fell behind (a loaded machine): no burst to catch up
    std::this_thread::sleep_until(next);
  }
}

}  // namespace granflow::granview
