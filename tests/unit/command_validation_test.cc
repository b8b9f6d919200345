// Validation of boundary commands (the daemon's integration tests send them
// over DDS; here each rule alone).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dds/command_validation.hh"

namespace {

granflow::dds::CommandContext context() {
  return {.unit = "silo", .has_plate = true, .plate_height = 0, .plate_z_max = 20, .container_width = 150,
          .orifice_center = 75, .failed = false};
}

granflow::BoundaryCommand command(granflow::CommandKind kind, uint64_t seq = 1) {
  granflow::BoundaryCommand c;
  c.unit("silo");
  c.source("op");
  c.seq(seq);
  c.kind(kind);
  return c;
}

std::string reject(const granflow::BoundaryCommand& c, const granflow::dds::CommandContext& ctx = context(),
                   const granflow::dds::SeqHistory& h = granflow::dds::SeqHistory()) {
  return granflow::dds::command_rejection(c, ctx, h);
}

}  // namespace

TEST(CommandValidation, ValidCommandsPass) {
  for (auto k : {granflow::ORIFICE_OPEN, granflow::ORIFICE_CLOSE, granflow::PAUSE, granflow::RESUME, granflow::RESET})
    EXPECT_EQ(reject(command(k)), "");
  auto push = command(granflow::SET_PUSH_SPEED);
  push.push_speed(0.05);
  EXPECT_EQ(reject(push), "");
  push.push_speed(0);  // stopping the plate at the base is fine
  EXPECT_EQ(reject(push), "");
}

TEST(CommandValidation, EachRuleRejects) {
  auto c = command(granflow::ORIFICE_OPEN);
  c.unit("north");
  EXPECT_NE(reject(c).find("unit 'north'"), std::string::npos);
  c = command(granflow::ORIFICE_OPEN, 0);
  EXPECT_NE(reject(c).find("seq must be >= 1"), std::string::npos);
  c = command(granflow::ORIFICE_OPEN);
  c.source("");
  EXPECT_NE(reject(c).find("source"), std::string::npos);
  EXPECT_NE(reject(command(static_cast<granflow::CommandKind>(99))).find("unknown command kind 99"), std::string::npos);

  auto push = command(granflow::SET_PUSH_SPEED);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), -HUGE_VAL}) {
    push.push_speed(bad);
    EXPECT_NE(reject(push).find("not a finite number"), std::string::npos);
  }
  push.push_speed(1e9);
  EXPECT_NE(reject(push).find("outside"), std::string::npos);
  push.push_speed(-0.01);  // plate at 0: down is outside [0, z_max]
  EXPECT_NE(reject(push).find("outside [0, 20] d"), std::string::npos);
  auto top = context();
  top.plate_height = 20;
  push.push_speed(0.01);
  EXPECT_NE(reject(push, top).find("highest position"), std::string::npos);
  push.push_speed(-0.01);
  EXPECT_EQ(reject(push, top), "");
  auto no_plate = context();
  no_plate.has_plate = false;
  EXPECT_NE(reject(push, no_plate).find("no pushed section"), std::string::npos);

  auto open = command(granflow::ORIFICE_OPEN);
  open.orifice_width(200);
  EXPECT_NE(reject(open).find("does not fit"), std::string::npos);
  open.orifice_width(-1);
  EXPECT_NE(reject(open).find(">= 0"), std::string::npos);
}

TEST(CommandValidation, DuplicateSeqsPerSource) {
  granflow::dds::SeqHistory h;
  h.record("op", 3);
  EXPECT_NE(reject(command(granflow::PAUSE, 3), context(), h).find("already seen"), std::string::npos);
  EXPECT_NE(reject(command(granflow::PAUSE, 2), context(), h).find("already seen"), std::string::npos);
  EXPECT_EQ(reject(command(granflow::PAUSE, 4), context(), h), "");
  auto other = command(granflow::PAUSE, 1);
  other.source("other");
  EXPECT_EQ(reject(other, context(), h), "") << "seqs are per source";
}

TEST(CommandValidation, AFailedModelTakesOnlyResetPauseResume) {
  auto failed = context();
  failed.failed = true;
  EXPECT_NE(reject(command(granflow::ORIFICE_OPEN), failed).find("failed"), std::string::npos);
  EXPECT_EQ(reject(command(granflow::RESET), failed), "");
  EXPECT_EQ(reject(command(granflow::PAUSE), failed), "");
}

TEST(CommandValidation, SourcesMustBeShortPrintableUtf8) {
  auto c = command(granflow::PAUSE);
  c.source(std::string(granflow::dds::kMaxSourceBytes, 'a'));
  EXPECT_EQ(reject(c), "");
  c.source(std::string(10'000, 'a'));
  EXPECT_NE(reject(c).find("source is 10000 bytes, longer than"), std::string::npos);
  EXPECT_LT(reject(c).size(), 200u) << "the reason quotes only the start of a long source";
  for (const char* bad : {"op\xff", "op\xc0\xaf" /* overlong '/' */, "op\xed\xa0\x80" /* surrogate */, "op\n",
                          "op\x7f", "op\xc2\x85" /* C1 NEL */, "op\xe2\x82" /* cut short */}) {
    c.source(bad);
    const std::string why = reject(c);
    EXPECT_NE(why.find("is not printable UTF-8"), std::string::npos) << granflow::dds::printable(bad);
    EXPECT_EQ(why.find('\xff'), std::string::npos);
  }
  c.source("Bediener \xc3\xb6" "\xe2\x82\xac \xf0\x9f\x98\x80");  // ö € and an emoji: printable UTF-8
  EXPECT_EQ(reject(c), "");
  EXPECT_EQ(granflow::dds::printable("op\xff\n"), "op\\xff\\x0a");
  EXPECT_EQ(granflow::dds::printable(std::string(100, 'a'), 10), "aaaaaaaaaa... (100 bytes)");
  auto foreign = command(granflow::PAUSE);
  foreign.unit(std::string(10'000, '\xfe'));
  const std::string why = reject(foreign);
  EXPECT_NE(why.find("is not this daemon's unit 'silo'"), std::string::npos);
  EXPECT_LT(why.size(), 200u);
  EXPECT_EQ(why.find('\xfe'), std::string::npos);
}

TEST(SeqHistory, ForgetsTheLeastRecentlyHeardSourcePastItsCapacity) {
  granflow::dds::SeqHistory h(3);
  h.record("a", 5);
  h.record("b", 1);
  h.record("c", 1);
  h.record("a", 2);  // a heard again (the highest seq stays): b is now the least recent
  EXPECT_EQ(h.last("a"), 5u);
  h.record("d", 7);
  EXPECT_EQ(h.size(), 3u);
  EXPECT_EQ(h.forgotten(), 1u);
  EXPECT_EQ(h.last("b"), 0u) << "b forgotten";
  EXPECT_EQ(h.last("a"), 5u);
  EXPECT_EQ(h.last("c"), 1u);
  EXPECT_EQ(h.last("d"), 7u);
  for (int i = 0; i < 100'000; ++i) h.record("flood" + std::to_string(i), 1);
  EXPECT_EQ(h.size(), 3u) << "bounded whatever the number of sources";
  EXPECT_EQ(h.last("flood99999"), 1u);
  EXPECT_EQ(h.last("a"), 0u);
  h.clear();
  EXPECT_EQ(h.size(), 0u);
}
