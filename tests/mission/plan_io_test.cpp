#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "mission/plan_io.hpp"

namespace staygo::mission {
namespace {

using ::testing::HasSubstr;

const std::string kExamples = std::string(STAYGO_SOURCE_DIR) + "/examples/plans/";

// Independent of GeographicLib: the small-distance equirectangular approximation with the
// WGS84 meridional (M) and prime-vertical (N) radii at the mean latitude. Over ~500 m it
// agrees with a tangent-plane projection to about a centimetre.
Point equirectangular(double lat0, double lon0, double lat, double lon) {
  constexpr double a = 6378137.0;
  constexpr double f = 1.0 / 298.257223563;
  constexpr double e2 = f * (2 - f);
  constexpr double deg = M_PI / 180.0;
  const double phi = 0.5 * (lat0 + lat) * deg;
  const double w = 1 - e2 * std::sin(phi) * std::sin(phi);
  const double n = a / std::sqrt(w);
  const double m = a * (1 - e2) / (w * std::sqrt(w));
  return {(lon - lon0) * deg * n * std::cos(phi), (lat - lat0) * deg * m};
}

Expected<Plan> csv(const std::string& text) {
  std::istringstream in(text);
  return parse_plan_csv(in, "plan.csv");
}
Expected<Plan> qgc(const std::string& text) {
  std::istringstream in(text);
  return parse_qgc_plan(in, "m.plan");
}
Expected<Plan> wpl(const std::string& text) {
  std::istringstream in(text);
  return parse_qgc_wpl(in, "m.waypoints");
}

TEST(PlanCsv, ReadsHomeThenPois) {
  const auto plan = csv("x_m,y_m\n# home\n-10,5\n0,0\n\n 20.5 , -3 \n");
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->home.x_m, -10);
  EXPECT_EQ(plan->home.y_m, 5);
  ASSERT_EQ(plan->poi_count(), 2u);
  EXPECT_EQ(plan->pois[1].x_m, 20.5);
  EXPECT_EQ(plan->pois[1].y_m, -3);
  EXPECT_EQ(plan->name, "plan");
}

TEST(PlanCsv, ErrorsNameTheFileAndLine) {
  EXPECT_EQ(csv("x_m,y_m\n0,0\nabc,1\n").error().message,
            "plan.csv:3: x_m is not a finite number: 'abc'");
  EXPECT_THAT(csv("x_m,y_m\n0,0\n1,\n").error().message, HasSubstr("plan.csv:3: y_m"));
  EXPECT_THAT(csv("x_m,y_m\n0,0\n1,2,3\n").error().message, HasSubstr("plan.csv:3: expected 2"));
  EXPECT_THAT(csv("x,y\n0,0\n1,2\n").error().message, HasSubstr("plan.csv:1: expected the header"));
  EXPECT_THAT(csv("x_m,y_m\n0,0\n").error().message, HasSubstr("at least one POI"));
  EXPECT_THAT(csv("").error().message, HasSubstr("plan.csv: empty"));
}

TEST(QgcPlan, ReadsTheExampleSurveyFlatteningItsWaypoints) {
  const auto plan = load_plan(kExamples + "survey.plan");
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->name, "survey");
  // One plain waypoint, then the survey's six transect waypoints; takeoff, camera triggers
  // and RTL are not POIs.
  ASSERT_EQ(plan->poi_count(), 7u);
  std::ifstream file(kExamples + "survey.plan");
  const auto j = nlohmann::json::parse(file);
  const double lat0 = j["mission"]["plannedHomePosition"][0];
  const double lon0 = j["mission"]["plannedHomePosition"][1];
  std::vector<nlohmann::json> waypoints{j["mission"]["items"][1]};
  for (const auto& item : j["mission"]["items"][2]["TransectStyleComplexItem"]["Items"])
    if (item["command"] == 16) waypoints.push_back(item);
  ASSERT_EQ(waypoints.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    const auto expected = equirectangular(lat0, lon0, waypoints[i]["params"][4].get<double>(),
                                          waypoints[i]["params"][5].get<double>());
    EXPECT_NEAR(plan->pois[i].x_m, expected.x_m, 0.03) << i;
    EXPECT_NEAR(plan->pois[i].y_m, expected.y_m, 0.03) << i;
  }
  EXPECT_EQ(plan->home.x_m, 0.0);
  EXPECT_EQ(plan->home.y_m, 0.0);
}

// A plan with home at (lat0, lon0) and waypoints ~500 m away: the projection at that range.
TEST(QgcPlan, ProjectsLatLonLikeAnIndependentLocalApproximation) {
  const double lat0 = 47.3977, lon0 = 8.5456;  // Zurich
  nlohmann::json items = nlohmann::json::array();
  const double offsets[][2] = {{0.0045, 0.0}, {0.0, 0.0066}, {-0.0031, -0.0047}, {0.001, 0.002}};
  for (const auto& o : offsets)
    items.push_back({{"type", "SimpleItem"},
                     {"command", 16},
                     {"params", {0, 0, 0, nullptr, lat0 + o[0], lon0 + o[1], 20}}});
  const nlohmann::json j = {
      {"fileType", "Plan"},
      {"mission", {{"plannedHomePosition", {lat0, lon0, 400}}, {"items", items}}}};
  const auto plan = qgc(j.dump());
  ASSERT_TRUE(plan) << plan.error().message;
  ASSERT_EQ(plan->poi_count(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto e = equirectangular(lat0, lon0, lat0 + offsets[i][0], lon0 + offsets[i][1]);
    EXPECT_NEAR(plan->pois[i].x_m, e.x_m, 0.05) << i;
    EXPECT_NEAR(plan->pois[i].y_m, e.y_m, 0.05) << i;
  }
  // Sanity of the scale itself: 0.0045 deg of latitude is ~500 m.
  EXPECT_NEAR(plan->pois[0].y_m, 500.4, 1.0);
}

TEST(QgcPlan, ErrorsNameTheField) {
  EXPECT_THAT(qgc("{\n\"fileType\": \"Plan\",\n  \"mission\": [1,\n}").error().message,
              HasSubstr("m.plan:4: invalid JSON"));
  EXPECT_THAT(qgc(R"({"fileType": "Mission"})").error().message, HasSubstr("m.plan: fileType"));
  EXPECT_THAT(qgc(R"({"fileType": "Plan"})").error().message, HasSubstr("m.plan: mission"));
  EXPECT_THAT(qgc(R"({"fileType": "Plan", "mission": {"items": []}})").error().message,
              HasSubstr("mission.plannedHomePosition"));
  const std::string head = R"({"fileType": "Plan", "mission": {"plannedHomePosition": [1, 2, 0],)";
  EXPECT_THAT(
      qgc(head + R"("items": [{"type": "SimpleItem", "command": 22, "params": [0,0,0,0,0,0,0]},
      {"type": "SimpleItem", "command": 16, "params": [0,0,0,0,"x",2,0]}]}})")
          .error()
          .message,
      HasSubstr("m.plan: mission.items[1].params[4]: latitude not a number"));
  EXPECT_THAT(
      qgc(head + R"("items": [{"type": "ComplexItem", "complexItemType": "StructureScan"}]}})")
          .error()
          .message,
      HasSubstr("mission.items[0]: complex item 'StructureScan'"));
  EXPECT_THAT(qgc(head + R"("items": [{"type": "ComplexItem", "TransectStyleComplexItem":
      {"Items": [{"type": "SimpleItem", "command": 16, "params": [0,0,0]}]}}]}})")
                  .error()
                  .message,
              HasSubstr("mission.items[0].TransectStyleComplexItem.Items[0].params"));
  EXPECT_THAT(
      qgc(head + R"("items": [{"type": "SimpleItem", "command": 20, "params": [0,0,0,0,0,0,0]}]}})")
          .error()
          .message,
      HasSubstr("no POIs"));
  EXPECT_THAT(qgc(head + R"("items": [{"command": 16}]}})").error().message,
              HasSubstr("mission.items[0].type"));
}

TEST(QgcWpl, ReadsTheExampleWaypoints) {
  const auto plan = load_plan(kExamples + "line.waypoints");
  ASSERT_TRUE(plan) << plan.error().message;
  ASSERT_EQ(plan->poi_count(), 4u);  // takeoff and RTL skipped
  // The file's coordinates, projected independently.
  std::ifstream file(kExamples + "line.waypoints");
  std::string line;
  std::getline(file, line);
  std::vector<std::pair<double, double>> lat_lon;
  std::vector<int> commands;
  while (std::getline(file, line)) {
    std::istringstream f(line);
    double v[12];
    for (double& x : v) f >> x;
    lat_lon.push_back({v[8], v[9]});
    commands.push_back(static_cast<int>(v[3]));
  }
  std::size_t k = 0;
  for (std::size_t i = 1; i < lat_lon.size(); ++i) {
    if (commands[i] != 16) continue;
    const auto e =
        equirectangular(lat_lon[0].first, lat_lon[0].second, lat_lon[i].first, lat_lon[i].second);
    EXPECT_NEAR(plan->pois[k].x_m, e.x_m, 0.03);
    EXPECT_NEAR(plan->pois[k].y_m, e.y_m, 0.03);
    ++k;
  }
  EXPECT_EQ(k, 4u);
  EXPECT_NEAR(plan->leg_m(1), 50.0, 0.5);  // written with a rough 111 km/degree
}

TEST(QgcWpl, ErrorsNameTheLine) {
  const std::string home = "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t40.0\t20.0\t0\t1\n";
  EXPECT_THAT(wpl("QGC WPL 120\n").error().message,
              HasSubstr("m.waypoints:1: expected the header"));
  EXPECT_THAT(wpl(home + "1\t0\t3\t16\t0\t0\t0\t0\t40.001\t20.0\t10\n").error().message,
              HasSubstr("m.waypoints:3: expected 12 fields"));
  EXPECT_THAT(wpl(home + "1\t0\t3\t16\t0\t0\t0\t0\tNaNx\t20.0\t10\t1\n").error().message,
              HasSubstr("m.waypoints:3: LAT is not a finite number"));
  EXPECT_THAT(wpl(home + "2\t0\t3\t16\t0\t0\t0\t0\t40.001\t20.0\t10\t1\n").error().message,
              HasSubstr("m.waypoints:3: INDEX 2 out of sequence"));
  EXPECT_THAT(wpl(home + "1\t0\t1\t16\t0\t0\t0\t0\t10\t20\t10\t1\n").error().message,
              HasSubstr("m.waypoints:3: FRAME 1"));
  EXPECT_THAT(wpl(home + "1\t0\t3\t16\t0\t0\t0\t0\t95\t20\t10\t1\n").error().message,
              HasSubstr("m.waypoints:3:"));
  EXPECT_THAT(wpl(home + "1\t0\t3\t22\t0\t0\t0\t0\t0\t0\t10\t1\n").error().message,
              HasSubstr("no POIs"));
  EXPECT_THAT(wpl("QGC WPL 110\n").error().message, HasSubstr("home"));
}

TEST(QgcWpl, AcceptsSpaceSeparatedFieldsAndRelativeFrames) {
  const auto plan =
      wpl("QGC WPL 110\n0 1 0 16 0 0 0 0 40.0 20.0 100 1\n1 0 3 16 0 0 0 0 40.0 20.001 10 1\n"
          "2 0 6 16 0 0 0 0 40.001 20.0 10 1\n");
  ASSERT_TRUE(plan) << plan.error().message;
  ASSERT_EQ(plan->poi_count(), 2u);
  const auto e = equirectangular(40.0, 20.0, 40.0, 20.001);
  EXPECT_NEAR(plan->pois[0].x_m, e.x_m, 0.01);
  EXPECT_NEAR(plan->pois[0].y_m, 0.0, 0.01);
}

TEST(LoadPlan, DetectsTheFormatFromContent) {
  const auto paper = load_plan("paper");
  ASSERT_TRUE(paper);
  EXPECT_EQ(paper->poi_count(), 50u);
  const auto square = load_plan(kExamples + "square.csv");
  ASSERT_TRUE(square) << square.error().message;
  EXPECT_EQ(square->poi_count(), 7u);
  EXPECT_DOUBLE_EQ(square->leg_m(7), 50.0);
  EXPECT_TRUE(load_plan(kExamples + "survey.plan"));
  EXPECT_TRUE(load_plan(kExamples + "line.waypoints"));
  EXPECT_THAT(load_plan("/nonexistent/x.plan").error().message,
              HasSubstr("/nonexistent/x.plan: cannot open"));
}

TEST(PlanLimits, CoordinatesBeyondTheMissionRadiusAreRefused) {
  auto far = csv("x_m,y_m\n0,0\n50,0\n1e12,0\n");
  ASSERT_FALSE(far);
  EXPECT_THAT(far.error().message, HasSubstr("plan.csv:4:"));
  EXPECT_THAT(far.error().message, HasSubstr("mission radius"));
  EXPECT_FALSE(csv("x_m,y_m\n1e308,0\n1e308,1\n"));
  EXPECT_FALSE(csv("x_m,y_m\n0,0\nnan,0\n"));
  EXPECT_FALSE(csv("x_m,y_m\n0,0\ninf,0\n"));
  EXPECT_TRUE(csv("x_m,y_m\n0,0\n99999,0\n"));
  // 90 degrees of longitude away at the equator (10 000 km), and the antipode, which the
  // tangent plane would put near home.
  auto wpl_far =
      wpl("QGC WPL 110\n0\t0\t0\t16\t0\t0\t0\t0\t0\t0\t0\t1\n"
          "1\t0\t3\t16\t0\t0\t0\t0\t0\t90\t10\t1\n");
  ASSERT_FALSE(wpl_far);
  EXPECT_THAT(wpl_far.error().message, HasSubstr("m.waypoints:3:"));
  EXPECT_FALSE(
      wpl("QGC WPL 110\n0\t0\t0\t16\t0\t0\t0\t0\t10\t10\t0\t1\n"
          "1\t0\t3\t16\t0\t0\t0\t0\t-10\t-170\t10\t1\n"));
  auto plan_far = qgc(R"({"fileType":"Plan","mission":{"plannedHomePosition":[0,0,0],"items":[
      {"type":"SimpleItem","command":16,"params":[0,0,0,0,0,90,10]}]}})");
  ASSERT_FALSE(plan_far);
  EXPECT_THAT(plan_far.error().message, HasSubstr("mission.items[0].params"));
}

TEST(PlanLimits, AtMostTenThousandPois) {
  std::string text = "x_m,y_m\n0,0\n";
  for (int i = 0; i < 10000; ++i)
    text += std::to_string(i % 100) + "," + std::to_string(i / 100) + "\n";
  auto ok = csv(text);
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok->poi_count(), 10000u);
  auto over = csv(text + "1,1\n");
  ASSERT_FALSE(over);
  EXPECT_THAT(over.error().message, HasSubstr("plan.csv:10003:"));
}

TEST(PlanLimits, DeepJsonIsRefusedBeforeParsing) {
  // 5000 levels overflowed the stack of the JSON reader.
  const std::string deep = std::string(R"({"fileType":"Plan","mission":{"items":)") +
                           std::string(5000, '[') + std::string(5000, ']') + "}}";
  auto r = qgc(deep);
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error().message, HasSubstr("m.plan:1: JSON nested deeper than 64 levels"));
  // Brackets inside strings do not count.
  auto in_string = qgc(
      R"({"fileType":"Plan","note":"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[",
      "mission":{"plannedHomePosition":[1,1,0],"items":[
      {"type":"SimpleItem","command":16,"params":[0,0,0,0,1,1.0001,10]}]}})");
  EXPECT_TRUE(in_string) << in_string.error().message;
}

TEST(PlanLimits, LibraryMessagesDoNotReachTheUser) {
  for (const char* text : {R"({"fileType":"Plan","x":1e99999,"mission":{}})", "{nope}",
                           R"({"fileType":"Plan","mission":{)"}) {
    auto r = qgc(text);
    ASSERT_FALSE(r);
    EXPECT_THAT(r.error().message, HasSubstr("m.plan"));
    EXPECT_THAT(r.error().message, ::testing::Not(HasSubstr("json.exception")));
  }
  // A command that wraps to 16 in 32 bits is not a waypoint.
  auto wrapped = qgc(R"({"fileType":"Plan","mission":{"plannedHomePosition":[1,1,0],"items":[
      {"type":"SimpleItem","command":4294967312,"params":[0,0,0,0,1,1.0001,10]}]}})");
  ASSERT_FALSE(wrapped);
  EXPECT_THAT(wrapped.error().message, HasSubstr("no NAV_WAYPOINT"));
}

TEST(PlanLimits, AByteOrderMarkIsSkipped) {
  EXPECT_TRUE(csv("\xEF\xBB\xBFx_m,y_m\n0,0\n5,5\n"));
  EXPECT_TRUE(
      wpl("\xEF\xBB\xBFQGC WPL 110\n0\t0\t0\t16\t0\t0\t0\t0\t1\t1\t0\t1\n"
          "1\t0\t3\t16\t0\t0\t0\t0\t1\t1.0001\t10\t1\n"));
}

TEST(LoadPlan, ADirectoryOrAMissingFileIsOneClearError) {
  auto dir = load_plan(kExamples);
  ASSERT_FALSE(dir);
  EXPECT_THAT(dir.error().message, HasSubstr("is a directory"));
  auto missing = load_plan(kExamples + "no-such-plan.csv");
  ASSERT_FALSE(missing);
  EXPECT_THAT(missing.error().message, HasSubstr("no-such-plan.csv: cannot open the plan file"));
}

}  // namespace
}  // namespace staygo::mission
