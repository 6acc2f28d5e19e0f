// Policy::clone(), which reproduce forks a run with (CampaignTasks::fork), for every policy of
// the registry.
#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/splitmix64.hpp"
#include "mission/plan.hpp"
#include "policies/registry.hpp"
#include "world/world.hpp"

namespace staygo::policies {
namespace {

constexpr int kPois = 12;
constexpr int kDays = 16;
constexpr double kStart_s = 8 * 3600.0;

mission::Plan line_plan() {
  mission::Plan plan;
  plan.name = "line";
  plan.home = {-50, 0};
  for (int k = 0; k < kPois; ++k) plan.pois.push_back({50.0 * k, 0});
  return plan;
}

// A world whose cells are mostly near 0 or 1, and whose POIs 4..8 swap on day 8: a policy that
// learns has learned something worth copying by then.
world::World test_world() {
  world::World w("test", kDays, kPois);
  SplitMix64 rng(11);
  for (int day = 0; day < kDays; ++day)
    for (int poi = 1; poi <= kPois; ++poi)
      for (int hour = 0; hour < 24; ++hour) {
        const bool high = (poi % 3 == 0) != (day >= 8 && poi >= 4 && poi <= 8);
        w.set_p(day, poi, hour, high ? 0.8 + 0.2 * rng.next_unit() : 0.2 * rng.next_unit());
      }
  return w;
}

// One mission of `policy` on `day` (every POI a minute further, events drawn from the world's p
// with `rng`): its decisions, then whether it reset its memory.
std::vector<int> fly(Policy& policy, const mission::Plan& plan, const world::World& w, int day,
                     SplitMix64& rng) {
  policy.begin_mission({&plan, day, 5, kStart_s, 10});
  std::vector<int> decisions;
  std::vector<VisitOutcome> visits;
  for (int poi = 1; poi <= kPois; ++poi) {
    const double clock_s = kStart_s + 60.0 * poi;
    const int hour = static_cast<int>(clock_s / 3600);
    const VisitContext visit{poi, clock_s, hour, 10, 20};
    const Decision decision = policy.decide(visit);
    const bool event = rng.next_unit() < w.p(day, poi, hour);
    visits.push_back({poi, hour, clock_s, decision, event, 10, 20});
    policy.observe(visits.back());
    decisions.push_back(decision == Decision::go ? 1 : 0);
  }
  const MissionReport report =
      policy.end_mission({day, kStart_s, 1000, daily_penalty_s(visits), visits});
  decisions.push_back(report.memory_reset ? 1 : 0);
  return decisions;
}

// A clone taken between two missions decides as the original over the rest of the campaign;
// a policy that cannot be copied so says nullptr (the oracles read their world, which a fork
// leaves; the learned policy forks with LearnedPolicy::fork).
TEST(Clone, EveryRegisteredPolicysCloneDecidesAsTheOriginal) {
  const auto plan = line_plan();
  const auto w = test_world();
  std::set<std::string> cloned;
  for (const auto& registered : registered_policies()) {
    for (const int fork_day : {0, 9}) {
      auto original = registered.make_default({&w, 3});
      SplitMix64 rng(7);
      for (int day = 0; day < fork_day; ++day) fly(*original, plan, w, day, rng);
      const auto copy = original->clone();
      if (!copy) continue;
      cloned.insert(std::string(registered.name));
      EXPECT_EQ(copy->name(), original->name());
      SplitMix64 copy_rng = rng;
      for (int day = fork_day; day < kDays; ++day)
        EXPECT_EQ(fly(*copy, plan, w, day, copy_rng), fly(*original, plan, w, day, rng))
            << registered.name << " cloned on day " << fork_day << ", day " << day;
    }
  }
  // What reproduce copies into the changing world (plan_forks): the policies whose whole state
  // is in the object.
  EXPECT_EQ(cloned, (std::set<std::string>{"wait", "go", "random", "perceptron", "adaptive"}));
}

// A descriptor's `learns` is what the policy does: one that learns decides otherwise on day 12
// (after the swap of POIs 4..8 on day 8) for having flown days 0..11 than a fresh one does on
// day 12; one that does not decides alike (the oracles read the day, the coin is seeded by it).
TEST(Descriptor, LearnsIsWhetherExperienceChangesTheDecisions) {
  const auto plan = line_plan();
  const auto w = test_world();
  for (const auto& registered : registered_policies()) {
    auto experienced = registered.make_default({&w, 3});
    SplitMix64 rng(7);
    for (int day = 0; day < 12; ++day) fly(*experienced, plan, w, day, rng);
    auto fresh = registered.make_default({&w, 3});
    SplitMix64 fresh_rng = rng;
    const auto fresh_decisions = fly(*fresh, plan, w, 12, fresh_rng);
    const auto experienced_decisions = fly(*experienced, plan, w, 12, rng);
    EXPECT_EQ(fresh_decisions != experienced_decisions, registered.learns) << registered.name;
  }
}

}  // namespace
}  // namespace staygo::policies
