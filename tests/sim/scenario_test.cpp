#include "sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/text.hpp"
#include "fake_flight.hpp"
#include "world/world.hpp"

namespace staygo::sim {
namespace {

mission::Plan grid_like(int n) {
  mission::Plan plan;
  plan.home = {-50, 0};
  for (int i = 0; i < n; ++i) plan.pois.push_back({50.0 * i, 0});
  return plan;
}

// The paper's rule, in a world where half the POIs have 0.1 and half 0.6 outside 12-15.
const std::vector<Scenario> kScenarios{{"out", Scenario::Kind::fixed_start, 8 * 3600.0},
                                       {"out-in", Scenario::Kind::half_at_boundary, 12 * 3600.0},
                                       {"in-out", Scenario::Kind::half_at_boundary, 16 * 3600.0}};

world::World two_region_world(int n) {
  world::World w("two", 1, n, 0.0);
  for (int poi = 1; poi <= n; ++poi) {
    const bool red = poi > n / 2;
    for (int h = 0; h < 24; ++h) {
      const bool window = h >= 12 && h <= 15;
      w.set_p(0, poi, h, (red != window) ? 0.6 : 0.1);
    }
  }
  return w;
}

TEST(Scenario, ExpectedOracleTimeSumsExpectedVisits) {
  const testing::AffineFlight model;
  const MissionSetup setup(grid_like(4), model, {1, 10, 5});
  world::World w("flat", 1, 4, 0.25);
  // p = 0.25 everywhere: go pays (0.75 * 10 > 0.25 * 10.5), each visit's expected time is
  // sense + proc + flight + p * penalty - (1 - p) * proc + p * action.
  const double visit = 1 + 10 + 15 + 0.25 * 10.5 - 0.75 * 10 + 0.25 * 5;
  // The last leg (POI 4 at x=150 back home at -50) is 200 m: 52.5 s of flight.
  const double last_visit = visit - 15 + 52.5;
  EXPECT_NEAR(expected_oracle_time_s(setup, w, 0, 8 * 3600.0),
              10 + 15 + 3 * visit + last_visit + 20, 1e-9);
}

TEST(Scenario, BoundaryStartIsTheLatestSecondWithHalfTheMissionBefore) {
  const testing::AffineFlight model;
  const MissionSetup setup(grid_like(50), model, {1, 10, 5});
  const auto w = two_region_world(50);
  for (const auto& s : kScenarios) {
    const double t = *scenario_start_clock_s(s, setup, w);
    if (s.kind == Scenario::Kind::fixed_start) {
      EXPECT_EQ(t, 8 * 3600.0);
      continue;
    }
    EXPECT_EQ(t, std::floor(t));
    EXPECT_LE(t + expected_oracle_time_s(setup, w, 0, t) / 2, s.clock_s);
    // No later whole second up to the boundary satisfies the rule.
    for (double later = t + 1; later <= s.clock_s; later += 1) {
      EXPECT_GT(later + expected_oracle_time_s(setup, w, 0, later) / 2, s.clock_s)
          << format_clock(later);
    }
  }
}

TEST(Scenario, ANonFiniteTaskTimeIsAnErrorNotAnIndexOutsideTheWorld) {
  // NaN or infinite procT used to reach hour_of() (undefined for NaN, a negative hour) and then
  // the world's table: a segfault in the out-in and in-out scenarios.
  const testing::AffineFlight model;
  const auto w = two_region_world(10);
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    const MissionSetup setup(grid_like(10), model, {1, bad, 5});
    EXPECT_TRUE(std::isnan(expected_oracle_time_s(setup, w, 0, 8 * 3600.0)));
    for (const auto& s : kScenarios) {
      const auto start = scenario_start_clock_s(s, setup, w);
      if (s.kind == Scenario::Kind::fixed_start) {
        EXPECT_TRUE(start);
        continue;
      }
      ASSERT_FALSE(start) << s.name;
      EXPECT_NE(start.error().message.find("not a finite number"), std::string::npos)
          << start.error().message;
    }
  }
}

TEST(Scenario, FindsByName) {
  EXPECT_EQ(find_scenario(kScenarios, "in-out")->clock_s, 16 * 3600.0);
  EXPECT_FALSE(find_scenario(kScenarios, "inout"));
}

}  // namespace
}  // namespace staygo::sim
