// Progress: the bar and line texts (rate, ETA), and the redraw throttling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli/progress.hh"

namespace granflow {
namespace {

TEST(Progress, Clock) {
  EXPECT_EQ(format_clock(5), "0:05");
  EXPECT_EQ(format_clock(65.4), "1:05");
  EXPECT_EQ(format_clock(3725), "1:02:05");
  EXPECT_EQ(format_clock(NAN), "--:--");
  EXPECT_EQ(format_clock(-1), "--:--");
}

TEST(Progress, BarShowsFractionRateAndEta) {
  // 5 of 10 tau in 2 s: 2.5 tau/s, 2 s to go.
  const std::string bar = format_progress_bar(5, 10, 2, 20);
  EXPECT_EQ(bar.substr(0, 22), "[##########..........]") << bar;
  EXPECT_NE(bar.find("5.00 / 10 tau"), std::string::npos) << bar;
  EXPECT_NE(bar.find("2.5 tau/s"), std::string::npos) << bar;
  EXPECT_NE(bar.find("ETA 0:02"), std::string::npos) << bar;
}

TEST(Progress, BeforeAnyTimeTheEtaIsUnknown) {
  EXPECT_NE(format_progress_bar(0, 10, 0).find("ETA --:--"), std::string::npos);
}

TEST(Progress, LineText) {
  EXPECT_EQ(format_progress_line(2.5, 10, 5), "t = 2.5 / 10 tau (25%), 0.5 tau/s, ETA 0:15");
}

/// Everything a Progress in `mode` wrote to its stream.
std::string output_of(Progress::Mode mode, void (*drive)(Progress&)) {
  char* buf = nullptr;
  size_t size = 0;
  std::FILE* out = open_memstream(&buf, &size);
  {
    Progress p(mode, 10, out);
    drive(p);
  }
  std::fclose(out);
  std::string s(buf, size);
  std::free(buf);
  return s;
}

TEST(Progress, BarRedrawsInPlaceAtMostEveryTenthSecond) {
  const std::string s = output_of(Progress::Mode::Bar, [](Progress& p) {
    p.update(1, 0.00);
    p.update(2, 0.05);  // too soon: not drawn
    p.update(3, 0.20);
    p.finish(10, 0.5);
  });
  EXPECT_EQ(std::count(s.begin(), s.end(), '\r'), 3) << s;
  EXPECT_EQ(s.find("2.00 / 10"), std::string::npos) << s;
  EXPECT_NE(s.find("10.00 / 10"), std::string::npos) << s;
  EXPECT_EQ(s.back(), '\n');
}

TEST(Progress, BarLineIsEndedIfTheRunStopsEarly) {
  const std::string s = output_of(Progress::Mode::Bar, [](Progress& p) { p.update(1, 0); });
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.back(), '\n');
}

TEST(Progress, QuietWritesNothing) {
  EXPECT_EQ(output_of(Progress::Mode::Quiet,
                      [](Progress& p) {
                        p.update(1, 0);
                        p.finish(10, 1);
                      }),
            "");
}

TEST(Progress, QuietFlagWins) { EXPECT_EQ(Progress::mode_for_stderr(true), Progress::Mode::Quiet); }

}  // namespace
}  // namespace granflow
