#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "mission/plan.hpp"
#include "world/world.hpp"

namespace staygo::world {
namespace {

using ::testing::HasSubstr;

// paper-setup §4 written out again, independently of the TOML files.
double spec_stable_p(int poi, int hour) {
  const bool red = poi >= 21 && poi <= 45;
  const bool midday = hour >= 12 && hour <= 15;
  return red == midday ? 0.1 : 0.6;
}
double spec_changing_p(int day, int poi, int hour) {
  const double p = spec_stable_p(poi, hour);
  return day >= 21 ? (p == 0.1 ? 0.6 : 0.1) : p;
}

Expected<World> parse(const std::string& text, const mission::Plan& plan = mission::paper_plan()) {
  std::istringstream in(text);
  return parse_world_toml(in, "w.toml", plan);
}

TEST(BuiltinWorld, StableMatchesTheSpecEverywhere) {
  const auto w = builtin_world("stable");
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(w->name(), "stable");
  ASSERT_EQ(w->day_count(), 31);
  ASSERT_EQ(w->poi_count(), 50);
  for (int day = 0; day < 31; ++day)
    for (int poi = 1; poi <= 50; ++poi)
      for (int hour = 0; hour < 24; ++hour)
        ASSERT_EQ(w->p(day, poi, hour), spec_stable_p(poi, hour))
            << day << " " << poi << " " << hour;
  EXPECT_EQ(w->change_day(), -1);
}

TEST(BuiltinWorld, ChangingMatchesTheSpecEverywhere) {
  const auto w = builtin_world("changing");
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(w->name(), "changing");
  ASSERT_EQ(w->day_count(), 41);
  ASSERT_EQ(w->poi_count(), 50);
  for (int day = 0; day < 41; ++day)
    for (int poi = 1; poi <= 50; ++poi)
      for (int hour = 0; hour < 24; ++hour)
        ASSERT_EQ(w->p(day, poi, hour), spec_changing_p(day, poi, hour))
            << day << " " << poi << " " << hour;
  EXPECT_EQ(w->change_day(), 21);
}

TEST(BuiltinWorld, CompiledTextIsTheConfigFile) {
  for (const std::string name : {"stable", "changing"}) {
    std::ifstream file(std::string(STAYGO_SOURCE_DIR) + "/config/worlds/" + name + ".toml");
    ASSERT_TRUE(file) << name;
    const auto from_file = parse_world_toml(file, name + ".toml", mission::paper_plan());
    ASSERT_TRUE(from_file) << from_file.error().message;
    const auto builtin = builtin_world(name);
    ASSERT_TRUE(builtin);
    for (int day = 0; day < builtin->day_count(); ++day)
      for (int poi = 1; poi <= 50; ++poi)
        for (int hour = 0; hour < 24; ++hour)
          ASSERT_EQ(from_file->p(day, poi, hour), builtin->p(day, poi, hour));
  }
  EXPECT_FALSE(builtin_world("sunny"));
}

TEST(BuiltinWorld, OnAPlanTooSmallNamesThePoi) {
  mission::Plan small;
  small.pois = {{0, 0}, {1, 1}};
  const auto w = load_world("stable", small);
  ASSERT_FALSE(w);
  EXPECT_THAT(w.error().message, HasSubstr("config/worlds/stable.toml:"));
  EXPECT_THAT(w.error().message, HasSubstr("POI"));
}

TEST(WorldToml, LaterRulesOverrideEarlierOnes) {
  const auto w = parse(R"(
days = 3
default_probability = 0.25
[[rules]]
pois = [1, "3-4"]
probability = 0.5
[[rules]]
pois = 4
hours = "10-11"
days = 2
probability = 1
)");
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(w->name(), "w");  // defaults to the file's stem
  EXPECT_EQ(w->p(0, 2, 5), 0.25);
  EXPECT_EQ(w->p(0, 1, 5), 0.5);
  EXPECT_EQ(w->p(2, 3, 10), 0.5);
  EXPECT_EQ(w->p(2, 4, 10), 1.0);
  EXPECT_EQ(w->p(2, 4, 11), 1.0);
  EXPECT_EQ(w->p(2, 4, 12), 0.5);
  EXPECT_EQ(w->p(1, 4, 10), 0.5);
  EXPECT_EQ(w->change_day(), 2);
}

TEST(WorldToml, RectangleRegionsResolveAgainstThePlan) {
  const auto w = parse(R"(
days = 1
[regions]
red = { x_min_m = 200, x_max_m = 400, y_min_m = 0, y_max_m = 200 }
[[rules]]
region = "red"
probability = 0.6
)");
  ASSERT_TRUE(w) << w.error().message;
  for (int poi = 1; poi <= 50; ++poi)
    EXPECT_EQ(w->p(0, poi, 0), poi >= 21 && poi <= 45 ? 0.6 : 0.0) << poi;
}

TEST(WorldToml, ErrorsNameTheLineAndKey) {
  auto msg = [](const std::string& text) {
    const auto w = parse(text);
    return w ? std::string("(parsed)") : w.error().message;
  };
  EXPECT_THAT(msg("days = 2\ncolour = 1\n"), HasSubstr("w.toml:2: colour: unknown key"));
  EXPECT_THAT(msg("days = 2\n[[rules]]\nprobability = 0.5\nhour = 3\n"),
              HasSubstr("w.toml:4: rules[0].hour: unknown key"));
  EXPECT_THAT(msg("days = 2\n[[rules]]\nprobability = 1.5\n"),
              HasSubstr("w.toml:3: rules[0].probability: probability 1.5 is outside [0, 1]"));
  EXPECT_THAT(msg("days = 2\ndefault_probability = -0.1\n"),
              HasSubstr("w.toml:2: default_probability"));
  EXPECT_THAT(msg("days = 2\n[[rules]]\nprobability = 0.5\nhours = \"20-24\"\n"),
              HasSubstr("w.toml:4: rules[0].hours: hour 24 is outside 0..23"));
  EXPECT_THAT(msg("days = 2\n[[rules]]\nprobability = 0.5\ndays = \"1-2\"\n"),
              HasSubstr("w.toml:4: rules[0].days: day 2 is outside 0..1"));
  EXPECT_THAT(msg("days = 2\n[[rules]]\nprobability = 0.5\npois = \"45-51\"\n"),
              HasSubstr("w.toml:4: rules[0].pois: POI 51 is outside the plan (POIs 1..50)"));
  EXPECT_THAT(msg("days = 2\n[[rules]]\nprobability = 0.5\nregion = \"blue\"\n"),
              HasSubstr("w.toml:4: rules[0].region: unknown region 'blue'"));
  EXPECT_THAT(msg("days = 2\n[regions]\nr = { pois = \"x-3\" }\n"),
              HasSubstr("w.toml:3: regions.r.pois"));
  EXPECT_THAT(msg("days = 2\n[regions]\nr = { x_min_m = 0, x_max_m = 1, y_min_m = 0 }\n"),
              HasSubstr("y_max_m is missing"));
  EXPECT_THAT(msg("days = 2\n[regions]\nr = { x_min_m = 900, x_max_m = 901, y_min_m = 0, "
                  "y_max_m = 1 }\n"),
              HasSubstr("w.toml:3: regions.r: the rectangle contains no POI"));
  EXPECT_THAT(msg("days = 2\n[regions]\nr = { x_min_m = 0, x_max_m = inf, y_min_m = 0, "
                  "y_max_m = 1 }\n"),
              HasSubstr("w.toml:3: regions.r.x_max_m: inf is not a finite number of metres"));
  EXPECT_THAT(msg("days = 2\n[[rules]]\nhours = 3\n"), HasSubstr("probability: missing"));
  EXPECT_THAT(msg("[[rules]]\nprobability = 0.1\n"), HasSubstr("w.toml: days: missing"));
  EXPECT_THAT(msg("days = 2\n\n[[rules]\n"), HasSubstr("w.toml:3:"));  // TOML syntax error
}

TEST(LoadWorld, ReadsFilesAndNamesMissingOnes) {
  EXPECT_THAT(load_world("/nonexistent/w.toml", mission::paper_plan()).error().message,
              HasSubstr("/nonexistent/w.toml: cannot open"));
  EXPECT_TRUE(load_world("changing", mission::paper_plan()));
}

TEST(World, SetPChecksItsArguments) {
  World w("t", 2, 3, 0.5);
  EXPECT_EQ(w.p(1, 3, 23), 0.5);
  w.set_p(1, 3, 23, 0.75);
  EXPECT_EQ(w.p(1, 3, 23), 0.75);
  EXPECT_EQ(w.change_day(), 1);
  EXPECT_THROW(w.set_p(2, 1, 0, 0.1), std::logic_error);
  EXPECT_THROW(w.set_p(0, 0, 0, 0.1), std::logic_error);
  EXPECT_THROW(w.set_p(0, 1, 24, 0.1), std::logic_error);
  EXPECT_THROW(w.set_p(0, 1, 0, 1.1), std::logic_error);
}

TEST(WorldToml, RangesThatWouldWrapAt32BitsAreRefused) {
  // "4294967297-4294967298" wrapped to POIs 1-2 before; hours 4294967296 to 0.
  for (const char* rule : {"pois = \"4294967297-4294967298\"", "pois = 4294967297",
                           "hours = \"4294967296-4294967297\"", "hours = 4294967296",
                           "pois = \"1-99999999999999999999\""}) {
    auto w = parse(std::string("days = 2\n[[rules]]\n") + rule + "\nprobability = 0.5\n");
    ASSERT_FALSE(w) << rule;
    EXPECT_THAT(w.error().message, ::testing::HasSubstr("w.toml:3:")) << rule;
    EXPECT_THAT(w.error().message, ::testing::HasSubstr("is outside")) << rule;
  }
}

TEST(WorldToml, UnknownKeysSayDidYouMean) {
  auto key = parse("days = 2\ndefault_probabilty = 0.1\n");
  ASSERT_FALSE(key);
  EXPECT_EQ(key.error().message,
            "w.toml:2: default_probabilty: unknown key (did you mean 'default_probability'?)");
  auto region = parse(
      "days = 2\n[regions]\nred = { pois = \"1-3\" }\n[[rules]]\nregion = \"rde\"\n"
      "probability = 0.5\n");
  ASSERT_FALSE(region);
  EXPECT_THAT(region.error().message, ::testing::HasSubstr("(did you mean 'red'?)"));
  auto far = parse("days = 2\nzzzzzzzz = 1\n");
  ASSERT_FALSE(far);
  EXPECT_THAT(far.error().message, ::testing::HasSubstr("expected one of: name, days"));
}

TEST(WorldToml, SizeLimitAndByteOrderMark) {
  auto huge = parse("days = 100000\n", [] {
    mission::Plan p;
    p.pois.resize(10000);
    return p;
  }());
  ASSERT_FALSE(huge);
  EXPECT_THAT(huge.error().message,
              ::testing::HasSubstr("w.toml:1: days: 100000 days x 10000 POIs"));
  EXPECT_TRUE(
      parse("\xEF\xBB\xBF"
            "days = 2\n"));
}

}  // namespace
}  // namespace staygo::world
