// Worlds that change over days: the built-in benchmark worlds against the formulas of their
// definition (written out again here, independently of the TOML files), the schedule's
// interpolation on small hand-checked worlds, and its errors.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mission/plan.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::world {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

// paper-setup §4's stable world: a cell is high (0.6) on red POIs outside 12:00-15:59 and on
// green POIs inside, low (0.1) elsewhere.
bool high_cell(int poi, int hour) {
  const bool red = poi >= 21 && poi <= 45;
  const bool midday = hour >= 12 && hour <= 15;
  return red != midday;
}
double stable_p(int poi, int hour) { return high_cell(poi, hour) ? 0.6 : 0.1; }
double swapped_p(int poi, int hour) { return high_cell(poi, hour) ? 0.1 : 0.6; }

double flip7_p(int day, int poi, int hour) {
  return (day / 7) % 2 == 0 ? stable_p(poi, hour) : swapped_p(poi, hour);
}
double drift_p(int day, int poi, int hour) {
  if (day <= 20) return stable_p(poi, hour);
  if (day >= 30) return swapped_p(poi, hour);
  const double a = stable_p(poi, hour);
  return a + (swapped_p(poi, hour) - a) * (day - 20) / 10.0;
}
double seasonal_p(int day, int poi, int hour) {
  const double c = 0.25 * std::cos(2 * kPi * day / 14.0);
  return high_cell(poi, hour) ? 0.35 + c : 0.35 - c;
}
double moving_p(int day, int poi, int hour) {
  const int column = (poi - 1) / 5;                     // 5 POIs per column on the paper plan
  const int first_red = (4 + day / 10) % 10;            // columns 4-8 at the start, +1 per 10 days
  const bool red = (column - first_red + 10) % 10 < 5;  // five columns, wrapping around
  const bool midday = hour >= 12 && hour <= 15;
  return red != midday ? 0.6 : 0.1;
}

template <class F>
void expect_world(const std::string& name, F formula, double tolerance) {
  const auto w = builtin_world(name);
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(w->name(), name);
  ASSERT_EQ(w->day_count(), 61);
  ASSERT_EQ(w->poi_count(), 50);
  for (int day = 0; day < 61; ++day)
    for (int poi = 1; poi <= 50; ++poi)
      for (int hour = 0; hour < 24; ++hour) {
        if (tolerance == 0)
          ASSERT_EQ(w->p(day, poi, hour), formula(day, poi, hour))
              << name << " day " << day << " poi " << poi << " hour " << hour;
        else
          ASSERT_NEAR(w->p(day, poi, hour), formula(day, poi, hour), tolerance)
              << name << " day " << day << " poi " << poi << " hour " << hour;
      }
}

TEST(BenchmarkWorlds, Flip7SwapsEverySevenDays) {
  expect_world("flip7", flip7_p, 0);
  const auto w = builtin_world("flip7");
  // Chosen cells: a red POI in the morning, a green one at midday, across the flips.
  EXPECT_EQ(w->p(6, 25, 9), 0.6);
  EXPECT_EQ(w->p(7, 25, 9), 0.1);
  EXPECT_EQ(w->p(13, 25, 9), 0.1);
  EXPECT_EQ(w->p(14, 25, 9), 0.6);
  EXPECT_EQ(w->p(60, 3, 13), 0.6);  // day 60: block 60 / 7 = 8 is even, as stable
  EXPECT_EQ(w->change_day(), 7);
}

TEST(BenchmarkWorlds, DriftMovesLinearlyFromDay20To30) {
  expect_world("drift", drift_p, 1e-12);
  const auto w = builtin_world("drift");
  EXPECT_EQ(w->p(20, 25, 9), 0.6);
  EXPECT_NEAR(w->p(25, 25, 9), 0.35, 1e-12);
  EXPECT_NEAR(w->p(23, 3, 9), 0.25, 1e-12);
  EXPECT_EQ(w->p(30, 25, 9), 0.1);
  EXPECT_EQ(w->p(60, 25, 9), 0.1);
  EXPECT_EQ(w->change_day(), 21);
}

TEST(BenchmarkWorlds, SeasonalIsACosineOfPeriod14) {
  expect_world("seasonal", seasonal_p, 1e-12);
  const auto w = builtin_world("seasonal");
  EXPECT_NEAR(w->p(0, 25, 9), 0.6, 1e-15);
  EXPECT_NEAR(w->p(7, 25, 9), 0.1, 1e-15);
  EXPECT_NEAR(w->p(14, 25, 9), 0.6, 1e-15);
  EXPECT_NEAR(w->p(10, 25, 9), 0.35 + 0.25 * std::cos(2 * kPi * 10 / 14), 1e-12);
  EXPECT_NEAR(w->p(10, 25, 13), 0.35 - 0.25 * std::cos(2 * kPi * 10 / 14), 1e-12);
}

TEST(BenchmarkWorlds, MovingShiftsTheRedColumnsEveryTenDays) {
  expect_world("moving", moving_p, 0);
  const auto w = builtin_world("moving");
  EXPECT_EQ(w->p(9, 21, 9), 0.6);   // column 4 red until day 9
  EXPECT_EQ(w->p(10, 21, 9), 0.1);  // then column 4 is no longer red
  EXPECT_EQ(w->p(10, 50, 9), 0.6);  // column 9 became red
  EXPECT_EQ(w->p(20, 1, 9), 0.6);   // wrapped around to column 0
  EXPECT_EQ(w->p(20, 1, 13), 0.1);  // with the hour rule
  EXPECT_EQ(w->p(60, 25, 9), 0.6);  // day 60: columns 0-4
  EXPECT_EQ(w->p(60, 26, 9), 0.1);
}

TEST(BenchmarkWorlds, ThePaperWorldsAreListedFirst) {
  const auto names = builtin_world_names();
  ASSERT_GE(names.size(), 6U);
  EXPECT_EQ(names[0], "stable");
  EXPECT_EQ(names[1], "changing");
  for (const std::string name : {"flip7", "drift", "seasonal", "moving"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
}

Expected<World> parse_two_poi_world(const std::string& text) {
  mission::Plan plan;
  plan.pois = {{0, 0}, {50, 0}};
  std::istringstream in(text);
  return parse_world_toml(in, "s.toml", plan);
}

TEST(DaySchedule, PeriodicLinearWrapsFromTheLastKeyframeToTheFirst) {
  // Keyframes on days 1 (p = 0.2) and 3 (p = 0.8), period 6: day 1 0.2, day 2 0.5, day 3 0.8,
  // then toward day 7 (= day 1 of the next cycle): day 4 0.65, 5 0.5, 6 (phase 0) 0.35, 7 0.2.
  const auto w = parse_two_poi_world(R"(
days = 9
[schedule]
interpolation = "linear"
period_days = 6
[[keyframes]]
day = 1
rules = [{ probability = 0.2 }]
[[keyframes]]
day = 3
rules = [{ probability = 0.8 }]
)");
  ASSERT_TRUE(w) << w.error().message;
  const double want[9] = {0.35, 0.2, 0.5, 0.8, 0.65, 0.5, 0.35, 0.2, 0.5};
  for (int day = 0; day < 9; ++day) EXPECT_NEAR(w->p(day, 1, 0), want[day], 1e-15) << day;
}

TEST(DaySchedule, StepHoldsAndSharedRulesComeFirst) {
  // Shared rule: POI 2 at p = 1 on every keyframe; keyframe 2 overrides POI 1 only. Before the
  // first keyframe (day 0) the first is held; after the last the last is held.
  const auto w = parse_two_poi_world(R"(
days = 6
default_probability = 0.5
[[rules]]
pois = 2
probability = 1
[[keyframes]]
day = 1
[[keyframes]]
day = 4
[[keyframes.rules]]
pois = 1
hours = "3-4"
probability = 0
)");
  ASSERT_TRUE(w) << w.error().message;
  for (int day = 0; day < 6; ++day) {
    EXPECT_EQ(w->p(day, 2, 3), 1.0) << day;
    EXPECT_EQ(w->p(day, 1, 3), day >= 4 ? 0.0 : 0.5) << day;
    EXPECT_EQ(w->p(day, 1, 5), 0.5) << day;
  }
  EXPECT_EQ(w->change_day(), 4);
}

TEST(DaySchedule, CosineIsAHalfCosineBetweenKeyframes) {
  const auto w = parse_two_poi_world(R"(
days = 5
[schedule]
interpolation = "cosine"
[[keyframes]]
day = 0
rules = [{ probability = 1 }]
[[keyframes]]
day = 4
rules = [{ probability = 0 }]
)");
  ASSERT_TRUE(w) << w.error().message;
  for (int day = 0; day < 5; ++day)
    EXPECT_NEAR(w->p(day, 2, 7), (1 + std::cos(kPi * day / 4)) / 2, 1e-15) << day;
}

TEST(DaySchedule, ErrorsNameTheLineAndKey) {
  auto msg = [](const std::string& text) {
    const auto w = parse_two_poi_world(text);
    return w ? std::string("(parsed)") : w.error().message;
  };
  // Days not increasing.
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nday = 3\n[[keyframes]]\nday = 3\n"),
              HasSubstr("s.toml:5: keyframes[1].day: day 3 does not come after the previous"));
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nday = 4\n[[keyframes]]\nday = 2\n"),
              HasSubstr("s.toml:5: keyframes[1].day"));
  // p outside [0, 1], in a keyframe's rules.
  EXPECT_THAT(
      msg("days = 9\n[[keyframes]]\nday = 0\n[[keyframes.rules]]\nprobability = 1.25\n"),
      HasSubstr("s.toml:5: keyframes[0].rules[0].probability: probability 1.25 is outside [0, 1]"));
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nday = 0\nrules = [{ probability = -0.5 }]\n"),
              HasSubstr("s.toml:4: keyframes[0].rules[0].probability"));
  // A period shorter than the keyframes.
  EXPECT_THAT(msg("days = 9\n[schedule]\nperiod_days = 5\n[[keyframes]]\nday = 0\n"
                  "[[keyframes]]\nday = 5\n"),
              HasSubstr("s.toml:3: schedule.period_days: a period of 5 days is shorter than the "
                        "keyframes"));
  // Others.
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nday = 9\n"),
              HasSubstr("s.toml:3: keyframes[0].day: expected a day 0..8"));
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nrules = []\n"),
              HasSubstr("s.toml:2: keyframes[0]: day: missing"));
  EXPECT_THAT(msg("days = 9\n[schedule]\ninterpolation = \"spline\"\n[[keyframes]]\nday = 0\n"),
              HasSubstr("s.toml:3: schedule.interpolation: expected \"step\", \"linear\""));
  EXPECT_THAT(msg("days = 9\n[schedule]\nperiod_days = 0\n[[keyframes]]\nday = 0\n"),
              HasSubstr("s.toml:3: schedule.period_days: expected a whole number"));
  EXPECT_THAT(msg("days = 9\n[schedule]\nperiod = 7\n[[keyframes]]\nday = 0\n"),
              HasSubstr("s.toml:3: schedule.period: unknown key"));
  EXPECT_THAT(msg("days = 9\n[schedule]\ninterpolation = \"step\"\n"),
              HasSubstr("schedule: a day schedule needs [[keyframes]]"));
  EXPECT_THAT(msg("days = 9\n[[rules]]\nprobability = 1\ndays = 3\n[[keyframes]]\nday = 0\n"),
              HasSubstr("s.toml:4: rules[0].days: not allowed with [[keyframes]]"));
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nday = 0\n[[keyframes.rules]]\nprobability = 1\n"
                  "days = 2\n"),
              HasSubstr("s.toml:6: keyframes[0].rules[0].days: not allowed"));
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nday = 0\ncolour = 1\n"),
              HasSubstr("s.toml:4: keyframes[0].colour: unknown key"));
}

TEST(DaySchedule, BadSchedulesAreRefusedLikeEveryWorldKey) {
  auto msg = [](const std::string& text) {
    const auto w = parse_two_poi_world(text);
    return w ? std::string("(parsed)") : w.error().message;
  };
  // Misspelt keys, sections and values: the closest name.
  EXPECT_THAT(msg("days = 9\n[schedul]\n[[keyframes]]\nday = 0\n"),
              HasSubstr("s.toml:2: schedul: unknown key (did you mean 'schedule'?)"));
  EXPECT_THAT(msg("days = 9\n[schedule]\ninterpolaton = \"step\"\n[[keyframes]]\nday = 0\n"),
              HasSubstr("s.toml:3: schedule.interpolaton: unknown key (did you mean "
                        "'interpolation'?)"));
  EXPECT_THAT(msg("days = 9\n[schedule]\ninterpolation = \"cosin\"\n[[keyframes]]\nday = 0\n"),
              HasSubstr("s.toml:3: schedule.interpolation: unknown interpolation 'cosin' (did "
                        "you mean 'cosine'?)"));
  EXPECT_THAT(msg("days = 9\n[[keyframe]]\nday = 0\n"),
              HasSubstr("keyframe: unknown key (did you mean 'keyframes'?)"));
  // Not whole numbers, not finite, wrapping at 2^32.
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nday = 2.5\n"),
              HasSubstr("s.toml:3: keyframes[0].day: expected a day 0..8"));
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nday = 4294967297\n"),
              HasSubstr("s.toml:3: keyframes[0].day: expected a day 0..8"));
  EXPECT_THAT(msg("days = 9\n[schedule]\nperiod_days = 4294967303\n[[keyframes]]\nday = 0\n"),
              HasSubstr("s.toml:3: schedule.period_days: expected a whole number of days"));
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nday = 0\nrules = [{ probability = nan }]\n"),
              HasSubstr("s.toml:4: keyframes[0].rules[0].probability"));
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nday = 0\nrules = [{ pois = \"1-4294967297\", "
                  "probability = 1 }]\n"),
              HasSubstr("s.toml:4: keyframes[0].rules[0].pois"));
  EXPECT_THAT(msg("days = 9\n[[keyframes]]\nday = 0\nrules = [{ region = \"red\", "
                  "probability = 1 }]\n"),
              HasSubstr("s.toml:4: keyframes[0].rules[0].region: unknown region 'red'"));
}

TEST(DaySchedule, KeyframesAreBoundedByTheWorldCellLimit) {
  // Each keyframe holds a whole day's table: 10 000 POIs x 24 hours = 240 000 cells, so the
  // 50 000 000-cell limit of a world allows 208 keyframes, and the 209th is refused.
  mission::Plan plan;
  for (int i = 0; i < 10000; ++i) plan.pois.push_back({(i % 100) * 10.0, (i / 100) * 10.0});
  std::string text = "days = 2\n[schedule]\nperiod_days = 1000\n";
  for (int day = 0; day < 209; ++day) text += fmt::format("[[keyframes]]\nday = {}\n", day);
  std::istringstream in(text);
  const auto w = parse_world_toml(in, "big.toml", plan);
  ASSERT_FALSE(w);
  EXPECT_THAT(w.error().message,
              HasSubstr("big.toml:420: keyframes[208]: 209 keyframes x 10000 POIs x 24 hours is "
                        "more than the 50000000 probabilities"));
}

// World parameters (src/world/README.md, "Parameters"): every built-in world declares high and
// low; set, they repaint the same cells, so each world is its formula with 0.6 and 0.1 replaced.
TEST(WorldParameters, SetOnEveryBuiltInWorldTheyReplaceHighAndLow) {
  const double high = 0.8, low = 0.25;
  const WorldParameterValues values{{"high", high}, {"low", low}};
  const auto remap = [&](double p) { return p == 0.6 ? high : p == 0.1 ? low : -1.0; };
  for (const auto& name : builtin_world_names()) {
    const auto base = builtin_world(name);
    ASSERT_TRUE(base) << name;
    const auto set = load_world(name, mission::paper_plan(), values);
    ASSERT_TRUE(set) << name << ": " << set.error().message;
    ASSERT_EQ(set->parameters().size(), 2U) << name;
    EXPECT_EQ(set->parameters()[0].name, "high");
    EXPECT_EQ(set->parameters()[0].value, high);
    EXPECT_EQ(base->parameters()[0].value, 0.6) << "the file's default";
    EXPECT_EQ(base->parameters()[1].value, 0.1);
    for (int day = 0; day < base->day_count(); ++day)
      for (int poi = 1; poi <= 50; ++poi)
        for (int hour = 0; hour < 24; ++hour) {
          const double p0 = base->p(day, poi, hour);
          if (name == "seasonal" || name == "drift") {
            // Interpolated: the same mix of the two levels, p = low + (high - low) * share.
            const double share = (p0 - 0.1) / 0.5;
            ASSERT_NEAR(set->p(day, poi, hour), low + (high - low) * share, 1e-12)
                << name << " day " << day << " poi " << poi << " hour " << hour;
          } else {
            ASSERT_EQ(set->p(day, poi, hour), remap(p0))
                << name << " day " << day << " poi " << poi << " hour " << hour;
          }
        }
  }
  // The seasonal world with its levels set is still the cosine of its README, around the new
  // mean with the new amplitude: (high + low) / 2 +- (high - low) / 2 cos(2 pi d / 14).
  const auto seasonal = load_world("seasonal", mission::paper_plan(), values);
  const double mid = (high + low) / 2, amplitude = (high - low) / 2;
  EXPECT_NEAR(seasonal->p(10, 25, 9), mid + amplitude * std::cos(2 * kPi * 10 / 14), 1e-12);
  EXPECT_NEAR(seasonal->p(10, 25, 13), mid - amplitude * std::cos(2 * kPi * 10 / 14), 1e-12);
  // One parameter alone leaves the other at its default.
  const auto only_high = load_world("stable", mission::paper_plan(), {{"high", 0.9}});
  EXPECT_EQ(only_high->p(0, 25, 9), 0.9);
  EXPECT_EQ(only_high->p(0, 25, 13), 0.1);
}

TEST(WorldParameters, ErrorsNameTheParameterTheLineAndTheKey) {
  const auto unknown = load_world("stable", mission::paper_plan(), {{"hgh", 0.5}});
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, ErrorCode::invalid_input);
  EXPECT_THAT(unknown.error().message,
              HasSubstr("world parameter 'hgh' is not declared (did you mean 'high'?)"));
  const auto outside = load_world("stable", mission::paper_plan(), {{"high", 1.5}});
  ASSERT_FALSE(outside);
  EXPECT_THAT(outside.error().message, HasSubstr("'high': 1.5 is outside [0, 1]"));
  const auto none = parse_two_poi_world("days = 2\n");
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->parameters().empty());

  struct Bad {
    std::string text, starts;
  };
  const std::vector<Bad> bad{
      {"days = 2\n[parameters]\nhigh = 1.2\n",
       "s.toml:3: parameters.high: probability 1.2 is outside [0, 1]"},
      {"days = 2\n[parameters]\nhigh = \"low\"\n",
       "s.toml:3: parameters.high: a parameter's value is a number"},
      {"days = 2\n[parameters]\nhigh = { vlue = 0.5 }\n",
       "s.toml:3: parameters.high.vlue: unknown key (did you mean 'value'?)"},
      {"days = 2\n[parameters]\nhigh = 0.5\n[[rules]]\nprobability = \"hihg\"\n",
       "s.toml:5: rules[0].probability: unknown parameter 'hihg' (did you mean 'high'?)"},
      {"days = 2\ndefault_probability = \"high\"\n",
       "s.toml:2: default_probability: 'high' is not a number, and the world declares no "
       "[parameters]"},
      {"days = 2\nparameters = 3\n", "s.toml:2: parameters: expected a table"},
  };
  for (const auto& b : bad) {
    const auto w = parse_two_poi_world(b.text);
    ASSERT_FALSE(w) << b.text;
    EXPECT_EQ(w.error().message.rfind(b.starts, 0), 0U)
        << "got: " << w.error().message << "\nwant: " << b.starts;
  }
  const auto ok = parse_two_poi_world(
      "days = 2\ndefault_probability = \"base\"\n[parameters]\nbase = 0.3\ntop = { value = "
      "0.9, description = \"the top\" }\n[[rules]]\npois = 2\nprobability = \"top\"\n");
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok->p(1, 1, 5), 0.3);
  EXPECT_EQ(ok->p(1, 2, 5), 0.9);
  EXPECT_EQ(ok->parameters()[1].description, "the top");
}

TEST(World, ExtendedHoldsTheLastDayAndKeepsTheTracePrefix) {
  const auto changing = builtin_world("changing");
  ASSERT_TRUE(changing);
  const World longer = changing->extended(61);
  ASSERT_EQ(longer.day_count(), 61);
  for (int day = 0; day < 61; ++day)
    for (int poi = 1; poi <= 50; ++poi)
      for (int hour = 0; hour < 24; ++hour)
        ASSERT_EQ(longer.p(day, poi, hour), changing->p(std::min(day, 40), poi, hour));
  const Trace a = generate_trace(*changing, 5);
  const Trace b = generate_trace(longer, 5);
  for (int day = 0; day < 41; ++day)
    for (int poi = 1; poi <= 50; ++poi)
      for (int hour = 0; hour < 24; ++hour)
        ASSERT_EQ(a.event(day, poi, hour), b.event(day, poi, hour));
  EXPECT_EQ(changing->extended(10).day_count(), 41);  // never shorter
}

}  // namespace
}  // namespace staygo::world
