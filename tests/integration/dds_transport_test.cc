// DDS transports: two real processes exchange seed-silo-sized FieldFrames
// over the loopback-only transports; profiles cannot turn the built-in
// transports back on; a broken profile is a config error. Runs inside a
// private network namespace (deploy/netns-launch).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "dds/participant.hh"
#include "dds/reply_readers.hh"
#include "granflow.h"
#include "model/errors.hh"
#include "support/dds_domains.hh"
#include "support/process.hh"
#include "support/temp_dir.hh"

namespace fdds = eprosima::fastdds::dds;
using granflow::dds::Participant;
using granflow::dds::TopicKind;
using granflow::dds::TransportConfig;

TEST(DdsTransport, FieldFramesReachAnotherProcess) {
  const int domain = granflow::test::dds_domain::transport_frames;
  constexpr int frames = 10;
  constexpr std::size_t cells = 34'000;  // ~1.5 MB per frame: the seed silo with 20 y layers
  Participant participant(domain, "dds_transport_test", TransportConfig{});
  fdds::DataReader* reader = participant.create_reader("u1", TopicKind::fields);

  granflow::test::ProcessResult source;
  std::thread child([&] {
    source = granflow::test::run_process(
        {DDS_FRAME_SOURCE, std::to_string(domain), "u1", std::to_string(frames), std::to_string(cells)});
  });

  granflow::FieldFrame frame;
  fdds::SampleInfo info;
  int received = 0;
  uint64_t last_step = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(40);
  while (last_step + 1 < frames && std::chrono::steady_clock::now() < deadline) {
    if (!reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(1, 0))) continue;
    while (reader->take_next_sample(&frame, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++received;
      ASSERT_EQ(frame.phi().size(), cells);
      ASSERT_EQ(frame.stress().size(), 6 * cells);
      EXPECT_FLOAT_EQ(frame.phi()[cells - 1], static_cast<float>(frame.step() + (cells - 1) * 1e-6));
      EXPECT_EQ(frame.velocity()[7], -static_cast<float>(frame.step()));
      EXPECT_EQ(frame.stress()[6 * 100 + 4], 4.0f);
      if (received > 1) {
        EXPECT_GT(frame.step(), last_step);
      }
      last_step = frame.step();
    }
  }
  child.join();
  EXPECT_EQ(source.exit_code, 0) << source.err;
  EXPECT_EQ(last_step, frames - 1) << "the last frame must arrive (reliable, keep-last 1)";
  EXPECT_GE(received, 1);
}

// The replier's view of who can hear its acks: the ack writer's ReplyReaders
// knows the requester's reader (by the participant that sent the command)
// once matched, and forgets it when the reader goes.
TEST(DdsTransport, ReplyReadersKnowTheRequestersAckReader) {
  const int domain = granflow::test::dds_domain::transport_reply_readers;
  granflow::dds::ReplyReaders ack_readers;
  Participant replier(domain, "replier", TransportConfig{});
  fdds::DataWriter* acks = replier.create_writer("u1", TopicKind::ack, &ack_readers);
  fdds::DataReader* commands = replier.create_reader("u1", TopicKind::command);

  Participant requester(domain, "requester", TransportConfig{});
  fdds::DataReader* requester_acks = requester.create_reader("u1", TopicKind::ack);
  fdds::DataWriter* requester_commands = requester.create_writer("u1", TopicKind::command);
  fdds::PublicationMatchedStatus matched{};
  for (int i = 0; i < 1000 && matched.current_count == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    requester_commands->get_publication_matched_status(matched);
  }
  ASSERT_EQ(matched.current_count, 1);
  granflow::BoundaryCommand command;
  command.unit("u1");
  command.source("test");
  command.seq(1);
  ASSERT_TRUE(requester_commands->write(&command));
  fdds::SampleInfo info;
  ASSERT_TRUE(commands->wait_for_unread_message(eprosima::fastrtps::Duration_t(10, 0)));
  ASSERT_EQ(commands->take_next_sample(&command, &info), ReturnCode_t::RETCODE_OK);
  const auto sender = granflow::dds::sender_of(info);
  EXPECT_EQ(sender, requester.native().guid().guidPrefix);
  EXPECT_TRUE(ack_readers.wait_for_reader_of(sender, std::chrono::seconds(10)));
  EXPECT_FALSE(ack_readers.has_reader_of(replier.native().guid().guidPrefix)) << "no ack reader of its own";

  requester.delete_reader(requester_acks);
  bool gone = false;
  for (int i = 0; i < 1000 && !gone; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    gone = !ack_readers.has_reader_of(sender);
  }
  EXPECT_TRUE(gone) << "a deleted reader is unmatched";
  replier.delete_writer(acks);  // before ack_readers goes out of scope
}

TEST(DdsTransport, ProfilesCannotEnableBuiltinTransports) {
  granflow::test::TempDir tmp;
  const std::string profile = tmp.file("profiles.xml");
  std::ofstream(profile) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="builtin_on" is_default_profile="true">
    <rtps><useBuiltinTransports>true</useBuiltinTransports></rtps>
  </participant>
</profiles>
)";
  TransportConfig config;
  config.profiles_file = profile;
  Participant participant(granflow::test::dds_domain::transport_profiles, "profile_test", config);
  const auto qos = participant.native().get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 2u);  // shared memory + UDPv4 on 127.0.0.1
}

TEST(DdsTransport, BrokenProfileIsAConfigError) {
  granflow::test::TempDir tmp;
  const std::string profile = tmp.file("broken.xml");
  std::ofstream(profile) << "<profiles><participant";
  TransportConfig config;
  config.profiles_file = profile;
  EXPECT_THROW(Participant(granflow::test::dds_domain::transport_profiles, "broken", config), granflow::ConfigError);
  config.profiles_file = tmp.file("missing.xml");
  EXPECT_THROW(Participant(granflow::test::dds_domain::transport_profiles, "missing", config), granflow::ConfigError);
}

TEST(DdsTransport, BadConfigValuesAreConfigErrors) {
  TransportConfig config;
  config.interfaces = {"eth0"};
  EXPECT_THROW(granflow::dds::validate(config), granflow::ConfigError);
  config = TransportConfig{};
  config.participant_slots = 0;
  EXPECT_THROW(granflow::dds::validate(config), granflow::ConfigError);
  EXPECT_THROW(granflow::dds::validate_unit_name("silo/1"), granflow::ConfigError);
  EXPECT_THROW(granflow::dds::validate_domain_id(233), granflow::ConfigError);
}
