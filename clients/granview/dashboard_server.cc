#include "granview/dashboard_server.hh"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <regex>

#include "granctl/json_object.hh"
#include "granview/command_request.hh"
#include "granview/web_assets.hh"
#include "model/errors.hh"

namespace granflow::granview {

using granctl::JsonObject;

namespace {

/// A JSON error answer: {"error": message}.
void fail(httplib::Response& response, int status, const std::string& message) {
  response.status = status;
  response.set_content(JsonObject().add("error", message).str() + "\n", "application/json");
}

void reply_json(httplib::Response& response, const std::string& json) {
  response.status = 200;
  response.set_header("Cache-Control", "no-store");
  response.set_content(json + "\n", "application/json");
}

/// Methods the API knows (others get 405 on a known path; httplib answers 400 to unknown ones).
const char* const methods[] = {"GET", "POST", "PUT", "DELETE", "PATCH", "OPTIONS"};

const std::regex unit_route(R"(/api/units/([^/]{1,200})/(state|status|history|command))");

std::string describe(const granflow::BoundaryCommand& c) {
  switch (c.kind()) {
    case granflow::ORIFICE_OPEN: return c.orifice_width() == 0 ? "orifice open" : "orifice open, width " + granctl::json_number(c.orifice_width()) + " d";
    case granflow::ORIFICE_CLOSE: return "orifice close";
    case granflow::SET_PUSH_SPEED: return "push speed " + granctl::json_number(c.push_speed()) + " sqrt(g d)";
    case granflow::PAUSE: return "pause";
    case granflow::RESUME: return "resume";
    case granflow::RESET: return "reset";
  }
  return "?";
}

}  // namespace

DashboardServer::DashboardServer(const GranviewOptions& options, Bridge& bridge, EventBoard& board)
    : options_(options), bridge_(bridge), board_(board), server_(std::make_unique<httplib::Server>()) {
  auto& s = *server_;
  // Every stream holds a thread; the rest serve pages, the API and commands.
  const std::size_t threads = static_cast<std::size_t>(options_.max_streams) + 8;
  s.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  s.set_payload_max_length(max_body_bytes);
  s.set_read_timeout(5, 0);
  s.set_write_timeout(5, 0);  // a browser that stops reading loses its stream after 5 s
  s.set_keep_alive_timeout(5);
  const auto handler = [this](const httplib::Request& request, httplib::Response& response) { handle(request, response); };
  s.Get(".*", handler);
  s.Post(".*", handler);
  s.Put(".*", handler);
  s.Delete(".*", handler);
  s.Patch(".*", handler);
  s.Options(".*", handler);
  // Answers httplib makes itself (413 oversized body, 400 unparsable request, 414 URI too long): a JSON body too.
  s.set_error_handler([](const httplib::Request&, httplib::Response& response) {
    if (response.body.empty()) {
      const int status = response.status;
      fail(response, status,
           status == 413   ? "request body over 64 KiB"
           : status == 414 ? "request URI too long"
           : status == 404 ? "no such path"
                           : fmt::format("bad request (HTTP {})", status));
    }
  });
}

DashboardServer::~DashboardServer() = default;

bool DashboardServer::bind(std::string& error) {
  if (options_.listen_port == 0) {
    port_ = server_->bind_to_any_port(options_.listen_host);
    if (port_ > 0) return true;
  } else if (server_->bind_to_port(options_.listen_host, options_.listen_port)) {
    port_ = options_.listen_port;
    return true;
  }
  error = fmt::format("cannot listen on {}:{} (address in use, or not this machine's)", options_.listen_host,
                      options_.listen_port);
  return false;
}

void DashboardServer::serve() { server_->listen_after_bind(); }

void DashboardServer::stop() { server_->stop(); }

bool DashboardServer::host_allowed(const httplib::Request& request) const {
  // On loopback, only loopback names: a page elsewhere whose name was
  // rebound to 127.0.0.1 (DNS rebinding) sends its own name as Host.
  if (options_.listen_host.rfind("127.", 0) != 0) return true;
  const std::string host = request.get_header_value("Host");
  const std::string port = ":" + std::to_string(port_);
  return host == options_.listen_host + port || host == "localhost" + port || host == "127.0.0.1" + port ||
         host == options_.listen_host || host == "localhost";
}

void DashboardServer::handle(const httplib::Request& request, httplib::Response& response) {
  try {
    route(request, response);
  } catch (const std::exception& e) {
    spdlog::error("granview: {} {}: {}", request.method, request.path, e.what());
    fail(response, 500, "internal error");
  }
}

void DashboardServer::route(const httplib::Request& request, httplib::Response& response) {
  if (!host_allowed(request)) return fail(response, 403, "Host header is not this server's loopback address");
  const std::string& path = request.path;
  const bool get = request.method == "GET" || request.method == "HEAD";
  const auto only = [&](const char* allowed) {
    response.set_header("Allow", allowed);
    fail(response, 405, fmt::format("{} is not allowed on {} (allowed: {})", request.method, path, allowed));
  };

  if (const WebAsset* asset = find_web_asset(path)) {
    if (!get) return only("GET");
    response.set_header("Cache-Control", "no-cache");
    response.set_header("Content-Security-Policy",
                        "default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'");
    response.set_content(std::string(asset->body), std::string(asset->content_type));
    return;
  }
  if (path == "/api/config" || path == "/api/units") {
    if (!get) return only("GET");
    std::string list = "[";
    for (const auto& name : bridge_.unit_names()) list += (list.size() > 1 ? "," : "") + granctl::json_quote(name);
    list += "]";
    return reply_json(response, JsonObject()
                                    .add_raw("units", list)
                                    .add("read_only", options_.read_only)
                                    .add("max_fps", options_.max_fps)
                                    .add("domain", options_.domain)
                                    .str());
  }
  if (path == "/api/events") {
    if (!get) return only("GET");
    return stream_events(response);
  }
  std::smatch match;
  if (std::regex_match(path, match, unit_route)) {
    const std::string unit = match[1], what = match[2];
    const bool command = what == "command";
    if (command && request.method != "POST") return only("POST");
    if (!command && !get) return only("GET");
    const auto feed = bridge_.unit(unit);
    if (!feed) return fail(response, 404, fmt::format("unknown unit '{}'", unit.size() > 64 ? unit.substr(0, 64) + "..." : unit));
    if (command) return post_command(unit, request, response);
    const std::string json = what == "state" ? feed->state_json() : what == "status" ? feed->status_json() : feed->history_json();
    if (json.empty()) return fail(response, 503, fmt::format("no {} from unit '{}' yet", what, unit));
    return reply_json(response, json);
  }
  fail(response, 404, "no such path");
}

void DashboardServer::post_command(const std::string& unit, const httplib::Request& request,
                                   httplib::Response& response) {
  if (options_.read_only) return fail(response, 403, "granview runs --read-only: commands are refused");
  // A page from another origin must not command (its fetch sends Origin).
  if (request.has_header("Origin")) {
    const std::string origin = request.get_header_value("Origin");
    if (origin != "http://" + request.get_header_value("Host"))
      return fail(response, 403, "cross-origin command refused");
  }
  const std::string type = request.get_header_value("Content-Type");
  if (type.rfind("application/json", 0) != 0)
    return fail(response, 415, "the body must be application/json");
  granflow::BoundaryCommand command;
  try {
    command = parse_command_request(request.body);
  } catch (const DataError& e) {
    return fail(response, 400, e.what());
  }
  const auto feed = bridge_.unit(unit);
  if (!feed->commands())
    return fail(response, 403, "granview's DDS-Security permissions do not allow commands (a viewer identity)");
  const CommandResult result = feed->commands()->send(command, options_.command_timeout);
  JsonObject j;
  j.add("result", outcome_name(result.outcome))
      .add("unit", unit)
      .add("command", describe(result.command))
      .add("source", result.command.source())
      .add("seq", static_cast<std::uint64_t>(result.command.seq()));
  const bool answered =
      result.outcome == CommandResult::Outcome::accepted || result.outcome == CommandResult::Outcome::rejected;
  j.add("accepted", result.outcome == CommandResult::Outcome::accepted);
  if (answered)
    j.add("reason", result.ack.reason())
        .add("sim_time_applied", result.ack.sim_time_applied())
        .add("round_trip_ms", result.round_trip_seconds * 1e3);
  else
    j.add("reason", result.detail);
  spdlog::info("granview: {} -> unit {}: {}{}", describe(result.command), unit, outcome_name(result.outcome),
               answered && !result.ack.accepted() ? " (" + result.ack.reason() + ")" : "");
  // The ack (accepted or rejected) is the answer: 200; no daemon / no answer: 504.
  response.status = answered ? 200 : 504;
  response.set_content(j.str() + "\n", "application/json");
}

void DashboardServer::stream_events(httplib::Response& response) {
  if (streams_.fetch_add(1) >= options_.max_streams) {
    --streams_;
    return fail(response, 503, fmt::format("{} browsers are streaming already (--max-streams)", options_.max_streams));
  }
  struct StreamState {
    std::uint64_t seen = 0;
    bool started = false;
    std::chrono::steady_clock::time_point last_write = std::chrono::steady_clock::now();
  };
  auto state = std::make_shared<StreamState>();
  response.set_header("Cache-Control", "no-store");
  response.set_header("X-Accel-Buffering", "no");
  response.set_chunked_content_provider(
      "text/event-stream",
      [this, state](std::size_t, httplib::DataSink& sink) {
        if (!state->started) {
          state->started = true;
          static const std::string hello = "retry: 1000\n\n";
          return sink.write(hello.data(), hello.size());
        }
        const auto events = board_.take_newer(state->seen, std::chrono::milliseconds(1000));
        if (board_.closed()) return false;
        const auto now = std::chrono::steady_clock::now();
        if (events.empty()) {
          if (now - state->last_write < std::chrono::seconds(10)) return true;
          static const std::string keepalive = ": keepalive\n\n";
          state->last_write = now;
          return sink.write(keepalive.data(), keepalive.size());
        }
        for (const auto& event : events)
          if (!sink.write(event->data(), event->size())) return false;  // closed or too slow: drop the stream
        state->last_write = now;
        return true;
      },
      [this](bool) { --streams_; });
}

}  // namespace granflow::granview
