// granflowd's commands (issue 5, tests 3-5 on the daemon side, with an
// in-test client instead of granctl): invalid commands are rejected with a
// reason and change nothing; valid ones are acked with the sim time they took
// effect; a late joiner gets the last BoundaryState and Status
// (transient-local) and FieldFrames from then on; two daemons of different
// units share a domain without crosstalk; a numerical failure keeps the
// service up until reset; a client killed mid-stream does no harm; the
// plate's cells read solid in the FieldFrames. Real processes, private network
// namespace (deploy/netns-launch).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "integration/daemon_client.hh"
#include "support/dds_domains.hh"

using granflow::test::DaemonClient;
using granflow::test::start_daemon;

namespace {

/// column_small (closed, at rest) with a pushed plate on the right of the base.
const std::vector<std::string> kPlate{"--set", "push.x_min=7", "--set", "push.x_max=10", "--set", "push.z_max=2"};

/// The boundary values a rejected command must not change.
void expect_same_boundaries(const granflow::BoundaryState& a, const granflow::BoundaryState& b) {
  EXPECT_EQ(a.orifice_open(), b.orifice_open());
  EXPECT_EQ(a.orifice_width(), b.orifice_width());
  EXPECT_EQ(a.push_speed(), b.push_speed());
  EXPECT_EQ(a.paused(), b.paused());
  EXPECT_EQ(a.last_accepted_seq(), b.last_accepted_seq());
}

/// A forced time step that makes column_small unstable, and a pace at which the
/// failure comes about a second after the start (step 9 at t = 0.9 tau: the
/// speed exceeds c_p at a node).
const char* const kFailingDt = "numerics.dt=0.2";
const char* const kFailingPace = "0.01";

}  // namespace

TEST(DaemonCommands, InvalidCommandsAreRejectedWithReasonsAndChangeNothing) {
  const int domain = granflow::test::dds_domain::daemon_commands;
  auto daemon = start_daemon(domain, "silo", "config/tests/column_small.toml", kPlate);
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  auto initial = client.wait_state(20);
  ASSERT_TRUE(initial) << daemon->err();
  EXPECT_FALSE(initial->orifice_open());
  EXPECT_TRUE(initial->has_plate());
  EXPECT_EQ(initial->push_speed(), 0.0);
  EXPECT_EQ(initial->plate_height(), 0.0);

  struct Case {
    std::string what, reason_has;
    std::function<void(granflow::BoundaryCommand&)> edit;
  };
  const std::vector<Case> cases{
      {"NaN speed", "not a finite number",
       [](auto& c) { c.kind(granflow::SET_PUSH_SPEED), c.push_speed(std::numeric_limits<double>::quiet_NaN()); }},
      {"infinite speed", "not a finite number",
       [](auto& c) { c.kind(granflow::SET_PUSH_SPEED), c.push_speed(std::numeric_limits<double>::infinity()); }},
      {"1e9 speed", "outside", [](auto& c) { c.kind(granflow::SET_PUSH_SPEED), c.push_speed(1e9); }},
      {"plate below 0", "outside [0, 2] d", [](auto& c) { c.kind(granflow::SET_PUSH_SPEED), c.push_speed(-0.1); }},
      {"wrong unit", "not this daemon's unit", [](auto& c) { c.unit("other"), c.kind(granflow::ORIFICE_OPEN); }},
      {"garbage kind", "unknown command kind 99", [](auto& c) { c.kind(static_cast<granflow::CommandKind>(99)); }},
      {"orifice too wide", "does not fit", [](auto& c) { c.kind(granflow::ORIFICE_OPEN), c.orifice_width(40); }},
      {"NaN width", "finite number", [](auto& c) {
         c.kind(granflow::ORIFICE_OPEN), c.orifice_width(std::numeric_limits<double>::quiet_NaN());
       }},
  };
  granflow::BoundaryState before = *initial;
  for (const Case& k : cases) {
    SCOPED_TRACE(k.what);
    granflow::BoundaryCommand c = client.command(granflow::ORIFICE_CLOSE);
    k.edit(c);
    auto ack = client.send(c);
    ASSERT_TRUE(ack) << "no ack; daemon log:\n" << daemon->err();
    EXPECT_FALSE(ack->accepted());
    EXPECT_NE(ack->reason().find(k.reason_has), std::string::npos) << ack->reason();
    if (k.what == "wrong unit") continue;  // not this unit's: it does not count as this unit's last rejection
    auto after = client.state_after(c.seq());
    ASSERT_TRUE(after);
    expect_same_boundaries(before, *after);
    EXPECT_EQ(after->last_rejected_seq(), c.seq());
    EXPECT_EQ(after->last_rejected_reason(), ack->reason());
    before = *after;
  }

  // A valid push: acked with the sim time it took effect, and applied.
  granflow::BoundaryCommand push = client.command(granflow::SET_PUSH_SPEED);
  push.push_speed(0.05);
  auto ack = client.send(push);
  ASSERT_TRUE(ack);
  EXPECT_TRUE(ack->accepted()) << ack->reason();
  EXPECT_TRUE(ack->reason().empty());
  EXPECT_GE(ack->sim_time_applied(), 0.0);
  auto pushed = client.state_after(push.seq());
  ASSERT_TRUE(pushed);
  EXPECT_EQ(pushed->push_speed(), 0.05);
  EXPECT_EQ(pushed->last_accepted_seq(), push.seq());

  // The same seq again (with another speed): a duplicate, rejected, nothing changes.
  granflow::BoundaryCommand duplicate = push;
  duplicate.push_speed(0.2);
  ack = client.send(duplicate);
  ASSERT_TRUE(ack);
  EXPECT_FALSE(ack->accepted());
  EXPECT_NE(ack->reason().find("already seen"), std::string::npos) << ack->reason();
  auto after_duplicate = client.state_after(push.seq());
  ASSERT_TRUE(after_duplicate);
  EXPECT_EQ(after_duplicate->push_speed(), 0.05);

  // The plate rises at the commanded speed up to push.z_max = 2 d (state is published at status-hz).
  auto risen = client.wait_state(10, [](const auto& s) { return s.plate_height() > 0.01; });
  ASSERT_TRUE(risen) << daemon->err();
  EXPECT_NEAR(risen->plate_height(), std::min(2.0, 0.05 * (risen->sim_time() - ack->sim_time_applied())), 0.02);

  // Orifice open with a width, then closed: each applied.
  granflow::BoundaryCommand open = client.command(granflow::ORIFICE_OPEN);
  open.orifice_width(3.0);
  ack = client.send(open);
  ASSERT_TRUE(ack && ack->accepted()) << (ack ? ack->reason() : "no ack");
  auto opened = client.state_after(open.seq());
  ASSERT_TRUE(opened);
  EXPECT_TRUE(opened->orifice_open());
  EXPECT_EQ(opened->orifice_width(), 3.0);
  ack = client.send(client.command(granflow::ORIFICE_CLOSE));
  ASSERT_TRUE(ack && ack->accepted());
  auto closed = client.state_after(open.seq() + 1);
  ASSERT_TRUE(closed);
  EXPECT_FALSE(closed->orifice_open());

  // No FieldFrame is assembled while no reader is matched on fields; one is once a reader is there.
  auto unread = client.wait_status(5, [](const auto& s) { return s.continuum_steps() > 0; });
  ASSERT_TRUE(unread);
  EXPECT_EQ(unread->field_frames(), 0u) << "frames published with no fields reader";
  auto* fields = client.participant().create_reader("silo", granflow::dds::TopicKind::fields);
  // wake the (possibly idle) column so there are new steps to send
  ack = client.send(client.command(granflow::ORIFICE_OPEN));
  ASSERT_TRUE(ack && ack->accepted());
  ASSERT_TRUE(granflow::test::wait_sample<granflow::FieldFrame>(fields, 10, [](const auto&) { return true; }));
  auto read = client.wait_status(5, [](const auto& s) { return s.field_frames() > 0; });
  EXPECT_TRUE(read) << "Status counts the frames written";

  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_for(10), 0) << daemon->err();
}

TEST(DaemonCommands, LateJoinerGetsLastStateAndStatusThenFrames) {
  const int domain = granflow::test::dds_domain::daemon_late_joiner;
  // Status and state only every 20 s: a late joiner that gets them at once got the stored (transient-local) ones.
  // A slow pace (2 tau per s) so the silo still holds material when the frames are checked.
  auto daemon = start_daemon(domain, "silo", "config/tests/silo_small.toml", {"--status-hz", "0.05", "--pace", "0.02"});
  {
    DaemonClient first(domain, "silo");
    ASSERT_TRUE(first.wait_for_daemon()) << daemon->err();
    ASSERT_TRUE(first.wait_status(20)) << daemon->err();
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));

  DaemonClient late(domain, "silo");
  auto* fields = late.participant().create_reader("silo", granflow::dds::TopicKind::fields);
  const auto joined = granflow::test::Clock::now();
  auto status = late.wait_status(5);
  auto state = late.wait_state(5);
  const double waited = std::chrono::duration<double>(granflow::test::Clock::now() - joined).count();
  ASSERT_TRUE(status) << daemon->err();
  ASSERT_TRUE(state);
  EXPECT_LT(waited, 10.0) << "the next periodic Status is 20 s after the first";
  EXPECT_EQ(status->unit(), "silo");
  EXPECT_TRUE(state->orifice_open());  // silo_small drains from t = 0

  std::vector<granflow::FieldFrame> frames;
  while (frames.size() < 3) {
    auto f = granflow::test::wait_sample<granflow::FieldFrame>(fields, 15, [](const auto&) { return true; });
    ASSERT_TRUE(f) << "no FieldFrame; daemon log:\n" << daemon->err();
    frames.push_back(*f);
  }
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    const size_t cells = size_t(f.nx()) * f.ny() * f.nz();
    ASSERT_GT(cells, 0u);
    EXPECT_EQ(f.unit(), "silo");
    EXPECT_EQ(f.phi().size(), cells);
    EXPECT_EQ(f.velocity().size(), 3 * cells);
    EXPECT_EQ(f.stress().size(), 6 * cells);
    EXPECT_EQ(f.surface().size(), cells);
    EXPECT_EQ(f.h(), 30.0 / f.nx());  // silo_small: 30 d wide
    if (i > 0) {
      EXPECT_GT(f.step(), frames[i - 1].step());
    }
    // A pile under gravity: compressive vertical stress (tensile positive) at the bottom centre cell.
    const size_t bottom_centre = f.nx() / 4;  // k = 0, j = 0, left of the orifice
    EXPECT_LT(f.stress()[6 * bottom_centre + 2], 0.0f);
    EXPECT_GT(f.phi()[bottom_centre], 0.3f);
    EXPECT_LT(f.surface()[bottom_centre], 0.0f);  // inside the material
  }
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_for(10), 0) << daemon->err();
}

TEST(DaemonCommands, PlateCellsReadSolidInFieldFrames) {
  // column_small (10 x 2.5 x 25 d, cells of 2.5 d) with the plate under
  // x = 5..10 rising at 1 d/tau from t = 0 to z_max = 4 d: from t = 2.5 tau
  // the plate fills the bottom row of columns 2 and 3 (solid 1: phi,
  // velocity and stress 0 there, told from empty space by solid), and at
  // t = 4 tau it covers 0.6 of the row above. Columns 0 and 1 are material.
  const int domain = granflow::test::dds_domain::daemon_plate;
  auto daemon = start_daemon(domain, "silo", "config/tests/column_small.toml",
                             {"--pace", "max", "--set", "push.x_min=5", "--set", "push.x_max=10", "--set",
                              "push.z_max=4", "--set", "push.speed=1"});
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  auto* fields = client.participant().create_reader("silo", granflow::dds::TopicKind::fields);
  auto f = granflow::test::wait_sample<granflow::FieldFrame>(fields, 60,
                                                             [](const auto& s) { return s.sim_time() > 4.5; });
  ASSERT_TRUE(f) << "no FieldFrame past t = 4.5 tau; daemon log:\n" << daemon->err();
  const size_t nx = f->nx(), cells = nx * f->ny() * f->nz();
  ASSERT_EQ(nx, 4u);
  ASSERT_EQ(f->solid().size(), cells) << "the FieldFrame carries no solid array";
  long plate = 0;
  for (size_t c = 0; c < cells; ++c) {
    const size_t i = c % nx, k = c / (nx * f->ny());
    const float want = i < 2 ? 0.0f : k == 0 ? 1.0f : k == 1 ? 0.6f : 0.0f;
    EXPECT_NEAR(f->solid()[c], want, 1e-5) << "cell " << c << " (i " << i << ", k " << k << ")";
    if (want != 1.0f) continue;
    ++plate;
    EXPECT_EQ(f->phi()[c], 0.0f) << "plate cell " << c;
    for (int q = 0; q < 3; ++q) EXPECT_EQ(f->velocity()[3 * c + q], 0.0f) << "plate cell " << c;
    for (int q = 0; q < 6; ++q) EXPECT_EQ(f->stress()[6 * c + q], 0.0f) << "plate cell " << c;
  }
  EXPECT_EQ(plate, 2 * long(f->ny()));
  EXPECT_GT(f->phi()[0], 0.3f) << "material left of the plate";
  EXPECT_LT(f->stress()[2], 0.0f);
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_for(10), 0) << daemon->err();
}

TEST(DaemonCommands, TwoUnitsOnOneDomainDoNotCrossTalk) {
  const int domain = granflow::test::dds_domain::daemon_units;
  auto north = start_daemon(domain, "north", "config/tests/column_small.toml");
  auto south = start_daemon(domain, "south", "config/tests/column_small.toml");
  DaemonClient to_north(domain, "north"), to_south(domain, "south");
  ASSERT_TRUE(to_north.wait_for_daemon()) << north->err();
  ASSERT_TRUE(to_south.wait_for_daemon()) << south->err();
  ASSERT_TRUE(to_south.wait_state(20));

  auto ack = to_north.send(to_north.command(granflow::ORIFICE_OPEN));
  ASSERT_TRUE(ack && ack->accepted()) << north->err();
  EXPECT_EQ(ack->unit(), "north");
  auto north_state = to_north.state_after(1);
  ASSERT_TRUE(north_state);
  EXPECT_TRUE(north_state->orifice_open());

  // south: no ack on its topic, its state untouched (the next periodic state says so).
  granflow::CommandAck stray;
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_FALSE(granflow::test::take_all(to_south.acks(), stray)) << "an ack reached south's topic";
  auto south_state = to_south.wait_state(5);
  ASSERT_TRUE(south_state) << south->err();
  EXPECT_FALSE(south_state->orifice_open());
  EXPECT_EQ(south_state->last_accepted_seq(), 0u);
  EXPECT_EQ(south_state->unit(), "south");
  EXPECT_EQ(south->err().find("applied"), std::string::npos) << south->err();

  north->signal(SIGTERM);
  south->signal(SIGTERM);
  EXPECT_EQ(north->wait_for(10), 0) << north->err();
  EXPECT_EQ(south->wait_for(10), 0) << south->err();
}

TEST(DaemonCommands, NumericalFailureKeepsServingAndResetRecovers) {
  const int domain = granflow::test::dds_domain::daemon_failure;
  // A time step far above the stability limit, with the check that would refuse it switched off: the column
  // blows up after a few steps (a real instability, found by the solver's own checks).
  auto daemon = start_daemon(domain, "silo", "config/tests/column_small.toml",
                             {"--set", "numerics.check_dt_limit=false", "--set", kFailingDt, "--pace", kFailingPace,
                              "--status-hz", "4"});
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  auto failed = client.wait_status(30, [](const auto& s) { return s.health() == "failed"; });
  ASSERT_TRUE(failed) << daemon->err();
  std::printf("[failure] health failed at t = %.4g tau, step %llu: %s\n", failed->sim_time(),
              static_cast<unsigned long long>(failed->continuum_steps()), failed->health_message().c_str());
  EXPECT_NE(failed->health_message().find("step"), std::string::npos) << failed->health_message();
  EXPECT_TRUE(failed->health_message().find("cell") != std::string::npos ||
              failed->health_message().find("node") != std::string::npos)
      << "where: " << failed->health_message();

  // Still serving: status keeps coming, commands are answered (boundary changes refused until reset).
  auto later = client.wait_status(5, [&](const auto& s) { return s.wall_time() > failed->wall_time(); });
  ASSERT_TRUE(later) << "no Status after the failure";
  EXPECT_EQ(later->health(), "failed");
  EXPECT_EQ(later->continuum_steps(), failed->continuum_steps()) << "a failed model does not step";
  auto refused = client.send(client.command(granflow::ORIFICE_OPEN));
  ASSERT_TRUE(refused);
  EXPECT_FALSE(refused->accepted());
  EXPECT_NE(refused->reason().find("failed"), std::string::npos) << refused->reason();

  // reset: the scene restarts from t = 0 and the model steps again (health no longer failed).
  auto reset = client.send(client.command(granflow::RESET));
  ASSERT_TRUE(reset);
  EXPECT_TRUE(reset->accepted()) << reset->reason();
  EXPECT_EQ(reset->sim_time_applied(), 0.0);
  auto recovered = client.wait_status(10, [&](const auto& s) { return s.health() != "failed"; });
  ASSERT_TRUE(recovered) << daemon->err();
  EXPECT_LT(recovered->continuum_steps(), failed->continuum_steps());
  EXPECT_LT(recovered->sim_time(), failed->sim_time());
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_for(10), 0) << daemon->err();
}

TEST(DaemonCommands, AKilledClientDoesNotHarmTheDaemon) {
  const int domain = granflow::test::dds_domain::daemon_killed_client;
  auto daemon = start_daemon(domain, "silo", "config/tests/silo_small.toml", {"--pace", "0.1"});
  // A client process that sends commands as fast as it gets acks, killed mid-stream. Forked before this
  // process opens any participant (Fast DDS must not be inherited across fork).
  // Clients on UDP only, as granctl is: a SIGKILLed shared-memory client leaves its port behind, and a
  // new client that gets the same participant id then intermittently receives nothing (Fast DDS 2.9;
  // docs/dds.md, "Known problem"). That is a transport problem of its own, not what this test checks.
  granflow::dds::TransportConfig udp_only;
  udp_only.shared_memory = false;
  const pid_t chatty = fork();
  ASSERT_GE(chatty, 0);
  if (chatty == 0) {
    DaemonClient client(domain, "silo", "chatty", udp_only);
    if (!client.wait_for_daemon()) _exit(69);
    for (;;) {
      auto c = client.command(granflow::SET_PUSH_SPEED);  // silo_small has no plate: rejected, but answered
      c.push_speed(0.01);
      client.send(c, 5);
    }
  }
  std::this_thread::sleep_for(std::chrono::seconds(4));
  kill(chatty, SIGKILL);
  int status = 0;
  waitpid(chatty, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the chatty client exited by itself (" << status << ")";
  ASSERT_TRUE(daemon->running()) << daemon->err();

  DaemonClient client(domain, "silo", "", udp_only);
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  // (Once in eight runs on the loaded machine no Status came within 10 s of the match: 30 s allowed.)
  auto first = client.wait_status(30);
  ASSERT_TRUE(first) << daemon->err().substr(daemon->err().size() > 3000 ? daemon->err().size() - 3000 : 0);
  auto later = client.wait_status(10, [&](const auto& s) { return s.sim_time() > first->sim_time(); });
  ASSERT_TRUE(later) << "the daemon stopped stepping";
  EXPECT_EQ(later->health(), "ok") << later->health_message();
  auto ack = client.send(client.command(granflow::ORIFICE_CLOSE));
  ASSERT_TRUE(ack && ack->accepted());
  EXPECT_NE(daemon->err().find("from 'chatty'"), std::string::npos) << "the killed client's commands were answered";
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_for(10), 0) << daemon->err();
}
