// granflowd --metrics (issue 13, part 3): the real Prometheus server
// (Debian's prometheus) scrapes granflowd on loopback inside this test's
// private network namespace; its HTTP query API returns
// granflow_real_time_factor for the unit, and the accepted-commands counter
// moves by exactly one after one granctl command. Also /metrics read
// directly: every family of docs/daemon.md, "Metrics", is there.
#include <signal.h>

#include <gtest/gtest.h>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "integration/granctl_processes.hh"
#include "support/child_process.hh"
#include "support/dds_domains.hh"
#include "support/temp_dir.hh"

namespace granflow::test {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kMetricsPort = 19464, kPrometheusPort = 19090;

/// GET http://127.0.0.1:`port``path` (nullopt unless 200).
std::optional<std::string> http_get(int port, const std::string& path, const httplib::Params& params = {}) {
  httplib::Client http("127.0.0.1", port);
  http.set_connection_timeout(2);
  http.set_read_timeout(5);
  auto r = http.Get(path, params, httplib::Headers{});
  if (!r || r->status != 200) return std::nullopt;
  return r->body;
}

/// The value of the single series Prometheus returns for `query`; nullopt when it has none (yet).
std::optional<double> prometheus_value(const std::string& query) {
  const auto body = http_get(kPrometheusPort, "/api/v1/query", {{"query", query}});
  if (!body) return std::nullopt;
  const auto j = nlohmann::json::parse(*body, nullptr, false);
  if (j.is_discarded() || j.value("status", "") != "success") return std::nullopt;
  const auto& result = j["data"]["result"];
  if (!result.is_array() || result.size() != 1) return std::nullopt;
  return std::stod(result[0]["value"][1].get<std::string>());
}

/// Polls `query` until `ok` holds for its value (up to `seconds`).
template <class Ok>
std::optional<double> wait_value(const std::string& query, double seconds, Ok ok) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < deadline) {
    if (auto v = prometheus_value(query); v && ok(*v)) return v;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return std::nullopt;
}

TEST(DaemonMetrics, PrometheusScrapesTheDaemonAndCountsAGranctlCommand) {
  TempDir tmp;
  const int domain = dds_domain::daemon_metrics;
  ChildProcess daemon({GRANFLOWD_BIN, "--scene", GRANFLOW_SOURCE_DIR "/config/tests/silo_small.toml", "--unit",
                       "metrics", "--domain", std::to_string(domain), "--pace", "realtime", "--bead-diameter", "0.01",
                       "--status-hz", "5", "--metrics", std::to_string(kMetricsPort)});

  // /metrics itself: the Prometheus text format, every family, labelled by unit.
  std::optional<std::string> text;
  for (const auto deadline = Clock::now() + std::chrono::seconds(60); Clock::now() < deadline && !text;
       std::this_thread::sleep_for(std::chrono::milliseconds(200)))
    if ((text = http_get(kMetricsPort, "/metrics")) && text->find("granflow_sim_time_tau{unit=\"metrics\"} 0\n") != std::string::npos)
      text.reset();  // not stepping yet: wait for a Status with time
  ASSERT_TRUE(text) << daemon.err();
  for (const char* series :
       {"# TYPE granflow_real_time_factor gauge", "granflow_real_time_factor{unit=\"metrics\"}",
        "granflow_sim_time_tau{unit=\"metrics\"}", "granflow_continuum_steps_total{unit=\"metrics\"}",
        "granflow_discrete_steps_total{unit=\"metrics\"}", "granflow_particles{unit=\"metrics\"}",
        "granflow_particles_discharged_total{unit=\"metrics\"}",
        "granflow_field_frames_published_total{unit=\"metrics\"}",
        "granflow_field_frames_skipped_total{unit=\"metrics\"}", "granflow_step_phase_seconds_total{",
        "granflow_commands_total{", "granflow_recording_bytes{unit=\"metrics\"}",
        "granflow_recording{granflow_recording=\"off\",unit=\"metrics\"} 1",
        "granflow_health{granflow_health=\"ok\",unit=\"metrics\"} 1",
        "granflow_health{granflow_health=\"failed\",unit=\"metrics\"} 0"})
    EXPECT_NE(text->find(series), std::string::npos) << series << "\n" << *text;

  // The real Prometheus, scraping every second.
  const std::string config = tmp.write("prometheus.yml", fmt::format(R"(global:
  scrape_interval: 1s
  evaluation_interval: 1s
scrape_configs:
  - job_name: granflow
    static_configs:
      - targets: ['127.0.0.1:{}']
)",
                                                                      kMetricsPort));
  ChildProcess prometheus({"/usr/bin/prometheus", "--config.file=" + config, "--storage.tsdb.path=" + tmp.path() + "/tsdb",
                           fmt::format("--web.listen-address=127.0.0.1:{}", kPrometheusPort)});
  const auto rtf = wait_value("granflow_real_time_factor{unit=\"metrics\"}", 60, [](double v) { return v > 0; });
  ASSERT_TRUE(rtf) << prometheus.err().substr(0, 3000);
  EXPECT_LT(*rtf, 2.0) << "paced at real time";

  const std::string accepted = "granflow_commands_total{unit=\"metrics\",result=\"accepted\"}";
  const auto before = wait_value(accepted, 20, [](double) { return true; });
  ASSERT_TRUE(before);
  const TimedResult r = granctl(granctl_args("metrics", domain, 20, {"orifice", "close"}));
  ASSERT_EQ(r.result.exit_code, 0) << r.result.out << r.result.err;
  const auto after = wait_value(accepted, 20, [&](double v) { return v != *before; });
  ASSERT_TRUE(after) << "the counter did not move";
  EXPECT_EQ(*after, *before + 1);
  std::this_thread::sleep_for(std::chrono::seconds(2));  // two more scrapes: still one more, not two
  EXPECT_EQ(prometheus_value(accepted).value_or(-1), *before + 1);

  prometheus.signal(SIGTERM);
  prometheus.wait_for(20);
  daemon.signal(SIGTERM);
  EXPECT_EQ(daemon.wait_for(20), 0) << daemon.err();
}

}  // namespace
}  // namespace granflow::test
