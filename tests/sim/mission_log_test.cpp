#include "sim/mission_log.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace staygo::sim {
namespace {

MissionLog sample() {
  MissionLog log{"paper", "abc123", 4, 28800.0, 30000.25, {}};
  for (int poi = 1; poi <= 3; ++poi) {
    log.visits.push_back({poi, 8, 28800.0 + 20.1 * poi,
                          poi % 2 ? policies::Decision::go : policies::Decision::wait, poi == 2,
                          10.0, 14.123456789012345});
  }
  return log;
}

std::string text_of(const MissionLog& log) {
  std::ostringstream out;
  write_mission_log(out, log);
  return out.str();
}

Expected<MissionLog> parse(const std::string& text, int pois = 3) {
  std::istringstream in(text);
  return parse_mission_log(in, "m.csv", pois);
}

TEST(MissionLog, RoundTripsExactly) {
  const auto log = sample();
  const auto back = parse(text_of(log));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->fingerprint, "abc123");
  EXPECT_EQ(back->day, 4);
  EXPECT_EQ(back->end_clock_s, 30000.25);
  ASSERT_EQ(back->visits.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back->visits[i].clock_s, log.visits[i].clock_s);
    EXPECT_EQ(back->visits[i].penalty_s, log.visits[i].penalty_s);
    EXPECT_EQ(back->visits[i].decision, log.visits[i].decision);
    EXPECT_EQ(back->visits[i].event, log.visits[i].event);
  }
}

TEST(MissionLog, RejectsBadInputNamingTheLine) {
  const auto good = text_of(sample());
  // Truncated: the last row cut off.
  const auto cut = good.substr(0, good.rfind('\n', good.size() - 2) + 1);
  EXPECT_NE(parse(cut).error().message.find("truncated"), std::string::npos);
  // A row cut mid-line.
  EXPECT_NE(parse(good.substr(0, good.size() - 40)).error().message.find("m.csv:4"),
            std::string::npos);
  // POI not in the plan.
  EXPECT_NE(parse(good, 2).error().message.find("not in the plan"), std::string::npos);
  // Clock going backwards.
  auto back = sample();
  back.visits[2].clock_s = back.visits[1].clock_s - 1;
  EXPECT_NE(parse(text_of(back)).error().message.find("m.csv:4: clock_s goes backwards"),
            std::string::npos);
  // A wrong header.
  EXPECT_NE(parse("poi,hour,event\n1,8,0\n").error().message.find("m.csv:1"), std::string::npos);
  // Empty.
  EXPECT_FALSE(parse(""));
}

TEST(MissionLog, DayAndClocksAreBoundedNotWrapped) {
  const std::string good = text_of(sample());
  const auto with_day = [&](const std::string& day) {
    std::string text = good;
    std::size_t at = 0;
    while ((at = text.find(",abc123,4,", at)) != std::string::npos) {
      text.replace(at, 10, ",abc123," + day + ",");
      at += 8 + day.size();
    }
    return text;
  };
  ASSERT_TRUE(parse(with_day("7")));
  for (const char* bad : {"4294967296", "2147483648", "99999999999999999999", "-1"}) {
    auto r = parse(with_day(bad));
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error().message.find("m.csv:2: day"), std::string::npos) << r.error().message;
  }
  auto bom = parse("\xEF\xBB\xBF" + good);
  EXPECT_TRUE(bom) << bom.error().message;
}

}  // namespace
}  // namespace staygo::sim
