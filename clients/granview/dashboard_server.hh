// DashboardServer: granview's HTTP side (cpp-httplib). Serves the embedded
// page, a small JSON API and the Server-Sent Event stream, and turns a
// page's command request into a BoundaryCommand (docs/granview.md lists the
// routes). Every bad request gets a 4xx with a JSON {"error": ...} body:
// unknown path 404, wrong method 405, malformed body 400, body over 64 KiB
// 413, not JSON 415, unknown unit 404, --read-only or a foreign origin 403.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "granview/bridge.hh"
#include "granview/event_board.hh"
#include "granview/granview_options.hh"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace granflow::granview {

/// Largest request body accepted (bytes); a command is a few dozen.
inline constexpr std::size_t max_body_bytes = 64 * 1024;

class DashboardServer {
 public:
  DashboardServer(const GranviewOptions& options, Bridge& bridge, EventBoard& board);
  ~DashboardServer();

  /// Binds --listen; false (with the reason in `error`) if it cannot.
  bool bind(std::string& error);
  /// The bound port (the one chosen for --listen HOST:0).
  int port() const { return port_; }
  /// Serves until stop() (blocks).
  void serve();
  /// Ends serve(); streams end once the board is closed.
  void stop();

 private:
  void handle(const httplib::Request& request, httplib::Response& response);
  void route(const httplib::Request& request, httplib::Response& response);
  void post_command(const std::string& unit, const httplib::Request& request, httplib::Response& response);
  void stream_events(httplib::Response& response);
  bool host_allowed(const httplib::Request& request) const;

  GranviewOptions options_;
  Bridge& bridge_;
  EventBoard& board_;
  std::unique_ptr<httplib::Server> server_;
  int port_ = 0;
  std::atomic<int> streams_{0};
};

}  // namespace granflow::granview
