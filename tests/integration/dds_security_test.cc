// DDS-Security (issue 13, item 1): granflowd secured by a PKI that
// deploy/pki/make-pki.sh makes once per test process (in a temp dir), with
// granctl as the operator and the viewer, all real processes in this test's
// private network namespace (deploy/netns-launch), UDP on loopback (no shared
// memory: the capture must see the traffic).
//
//   - a participant without certificates discovers no granflow topic of the
//     secured daemon, and its command never reaches it;
//   - the viewer reads FieldFrames, but its command is refused by its
//     permissions at once (granctl exit 77), not after a timeout; granview
//     with the viewer's identity shows the unit and answers commands 403;
//   - granreplay serves as the granflowd role: the viewer reads it, the
//     operator (not the viewer) controls it;
//   - the operator commands and gets acks;
//   - every bad file (missing, unreadable, expired, tampered, unsigned,
//     mismatched) stops granflowd with exit 78 and a message naming the file
//     and what is wrong; granctl, granview and granreplay too;
//   - the unit name, which every FieldFrame carries, is in a packet capture
//     on lo (tcpdump) of an unsecured daemon, and not in one of a secured one.
#include <signal.h>
#include <unistd.h>

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "dds/participant.hh"
#include "dds/transport_config.hh"
#include "model/errors.hh"
#include "integration/granctl_processes.hh"
#include "support/child_process.hh"
#include "support/dds_domains.hh"
#include "support/temp_dir.hh"

namespace granflow::test {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// The PKI of this test process: make-pki.sh's output, plus a copy of each
/// role's TOML with shared_memory = false (the same files, UDP on loopback).
const TempDir& pki() {
  static TempDir dir;
  static const bool made = [] {
    const auto r = run_process({GRANFLOW_SOURCE_DIR "/deploy/pki/make-pki.sh", dir.file("pki")});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    for (const char* role : {"granflowd", "operator", "viewer"}) {
      std::string toml = read_text(dir.file(std::string("pki/") + role + ".toml"));
      toml.replace(toml.find("[dds]\n"), 6, "[dds]\nshared_memory = false\n");
      dir.write(std::string("pki/") + role + "-udp.toml", toml);
    }
    return r.exit_code == 0;
  }();
  EXPECT_TRUE(made);
  return dir;
}
std::string pki_file(const std::string& name) { return pki().file("pki/" + name); }
std::string role_config(const std::string& role) { return pki_file(role + "-udp.toml"); }

/// A --dds-config with the granflowd role's files, `changed` keys replaced
/// (paths relative to the PKI directory), written next to the PKI's own.
std::string security_config(const std::string& name, const std::map<std::string, std::string>& changed) {
  std::map<std::string, std::string> files{{"identity_ca", "ca/identity_ca.pem"},
                                           {"identity_certificate", "granflowd/cert.pem"},
                                           {"private_key", "granflowd/key.pem"},
                                           {"permissions_ca", "ca/permissions_ca.pem"},
                                           {"governance", "governance.p7s"},
                                           {"permissions", "granflowd/permissions.p7s"}};
  for (const auto& [key, value] : changed) files[key] = value;
  std::string toml = "[dds]\nshared_memory = false\n\n[dds.security]\n";
  for (const auto& [key, value] : files) toml += key + " = \"" + value + "\"\n";
  return pki().write("pki/" + name + ".toml", toml);
}

std::unique_ptr<ChildProcess> start_daemon(const std::string& unit, int domain, const std::string& dds_config,
                                           const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv{GRANFLOWD_BIN, "--scene", GRANFLOW_SOURCE_DIR "/config/tests/silo_small.toml",
                                "--unit", unit, "--domain", std::to_string(domain), "--status-hz", "4",
                                "--fields-hz", "10", "--dds-config", dds_config};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return std::make_unique<ChildProcess>(argv);
}

/// granctl as `role` (a PKI role's TOML; "" = no --dds-config, i.e. unsecured).
TimedResult granctl_as(const std::string& role, const std::string& unit, int domain, double timeout,
                       std::vector<std::string> rest) {
  auto args = granctl_args(unit, domain, timeout, std::move(rest));
  if (!role.empty()) args.insert(args.begin(), {"--dds-config", role_config(role)});
  return granctl(args);
}

/// granflowd secured as the granflowd role, serving unit "guarded" (the
/// operator has read its Status) until the test ends, when it must stop
/// cleanly on SIGTERM.
class SecuredDaemon {
 public:
  explicit SecuredDaemon(int domain, const std::vector<std::string>& extra = {})
      : daemon_(start_daemon("guarded", domain, role_config("granflowd"), extra)) {
    const auto r = granctl_as("operator", "guarded", domain, 60, {"status"});
    serving_ = r.result.exit_code == 0;
    EXPECT_TRUE(serving_) << r.result.err << "\ndaemon:\n" << daemon_->err();
  }
  ~SecuredDaemon() {
    daemon_->signal(SIGTERM);
    EXPECT_EQ(daemon_->wait_for(20), 0) << daemon_->err();
  }
  bool serving() const { return serving_; }

 private:
  std::unique_ptr<ChildProcess> daemon_;
  bool serving_ = false;
};

/// The operator's view of the daemon's BoundaryState, as granctl --json
/// prints it, without its sim_time (the boundary and the last commands).
std::string state_json(const std::string& unit, int domain) {
  const auto r = granctl_as("operator", unit, domain, 20, {"--json", "state"});
  EXPECT_EQ(r.result.exit_code, 0) << r.result.err;
  std::string json = r.result.out;
  const auto at = json.find("\"sim_time\": ");
  if (at != std::string::npos) json.erase(at, json.find(", ", at) + 2 - at);
  return json;
}

/// Every topic name a participant discovers (remote readers and writers).
class TopicSpy : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    add(info.info.topicName().to_string());
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    add(info.info.topicName().to_string());
  }
  std::set<std::string> topics() const {
    std::lock_guard lock(mutex_);
    return topics_;
  }

 private:
  void add(const std::string& topic) {
    std::lock_guard lock(mutex_);
    topics_.insert(topic);
  }
  mutable std::mutex mutex_;
  std::set<std::string> topics_;
};

TEST(DdsSecurity, ParticipantWithoutCertificatesSeesNoTopicAndItsCommandNeverArrives) {
  const int domain = dds_domain::security_unauthenticated;
  const SecuredDaemon daemon(domain);
  ASSERT_TRUE(daemon.serving());
  const std::string before = state_json("guarded", domain);
  ASSERT_TRUE(contains(before, "\"orifice_open\": true")) << before;

  dds::TransportConfig udp;
  udp.shared_memory = false;
  TopicSpy spy;
  dds::Participant intruder(domain, "intruder", udp, &spy);
  // The spy works: an unsecured writer of a unit of its own is discovered.
  dds::Participant decoy(domain, "decoy", udp);
  decoy.create_writer("decoy", dds::TopicKind::fields);
  const auto start = Clock::now();
  while (!spy.topics().count("rt/granflow/decoy/fields") && Clock::now() - start < std::chrono::seconds(10))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(spy.topics().count("rt/granflow/decoy/fields"));
  // The daemon announces itself every 0.25 s (docs/dds.md): 2 s more is 8 chances.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  for (const auto& topic : spy.topics()) EXPECT_FALSE(contains(topic, "guarded")) << topic << " was discovered";

  // granctl without certificates finds no daemon (its command is never sent).
  const auto r = granctl_as("", "guarded", domain, 3, {"orifice", "close"});
  EXPECT_EQ(r.result.exit_code, 69) << r.result.out << r.result.err;
  EXPECT_TRUE(contains(r.result.err, "no daemon of unit 'guarded'")) << r.result.err;
  // Now the spy sees that granctl's two endpoints (cmd and ack), still none of the daemon's.
  for (const char* topic : {"fields", "status", "state/boundary", "particles"})
    EXPECT_FALSE(spy.topics().count(std::string("rt/granflow/guarded/") + topic)) << topic << " was discovered";
  // The daemon did not see it: not applied, not even rejected.
  EXPECT_EQ(state_json("guarded", domain), before);
}

TEST(DdsSecurity, ViewerReadsFramesButItsCommandIsRefusedAtOnce) {
  const int domain = dds_domain::security_viewer;
  const SecuredDaemon daemon(domain);
  ASSERT_TRUE(daemon.serving());
  const std::string before = state_json("guarded", domain);

  const auto watched = granctl_as("viewer", "guarded", domain, 30, {"--json", "watch", "--frames", "2"});
  ASSERT_EQ(watched.result.exit_code, 0) << watched.result.err;
  EXPECT_TRUE(contains(watched.result.out, "\"unit\": \"guarded\"")) << watched.result.out;
  EXPECT_TRUE(contains(watched.result.out, "\"slice\"")) << watched.result.out;

  const auto refused = granctl_as("viewer", "guarded", domain, 10, {"orifice", "close"});
  EXPECT_EQ(refused.result.exit_code, 77) << refused.result.out << refused.result.err;
  EXPECT_TRUE(contains(refused.result.err, "do not allow publishing on rt/granflow/guarded/cmd/boundary"))
      << refused.result.err;
  EXPECT_TRUE(contains(refused.result.err, pki_file("viewer/permissions.p7s"))) << refused.result.err;
  EXPECT_LT(refused.seconds, 3.0) << "refused at once, not after --timeout 10";
  const auto json = granctl_as("viewer", "guarded", domain, 10, {"--json", "push", "--speed", "0"});
  EXPECT_EQ(json.result.exit_code, 77);
  EXPECT_TRUE(contains(json.result.out, "\"result\": \"not_permitted\"")) << json.result.out;
  EXPECT_EQ(state_json("guarded", domain), before);
}

TEST(DdsSecurity, GranviewWithTheViewerIdentityShowsTheUnitAndRefusesItsCommands) {
  const int domain = dds_domain::security_granview;
  const SecuredDaemon daemon(domain);
  ASSERT_TRUE(daemon.serving());
  const int port = 18931;
  ChildProcess granview({GRANVIEW_BIN, "--dds-config", role_config("viewer"), "--domain", std::to_string(domain),
                         "--units", "guarded", "--listen", "127.0.0.1:" + std::to_string(port)});
  httplib::Client http("127.0.0.1", port);
  http.set_connection_timeout(2);
  std::string state;  // the unit's BoundaryState as granview serves it, once it has one
  for (const auto start = Clock::now(); state.empty() && Clock::now() - start < std::chrono::seconds(30);
       std::this_thread::sleep_for(std::chrono::milliseconds(100)))
    if (const auto r = http.Get("/api/units/guarded/state"); r && r->status == 200) state = r->body;
  ASSERT_FALSE(state.empty()) << granview.out() << granview.err();
  EXPECT_TRUE(contains(state, "\"orifice_open\": true")) << state;
  const auto refused = http.Post("/api/units/guarded/command", R"({"kind": "orifice_close"})", "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403) << refused->body;
  EXPECT_TRUE(contains(refused->body, "DDS-Security permissions do not allow commands")) << refused->body;
  const std::string log = granview.out() + granview.err();
  EXPECT_TRUE(contains(log, "do not allow publishing on rt/granflow/guarded/cmd/boundary")) << log;
  EXPECT_TRUE(contains(state_json("guarded", domain), "\"orifice_open\": true"));
  granview.signal(SIGTERM);
  EXPECT_EQ(granview.wait_for(20), 0) << granview.err();
}

TEST(DdsSecurity, GranreplayServesSecuredAsTheDaemonsRole) {
  const int domain = dds_domain::security_granreplay;
  const std::string recording = pki().file("guarded.h5");
  {
    const SecuredDaemon daemon(domain, {"--record", recording, "--record-hz", "20"});
    ASSERT_TRUE(daemon.serving());
    const auto watched = granctl_as("viewer", "guarded", domain, 30, {"watch", "--frames", "5"});
    ASSERT_EQ(watched.result.exit_code, 0) << watched.result.err;
  }
  ChildProcess replay({GRANREPLAY_BIN, "play", recording, "--dds-config", role_config("granflowd"), "--domain",
                       std::to_string(domain), "--hold", "--quiet"});
  const auto status = granctl_as("viewer", "guarded", domain, 30, {"--json", "status"});
  ASSERT_EQ(status.result.exit_code, 0) << status.result.err << replay.err();
  EXPECT_TRUE(contains(status.result.out, "\"health\": \"replay\"")) << status.result.out;
  // The operator may command granreplay (cmd/replay), the viewer may not.
  const auto paused = granctl_as("operator", "guarded", domain, 30, {"replay", "pause"});
  EXPECT_EQ(paused.result.exit_code, 0) << paused.result.out << paused.result.err;
  const auto refused = granctl_as("viewer", "guarded", domain, 10, {"replay", "pause"});
  EXPECT_EQ(refused.result.exit_code, 77) << refused.result.err;
  EXPECT_TRUE(contains(refused.result.err, "do not allow publishing on rt/granflow/guarded/cmd/replay"))
      << refused.result.err;
  replay.signal(SIGTERM);
  EXPECT_EQ(replay.wait_for(20), 0) << replay.err();
}

TEST(DdsSecurity, OperatorCommandsAndGetsAcks) {
  const int domain = dds_domain::security_operator;
  const SecuredDaemon daemon(domain);
  ASSERT_TRUE(daemon.serving());
  const auto closed = granctl_as("operator", "guarded", domain, 20, {"orifice", "close"});
  ASSERT_EQ(closed.result.exit_code, 0) << closed.result.out << closed.result.err;
  EXPECT_TRUE(contains(closed.result.out, "accepted")) << closed.result.out;
  EXPECT_TRUE(contains(state_json("guarded", domain), "\"orifice_open\": false"));
  const auto bad = granctl_as("operator", "guarded", domain, 20, {"push", "--speed", "1e9"});
  EXPECT_EQ(bad.result.exit_code, 1) << "rejected with a reason, over the secured link: " << bad.result.out
                                     << bad.result.err;
}

TEST(DdsSecurity, MakePkiRefusesToOverwriteKeys) {
  const std::string key = read_text(pki_file("granflowd/key.pem"));
  ASSERT_FALSE(key.empty());
  const auto again = run_process({GRANFLOW_SOURCE_DIR "/deploy/pki/make-pki.sh", pki().file("pki")});
  EXPECT_EQ(again.exit_code, 73);
  EXPECT_TRUE(contains(again.err, "refusing to overwrite existing keys")) << again.err;
  EXPECT_TRUE(contains(again.err, pki_file("granflowd/key.pem"))) << again.err;
  EXPECT_EQ(read_text(pki_file("granflowd/key.pem")), key);
  const std::string governance = read_text(pki_file("governance.xml"));
  for (const char* rule : {"<allow_unauthenticated_participants>false<", "<enable_join_access_control>true<",
                           "<discovery_protection_kind>ENCRYPT<", "<rtps_protection_kind>ENCRYPT<",
                           "<data_protection_kind>ENCRYPT<"})
    EXPECT_TRUE(contains(governance, rule)) << rule;
}

TEST(DdsSecurity, SecurityTablePathsAreRelativeToTheTomlFile) {
  const auto config = dds::read_transport_config(pki_file("operator.toml"));
  ASSERT_TRUE(config.security.enabled());
  EXPECT_EQ(config.security.identity_ca, pki_file("ca/identity_ca.pem"));
  EXPECT_EQ(config.security.identity_certificate, pki_file("operator/cert.pem"));
  EXPECT_EQ(config.security.private_key, pki_file("operator/key.pem"));
  EXPECT_EQ(config.security.permissions_ca, pki_file("ca/permissions_ca.pem"));
  EXPECT_EQ(config.security.governance, pki_file("governance.p7s"));
  EXPECT_EQ(config.security.permissions, pki_file("operator/permissions.p7s"));
  EXPECT_FALSE(dds::read_transport_config(pki().write("plain.toml", "[dds]\n")).security.enabled());

  const auto error = [](const std::string& toml) {
    try {
      dds::read_transport_config(pki().write("pki/table.toml", toml));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string toml = read_text(pki_file("operator.toml"));
  EXPECT_TRUE(contains(error(toml.substr(0, toml.find("permissions = "))),
                       "dds.security: missing key permissions (DDS-Security needs all of:"));
  EXPECT_TRUE(contains(error(toml + "password = \"x\"\n"), "dds.security.password: unknown key (known: identity_ca,"));
  EXPECT_TRUE(contains(error("[dds]\nsecurity = 3\n"), "dds.security: must be a table"));
  EXPECT_TRUE(contains(error("[dds.security]\ngovernance = 1\n"), "dds.security.governance: must be a file name"));
}

// --- bad files ---------------------------------------------------------------

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};

/// pki/granflowd/expired.pem: the granflowd key's certificate, signed by the
/// identity CA, valid from two days ago until yesterday.
std::string expired_certificate() {
  const auto read_pem = [](const std::string& path, auto reader) {
    std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "r"), std::fclose);
    return reader(f.get(), nullptr, nullptr, nullptr);
  };
  std::unique_ptr<X509, Deleter<X509, X509_free>> ca(read_pem(pki_file("ca/identity_ca.pem"), PEM_read_X509));
  std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>> ca_key(
      read_pem(pki_file("ca/identity_ca.key"), PEM_read_PrivateKey));
  std::unique_ptr<X509, Deleter<X509, X509_free>> valid(read_pem(pki_file("granflowd/cert.pem"), PEM_read_X509));
  std::unique_ptr<X509, Deleter<X509, X509_free>> cert(X509_dup(valid.get()));
  EXPECT_TRUE(ca && ca_key && cert);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -2 * 86400);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), -86400);
  X509_set_issuer_name(cert.get(), X509_get_subject_name(ca.get()));
  EXPECT_GT(X509_sign(cert.get(), ca_key.get(), EVP_sha256()), 0);
  const std::string path = pki_file("granflowd/expired.pem");
  std::unique_ptr<FILE, int (*)(FILE*)> out(std::fopen(path.c_str(), "w"), std::fclose);
  PEM_write_X509(out.get(), cert.get());
  return "granflowd/expired.pem";
}

/// pki/granflowd/tampered.pem: the granflowd certificate with one base64
/// character of its signature changed.
std::string tampered_certificate() {
  std::string pem = read_text(pki_file("granflowd/cert.pem"));
  const auto end = pem.find("-----END");
  const auto at = pem.rfind('\n', pem.rfind('\n', end - 1) - 1) - 8;  // inside the last full base64 line
  pem[at] = pem[at] == 'A' ? 'B' : 'A';
  pki().write("pki/granflowd/tampered.pem", pem);
  return "granflowd/tampered.pem";
}

/// pki/tampered-governance.p7s: the signed governance with ENCRYPT turned into NONE.
std::string tampered_governance() {
  std::string text = read_text(pki_file("governance.p7s"));
  const auto at = text.find("<rtps_protection_kind>ENCRYPT");
  EXPECT_NE(at, std::string::npos);
  text.replace(at, std::string("<rtps_protection_kind>ENCRYPT").size(), "<rtps_protection_kind>NONE");
  pki().write("pki/tampered-governance.p7s", text);
  return "tampered-governance.p7s";
}

struct BadFile {
  std::string what;                                ///< the case, for messages
  std::map<std::string, std::string> files;        ///< the changed keys
  std::string key;                                 ///< the [dds.security] key the message names
  std::vector<std::string> message;                ///< parts of the message
};

TEST(DdsSecurity, EveryBadFileStopsGranflowdWithExit78NamingIt) {
  std::vector<BadFile> cases{
      {"missing", {{"identity_certificate", "granflowd/none.pem"}}, "identity_certificate",
       {"granflowd/none.pem", "cannot read it (No such file or directory)"}},
      {"expired", {{"identity_certificate", expired_certificate()}}, "identity_certificate",
       {"granflowd/expired.pem", "certificate expired on"}},
      {"tampered", {{"identity_certificate", tampered_certificate()}}, "identity_certificate",
       {"granflowd/tampered.pem", "does not verify against the identity CA", "certificate signature failure"}},
      {"key of another role", {{"private_key", "operator/key.pem"}}, "private_key",
       {"operator/key.pem", "does not match the identity certificate"}},
      {"unsigned permissions", {{"permissions", "granflowd/permissions.xml"}}, "permissions",
       {"granflowd/permissions.xml", "not an S/MIME signed document"}},
      {"mismatched permissions",
       {{"identity_certificate", "viewer/cert.pem"}, {"private_key", "viewer/key.pem"},
        {"permissions", "operator/permissions.p7s"}},
       "permissions",
       {"operator/permissions.p7s", "grants nothing to the identity certificate's subject 'CN=viewer,O=granflow'"}},
      {"tampered governance", {{"governance", tampered_governance()}}, "governance",
       {"tampered-governance.p7s", "signature does not verify against the permissions CA"}},
      {"not a file", {{"permissions_ca", "ca"}}, "permissions_ca", {"cannot read it (Is a directory)"}},
  };
  for (const auto& c : cases) {
    const std::string config = security_config("bad", c.files);
    const auto start = Clock::now();
    const auto r = run_process({GRANFLOWD_BIN, "--scene", GRANFLOW_SOURCE_DIR "/config/tests/silo_small.toml",
                                "--unit", "guarded", "--domain", std::to_string(dds_domain::security_bad_files),
                                "--dds-config", config});
    EXPECT_EQ(r.exit_code, 78) << c.what << ": " << r.err;
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 10) << c.what;
    EXPECT_TRUE(contains(r.err, "dds.security." + c.key + " '")) << c.what << ": " << r.err;
    for (const auto& part : c.message) EXPECT_TRUE(contains(r.err, part)) << c.what << ": " << r.err;
  }
}

TEST(DdsSecurity, UnreadableKeyStopsGranflowdWithExit78) {
  // key.pem is 0600 root: unreadable for nobody (root reads every file).
  ASSERT_EQ(geteuid(), 0u) << "needs root to run granflowd as nobody (setpriv)";
  const std::string config = security_config("unreadable", {});
  std::filesystem::permissions(pki().path(), std::filesystem::perms::others_read | std::filesystem::perms::others_exec,
                               std::filesystem::perm_options::add);
  const auto r = run_process({"/usr/bin/setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", GRANFLOWD_BIN,
                              "--scene", GRANFLOW_SOURCE_DIR "/config/tests/silo_small.toml", "--unit", "guarded",
                              "--domain", std::to_string(dds_domain::security_bad_files), "--dds-config", config});
  EXPECT_EQ(r.exit_code, 78) << r.err;
  EXPECT_TRUE(contains(r.err, "dds.security.private_key '" + pki_file("granflowd/key.pem") +
                                  "': cannot read it (Permission denied)"))
      << r.err;
}

TEST(DdsSecurity, GranctlGranviewAndGranreplayRefuseABadFileWithExit78) {
  const std::string config = security_config("expired", {{"identity_certificate", expired_certificate()}});
  const std::string expected = "dds.security.identity_certificate '" + pki_file("granflowd/expired.pem") +
                               "': certificate expired on";
  const std::string domain = std::to_string(dds_domain::security_bad_files);
  const std::vector<std::vector<std::string>> programs{
      {GRANCTL_BIN, "--dds-config", config, "--domain", domain, "status"},
      {GRANVIEW_BIN, "--dds-config", config, "--domain", domain, "--units", "guarded", "--listen", "127.0.0.1:0"},
      {GRANREPLAY_BIN, "play", pki_file("none.h5"), "--dds-config", config, "--domain", domain},
  };
  for (const auto& argv : programs) {
    const auto r = run_process(argv);
    EXPECT_EQ(r.exit_code, 78) << argv[0] << ": " << r.err;
    EXPECT_TRUE(contains(r.err, expected)) << argv[0] << ": " << r.err;
  }
}

// --- what the network sees ---------------------------------------------------

/// Everything tcpdump captured on lo while `traffic` ran, as raw pcap bytes.
template <class Traffic>
std::string capture_on_lo(const std::string& name, Traffic traffic) {
  const std::string pcap = pki().file(name + ".pcap");
  ChildProcess tcpdump({"/usr/bin/tcpdump", "-i", "lo", "-U", "-n", "-Z", "root", "-s", "0", "-w", pcap});
  for (const auto start = Clock::now();
       !contains(tcpdump.err(), "listening on lo") && Clock::now() - start < std::chrono::seconds(10);)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_TRUE(contains(tcpdump.err(), "listening on lo")) << tcpdump.err();
  traffic();
  tcpdump.signal(SIGINT);
  EXPECT_EQ(tcpdump.wait_for(10), 0) << tcpdump.err();
  return read_text(pcap);
}

/// The daemon of unit `unit` serves and granctl as `role` watches 3 frames, over UDP on lo.
void serve_and_watch(const std::string& unit, int domain, const std::string& daemon_config, const std::string& role) {
  const auto daemon = start_daemon(unit, domain, daemon_config);
  const auto r = granctl_as(role, unit, domain, 60, {"--json", "watch", "--frames", "3"});
  EXPECT_EQ(r.result.exit_code, 0) << r.result.err << daemon->err();
  EXPECT_TRUE(contains(r.result.out, "\"unit\": \"" + unit + "\"")) << r.result.out;
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_for(20), 0) << daemon->err();
}

TEST(DdsSecurity, FieldFramesAreReadableOnTheWireOnlyWhenNotSecured) {
  const int domain = dds_domain::security_capture;
  // Unit names that appear nowhere else (not in the certificates' subjects,
  // which participant discovery carries in the clear).
  const std::string plain = capture_on_lo("plain", [&] {
    serve_and_watch("openkq7silo", domain, pki().write("udp.toml", "[dds]\nshared_memory = false\n"), "");
  });
  EXPECT_GT(plain.size(), 100000u) << "the frames went over lo";
  EXPECT_TRUE(contains(plain, "openkq7silo")) << "unsecured: the unit name is in the capture";

  const std::string secured = capture_on_lo("secured", [&] {
    serve_and_watch("hiddenkq7silo", domain, role_config("granflowd"), "viewer");
  });
  EXPECT_GT(secured.size(), 100000u) << "the frames went over lo";
  EXPECT_FALSE(contains(secured, "hiddenkq7silo")) << "secured: the unit name is in the capture";
}

}  // namespace
}  // namespace granflow::test
