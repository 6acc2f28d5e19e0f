#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <sstream>

#include "learning/experience_csv.hpp"
#include "learning/experience_memory.hpp"

namespace staygo::learning {
namespace {

std::vector<int> all_hours() {
  std::vector<int> h;
  for (int k = 0; k < 24; ++k) h.push_back(k);
  return h;
}

TEST(ExperienceMemory, KeepsTheHMostRecentPerPoiAndHourInCreationOrder) {
  ExperienceMemory m(2);
  // Mission 0..3 each visit POI 1 at hour 8 and POI 2 at hour 8 or 9.
  for (int mission = 0; mission < 4; ++mission) {
    const std::vector<Observation> obs{{1, 8, mission % 2 == 1}, {2, 8 + mission % 2, true}};
    EXPECT_EQ(m.record_mission(obs), mission);
  }
  // (1,8): missions 2,3 kept; (2,8): missions 0,2; (2,9): missions 1,3.
  const std::vector<Entry> expected{{2, 8, true, 0}, {2, 9, true, 1}, {1, 8, false, 2},
                                    {2, 8, true, 2}, {1, 8, true, 3}, {2, 9, true, 3}};
  EXPECT_EQ(m.entries(), expected);
  EXPECT_EQ(m.size(), 6u);
}

TEST(ExperienceMemory, InfiniteKeepsEverything) {
  ExperienceMemory m(std::nullopt);
  for (int mission = 0; mission < 50; ++mission) {
    const std::vector<Observation> obs{{3, 12, mission % 7 == 0}};
    m.record_mission(obs);
  }
  EXPECT_EQ(m.size(), 50u);
  const auto t = m.training_set({IntRange{1, 5}, {12}});
  ASSERT_EQ(t.rows(), 2);  // (3,12,0) x 42 and (3,12,1) x 8
  EXPECT_EQ(t.targets[0], 0);
  EXPECT_EQ(t.weights[0], 42);
  EXPECT_EQ(t.targets[1], 1);
  EXPECT_EQ(t.weights[1], 8);
}

TEST(ExperienceMemory, ContextFilterSelectsPlanPoisAndHours) {
  ExperienceMemory m(std::nullopt);
  const std::vector<Observation> obs{{1, 7, true}, {1, 8, false}, {2, 9, true},
                                     {3, 8, true}, {9, 8, false}, {2, 10, true}};
  m.record_mission(obs);
  const auto t = m.training_rows({IntRange{1, 3}, {8, 9}});
  ASSERT_EQ(t.rows(), 3);  // (1,8), (2,9), (3,8) in creation order
  EXPECT_EQ(t.features(0, 0), 1);
  EXPECT_EQ(t.features(0, 1), 8);
  EXPECT_EQ(t.features(1, 0), 2);
  EXPECT_EQ(t.features(1, 1), 9);
  EXPECT_EQ(t.features(2, 0), 3);
  EXPECT_EQ(t.targets[2], 1);
  EXPECT_EQ(m.training_set({IntRange{4, 8}, {8}}).rows(), 0);
  EXPECT_EQ(m.training_set({IntRange{1, 100}, {8}}).entries(), 3);
}

TEST(ExperienceMemory, AggregatedRowsCountTheSameEntries) {
  ExperienceMemory m(5);
  std::uint64_t x = 12345;
  for (int mission = 0; mission < 20; ++mission) {
    std::vector<Observation> obs;
    for (int poi = 1; poi <= 10; ++poi) {
      x = x * 6364136223846793005ULL + 1442695040888963407ULL;
      obs.push_back({poi, 8 + static_cast<int>((x >> 33) % 2), ((x >> 40) % 3) == 0});
    }
    m.record_mission(obs);
  }
  const ContextFilter f{IntRange{1, 10}, all_hours()};
  const auto agg = m.training_set(f);
  const auto rows = m.training_rows(f);
  EXPECT_EQ(agg.entries(), static_cast<double>(rows.rows()));
  EXPECT_EQ(agg.entries(), static_cast<double>(m.size()));
  // Same count of each (poi, hour, event).
  for (Eigen::Index r = 0; r < agg.rows(); ++r) {
    int count = 0;
    for (Eigen::Index k = 0; k < rows.rows(); ++k)
      count += rows.features(k, 0) == agg.features(r, 0) &&
               rows.features(k, 1) == agg.features(r, 1) && rows.targets[k] == agg.targets[r];
    EXPECT_EQ(count, agg.weights[r]);
  }
}

TEST(ExperienceMemory, ResetKeepsOnlyTheLastMission) {
  ExperienceMemory m(12);
  m.record_mission(std::vector<Observation>{{1, 8, true}, {2, 8, true}});
  m.record_mission(std::vector<Observation>{{1, 8, false}, {3, 9, false}});
  m.reset_to_last_mission();
  const std::vector<Entry> expected{{1, 8, false, 1}, {3, 9, false, 1}};
  EXPECT_EQ(m.entries(), expected);
  EXPECT_EQ(m.training_set({IntRange{1, 3}, {8, 9}}).targets.sum(), 0);
  // The next mission continues the numbering.
  EXPECT_EQ(m.record_mission(std::vector<Observation>{{1, 8, true}}), 2);
}

// The memory against a plain model (each key's entries in a vector, the oldest erased beyond
// H), over many missions with resets in between: the same entries and the same training rows.
TEST(ExperienceMemory, MatchesAPlainModelOverManyMissionsAndResets) {
  for (std::optional<int> h :
       {std::optional<int>(1), std::optional<int>(3), std::optional<int>()}) {
    ExperienceMemory m(h);
    std::vector<Entry> model;  // oldest first
    std::uint64_t state = 12345;
    auto next = [&] {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return state >> 33;
    };
    for (std::int64_t mission = 0; mission < 60; ++mission) {
      std::vector<Observation> obs;
      for (int k = 0; k < 6; ++k)
        obs.push_back(
            {1 + static_cast<int>(next() % 4), 8 + static_cast<int>(next() % 2), next() % 3 == 0});
      EXPECT_EQ(m.record_mission(obs), mission);
      for (const auto& o : obs) {
        model.push_back({o.poi, o.hour, o.event, mission});
        if (h) {
          int same = 0;
          for (const auto& e : model) same += e.poi == o.poi && e.hour == o.hour;
          if (same > *h) {
            model.erase(std::find_if(model.begin(), model.end(), [&](const Entry& e) {
              return e.poi == o.poi && e.hour == o.hour;
            }));
          }
        }
      }
      if (next() % 7 == 0) {
        m.reset_to_last_mission();
        std::erase_if(model, [&](const Entry& e) { return e.mission != mission; });
      }
      ASSERT_EQ(m.entries(), model) << "mission " << mission;
      ASSERT_EQ(m.size(), model.size());
      const auto rows = m.training_set({IntRange{1, 4}, {8, 9}});
      EXPECT_EQ(rows.entries(), static_cast<double>(model.size()));
    }
  }
}

// A memory given another limit is the memory created with it and fed the same missions, or the
// change is refused and nothing changes.
TEST(ExperienceMemory, ChangeLimitEqualsAMemoryCreatedSoOrRefuses) {
  const std::vector<std::vector<Observation>> missions{
      {{1, 8, true}, {2, 8, false}}, {{1, 8, false}, {2, 9, true}}, {{1, 8, true}, {2, 8, true}}};
  ExperienceMemory unlimited(std::nullopt);
  for (std::size_t m = 0; m < 2; ++m) unlimited.record_mission(missions[m]);
  // Two missions: no key holds more than 2.
  EXPECT_FALSE(unlimited.change_limit(0));
  ASSERT_TRUE(unlimited.change_limit(2));
  ExperienceMemory direct(2);
  for (std::size_t m = 0; m < 2; ++m) direct.record_mission(missions[m]);
  unlimited.record_mission(missions[2]);
  direct.record_mission(missions[2]);
  EXPECT_EQ(unlimited.entries(), direct.entries());
  EXPECT_EQ(unlimited.size(), 5u);  // (1, 8) dropped its oldest
  // H = 2 has dropped an entry that H = 3 would keep.
  EXPECT_FALSE(unlimited.change_limit(3));
  EXPECT_EQ(unlimited.per_key_limit(), 2);
  // (1, 8) holds 3 entries: H = 2 is refused, H = 3 taken.
  ExperienceMemory three(std::nullopt);
  for (const auto& m : missions) three.record_mission(m);
  EXPECT_FALSE(three.change_limit(2));
  EXPECT_EQ(three.size(), 6u);
  EXPECT_TRUE(three.change_limit(3));
  EXPECT_EQ(three.per_key_limit(), 3);
}

TEST(ExperienceMemory, LoadAppliesHAndChecksEntries) {
  ExperienceMemory m(1);
  const std::vector<Entry> stored{{1, 8, true, 0}, {1, 8, false, 1}, {2, 8, true, 1}};
  ASSERT_TRUE(m.load(stored));
  const std::vector<Entry> expected{{1, 8, false, 1}, {2, 8, true, 1}};
  EXPECT_EQ(m.entries(), expected);
  EXPECT_EQ(m.last_mission(), 1);
  EXPECT_FALSE(m.load(std::vector<Entry>{{0, 8, true, 0}}));
  EXPECT_FALSE(m.load(std::vector<Entry>{{1, 24, true, 0}}));
  EXPECT_FALSE(m.load(std::vector<Entry>{{1, 8, true, 2}, {1, 8, true, 1}}));
}

TEST(ContextHours, FromStartToStartPlusOpTimeWrappingAtMidnight) {
  EXPECT_EQ(context_hours(8 * 3600.0, 1800), std::vector<int>({8}));
  EXPECT_EQ(context_hours(8 * 3600.0 + 1800, 1800), std::vector<int>({8, 9}));
  EXPECT_EQ(context_hours(11 * 3600.0 + 3000, 1800), std::vector<int>({11, 12}));
  EXPECT_EQ(context_hours(23 * 3600.0 + 3000, 1800), std::vector<int>({23, 0}));
  EXPECT_EQ(context_hours(10 * 3600.0, 3 * 3600.0), std::vector<int>({10, 11, 12, 13}));
  EXPECT_EQ(context_hours(0, 48 * 3600.0).size(), 24u);
}

TEST(ExperienceCsv, ParsesAndRoundTrips) {
  std::istringstream in("poi,hour,event\n1,8,1\n\n 2 , 9 , 0 \n");
  const auto e = parse_experience_csv(in, "x.csv");
  ASSERT_TRUE(e) << e.error().message;
  const std::vector<Entry> expected{{1, 8, true, 0}, {2, 9, false, 0}};
  EXPECT_EQ(*e, expected);
  std::ostringstream out;
  write_experience_csv(out, *e, true);
  EXPECT_EQ(out.str(), "poi,hour,event,mission\n1,8,1,0\n2,9,0,0\n");
  std::istringstream again(out.str());
  EXPECT_EQ(*parse_experience_csv(again, "y.csv"), expected);
}

TEST(ExperienceCsv, ErrorsNameFileAndLine) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"poi,hour\n1,2\n", "x.csv:1: header"},
      {"poi,hour,event\n0,8,1\n", "x.csv:2: poi 0"},
      {"poi,hour,event\n1,8,1\n1,24,0\n", "x.csv:3: hour 24"},
      {"poi,hour,event\n1,-1,0\n", "x.csv:2: hour -1"},
      {"poi,hour,event\n1,8,2\n", "x.csv:2: event '2'"},
      {"poi,hour,event\n1,x,0\n", "x.csv:2: hour 'x'"},
      {"poi,hour,event\n1.5,8,0\n", "x.csv:2: poi '1.5'"},
      {"poi,hour,event\n1,8\n", "x.csv:2: 2 fields"},
      {"", "x.csv: empty"},
      {"poi,hour,event\n10001,8,0\n", "x.csv:2: poi 10001 is outside 1..10000"},
      {"poi,hour,event\n4294967298,8,0\n", "x.csv:2: poi 4294967298 is outside"},
      {"poi,hour,event\n2,4294967304,0\n", "x.csv:2: hour 4294967304 is outside 0-23"},
      {"\xEF\xBB\xBFpoi,hours,event\n", "x.csv:1: header must be"},
  };
  for (const auto& [text, message] : cases) {
    std::istringstream in(text);
    const auto e = parse_experience_csv(in, "x.csv");
    ASSERT_FALSE(e) << text;
    EXPECT_EQ(e.error().message.rfind(message, 0), 0u) << e.error().message;
  }
}

}  // namespace
}  // namespace staygo::learning
