#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <sstream>

#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::world {
namespace {

using ::testing::HasSubstr;

// paper-setup §4 re-implemented straight, without the library's World, SplitMix64 or Trace: the
// generator (Steele-Lea-Flood constants), the 53-bit unit draw and the paper's rules.
struct RefRng {
  std::uint64_t s;
  std::uint64_t next() {
    s += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = s;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
};
double ref_p(bool changing, int day, int poi, int hour) {
  bool red = poi >= 21 && poi <= 45;
  if (changing && day >= 21) red = !red;
  const bool midday = hour >= 12 && hour <= 15;
  return red == midday ? 0.1 : 0.6;
}
std::vector<bool> ref_trace(bool changing, std::uint64_t seed) {
  RefRng rng{seed};
  std::vector<bool> events;
  const int days = changing ? 41 : 31;
  for (int day = 0; day < days; ++day)
    for (int poi = 1; poi <= 50; ++poi)
      for (int hour = 0; hour < 24; ++hour)
        events.push_back(static_cast<double>(rng.next() >> 11) / 9007199254740992.0 <
                         ref_p(changing, day, poi, hour));
  return events;
}

TEST(GenerateTrace, MatchesAStraightReimplementationBitForBit) {
  for (const bool changing : {false, true}) {
    const auto world = builtin_world(changing ? "changing" : "stable");
    ASSERT_TRUE(world);
    for (std::uint64_t seed : {0ULL, 1ULL, 19ULL, 0xFFFFFFFFFFFFFFFFULL}) {
      const auto trace = generate_trace(*world, seed);
      const auto ref = ref_trace(changing, seed);
      ASSERT_EQ(trace.day_count(), changing ? 41 : 31);
      ASSERT_EQ(trace.poi_count(), 50);
      std::size_t i = 0, events = 0;
      for (int day = 0; day < trace.day_count(); ++day)
        for (int poi = 1; poi <= 50; ++poi)
          for (int hour = 0; hour < 24; ++hour, ++i) {
            ASSERT_EQ(trace.event(day, poi, hour), ref[i]) << day << " " << poi << " " << hour;
            events += ref[i];
          }
      EXPECT_GT(events, 0u);
    }
  }
}

TEST(GenerateTrace, StableAndChangingAgreeUntilDay20) {
  const auto stable = builtin_world("stable");
  const auto changing = builtin_world("changing");
  ASSERT_TRUE(stable && changing);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto a = generate_trace(*stable, seed);
    const auto b = generate_trace(*changing, seed);
    int after_change_differences = 0;
    for (int day = 0; day < 41; ++day)
      for (int poi = 1; poi <= 50; ++poi)
        for (int hour = 0; hour < 24; ++hour) {
          if (day <= 20) {
            ASSERT_EQ(a.event(day, poi, hour), b.event(day, poi, hour)) << seed << " " << day;
          } else if (day < 31) {
            after_change_differences += a.event(day, poi, hour) != b.event(day, poi, hour);
          }
        }
    EXPECT_GT(after_change_differences, 0) << seed;
  }
}

TEST(GenerateTrace, DifferentSeedsDiffer) {
  const auto w = builtin_world("stable");
  EXPECT_FALSE(generate_trace(*w, 0) == generate_trace(*w, 1));
  EXPECT_TRUE(generate_trace(*w, 5) == generate_trace(*w, 5));
}

std::string to_csv(const Trace& t) {
  std::ostringstream out;
  write_trace_csv(out, t);
  return out.str();
}
Expected<Trace> from_csv(const std::string& text) {
  std::istringstream in(text);
  return parse_trace_csv(in, "t.csv");
}

TEST(TraceCsv, WritesHeaderThenCellsInLoopOrder) {
  Trace t(2, 1);
  t.set_event(1, 1, 23, true);
  const auto csv = to_csv(t);
  EXPECT_EQ(csv.substr(0, 28), "day,poi,hour,event\n0,1,0,0\n0");
  EXPECT_THAT(csv, ::testing::EndsWith("1,1,22,0\n1,1,23,1\n"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 24);
}

TEST(TraceCsv, RoundTripsTheBuiltinTraces) {
  const auto t = generate_trace(*builtin_world("changing"), 7);
  const auto back = from_csv(to_csv(t));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_TRUE(*back == t);
}

RC_GTEST_PROP(TraceCsv, RoundTripIsIdentity, ()) {
  const int days = *rc::gen::inRange(1, 5);
  const int pois = *rc::gen::inRange(1, 6);
  Trace t(days, pois);
  for (int d = 0; d < days; ++d)
    for (int p = 1; p <= pois; ++p)
      for (int h = 0; h < 24; ++h) t.set_event(d, p, h, *rc::gen::arbitrary<bool>());
  const auto back = from_csv(to_csv(t));
  RC_ASSERT(back.has_value());
  RC_ASSERT(*back == t);
}

TEST(TraceCsv, AcceptsRowsInAnyOrder) {
  std::string text = "day,poi,hour,event\n";
  for (int h = 23; h >= 0; --h) text += fmt::format("0,1,{},{}\n", h, h == 3 ? 1 : 0);
  const auto t = from_csv(text);
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_TRUE(t->event(0, 1, 3));
  EXPECT_FALSE(t->event(0, 1, 4));
}

TEST(TraceCsv, ErrorsNameTheLine) {
  Trace t(1, 2);
  const auto good = to_csv(t);  // 48 rows, lines 2..49
  auto msg = [](const std::string& text) {
    const auto r = from_csv(text);
    return r ? std::string("(parsed)") : r.error().message;
  };
  EXPECT_THAT(msg("day,poi,hr,event\n0,1,0,0\n"), HasSubstr("t.csv:1: expected the header"));
  EXPECT_THAT(msg(good + "0,2,5,1\n"),
              HasSubstr("t.csv:50: day 0, poi 2, hour 5 is given twice (first on line 31)"));
  // Drop line 10 (day 0, poi 1, hour 8).
  std::string gap;
  std::istringstream in(good);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (n != 10) gap += line + "\n";
  EXPECT_THAT(msg(gap), HasSubstr("t.csv:10: missing the row for day 0, poi 1, hour 8"));
  EXPECT_THAT(msg(good + "0,1,x,1\n"), HasSubstr("t.csv:50: hour is not a whole number"));
  EXPECT_THAT(msg(good + "0,1,24,1\n"), HasSubstr("t.csv:50: hour 24 is outside 0..23"));
  EXPECT_THAT(msg(good + "0,1,3,2\n"), HasSubstr("t.csv:50: event 2 is not 0 or 1"));
  EXPECT_THAT(msg(good + "0,0,3,1\n"), HasSubstr("t.csv:50: poi 0"));
  EXPECT_THAT(msg(good + "0,1,3\n"), HasSubstr("t.csv:50: expected 4 fields"));
  EXPECT_THAT(msg("day,poi,hour,event\n"), HasSubstr("no rows"));
  EXPECT_THAT(msg(""), HasSubstr("t.csv: empty"));
}

}  // namespace
}  // namespace staygo::world
