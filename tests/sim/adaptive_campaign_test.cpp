// The adaptive policy on the paper's worlds, flown by the simulator: it must not declare a
// change on the stable world's luck (20 traces, three scenarios), and it must declare the swap
// of the changing world on the day it happens, in flight.
#include <gtest/gtest.h>

#include "flight/flight_model.hpp"
#include "mission/plan.hpp"
#include "policies/adaptive_policy.hpp"
#include "sim/campaign.hpp"
#include "sim/mission_setup.hpp"
#include "sim/scenario.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::sim {
namespace {

const std::vector<Scenario> kScenarios{{"out", Scenario::Kind::fixed_start, 8 * 3600.0},
                                       {"out-in", Scenario::Kind::half_at_boundary, 12 * 3600.0},
                                       {"in-out", Scenario::Kind::half_at_boundary, 16 * 3600.0}};

struct PaperSetup {
  mission::Plan plan = mission::paper_plan();
  std::unique_ptr<flight::FlightModel> model =
      flight::make_kinematic_model(flight::FlightParams{}, flight::Profile::guided);
  MissionSetup setup{plan, *model, mission::TaskTimes{}};
};

TEST(AdaptiveCampaign, TheStableWorldsLuckDeclaresNoChange) {
  PaperSetup paper;
  auto world = world::builtin_world("stable");
  ASSERT_TRUE(world) << world.error().message;
  int missions = 0;
  for (const auto& scenario : kScenarios) {
    const auto start = scenario_start_clock_s(scenario, paper.setup, *world);
    ASSERT_TRUE(start);
    for (int k = 0; k < 20; ++k) {
      const auto trace = world::generate_trace(*world, static_cast<std::uint64_t>(k));
      policies::AdaptivePolicy policy;
      const CampaignRequest request{*start, k, world->day_count() - 1, 0};
      for (const auto& row : run_campaign(paper.setup, *world, trace, policy, request)) {
        EXPECT_FALSE(row.reset) << scenario.name << " trace " << k << " day " << row.day;
        ++missions;
      }
    }
  }
  EXPECT_EQ(missions, 3 * 20 * 31);
}

TEST(AdaptiveCampaign, TheChangingWorldsSwapIsDeclaredOnItsDay) {
  PaperSetup paper;
  auto world = world::builtin_world("changing");
  ASSERT_TRUE(world) << world.error().message;
  for (const auto& scenario : kScenarios) {
    const auto start = scenario_start_clock_s(scenario, paper.setup, *world);
    ASSERT_TRUE(start);
    for (int k = 0; k < 20; ++k) {
      const auto trace = world::generate_trace(*world, static_cast<std::uint64_t>(k));
      policies::AdaptivePolicy policy;
      const CampaignRequest request{*start, k, world->day_count() - 1, 0};
      const auto rows = run_campaign(paper.setup, *world, trace, policy, request);
      ASSERT_EQ(rows.size(), 41u);
      for (const auto& row : rows) {
        if (row.day < 21) {
          EXPECT_FALSE(row.reset) << scenario.name << " trace " << k;
        }
      }
      EXPECT_TRUE(rows[21].reset) << scenario.name << " trace " << k;
    }
  }
}

}  // namespace
}  // namespace staygo::sim
