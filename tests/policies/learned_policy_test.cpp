#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <stdexcept>
#include <vector>

#include "allocation_counter.hpp"
#include "mission/plan.hpp"
#include "policies/learned_policy.hpp"

namespace staygo::policies {
namespace {

mission::Plan plan_with(int pois) {
  mission::Plan plan;
  plan.name = "test";
  for (int k = 0; k < pois; ++k) plan.pois.push_back({50.0 * k, 0});
  return plan;
}

constexpr double kLearnedStart_s = 8 * 3600.0;

struct Day {
  std::vector<VisitOutcome> visits;
  MissionReport report;
  std::vector<Decision> decisions;
};

// Flies one mission: every POI visited at the start hour, with the given events.
Day fly(LearnedPolicy& policy, const mission::Plan& plan, int day, const std::vector<bool>& events,
        double penalty_s = 0, double gain_s = 10, double penalty_cost_s = 20) {
  policy.begin_mission({&plan, day, 3, kLearnedStart_s, 10});
  Day d;
  for (int poi = 1; poi <= static_cast<int>(plan.poi_count()); ++poi) {
    const VisitContext visit{poi, kLearnedStart_s + poi, 8, gain_s, penalty_cost_s};
    const Decision decision = policy.decide(visit);
    d.decisions.push_back(decision);
    d.visits.push_back({poi, 8, visit.clock_s, decision, events[static_cast<std::size_t>(poi - 1)],
                        gain_s, penalty_cost_s});
  }
  d.report = policy.end_mission({day, kLearnedStart_s, 1000, penalty_s, d.visits});
  return d;
}

// The checked factory, for settings the test knows are valid.
std::unique_ptr<LearnedPolicy> learned(const LearnerSettings& settings = {}) {
  auto made = LearnedPolicy::make(settings);
  if (!made) throw std::logic_error(made.error().message);
  return std::move(*made);
}

TEST(LearnedPolicy, DayZeroWaitsEverywhere) {
  const auto plan = plan_with(5);
  auto owned = learned();
  LearnedPolicy& policy = *owned;
  const Day d = fly(policy, plan, 0, std::vector<bool>(5, false));
  EXPECT_FALSE(policy.memory().empty());
  for (Decision x : d.decisions) EXPECT_EQ(x, Decision::wait);
  EXPECT_EQ(policy.memory().size(), 5u);
}

TEST(LearnedPolicy, GoesWhenExperienceSaysNoEvents) {
  const auto plan = plan_with(5);
  for (auto regressor : {learning::RegressorKind::tree, learning::RegressorKind::linear,
                         learning::RegressorKind::bayes}) {
    auto owned = learned({.regressor = regressor});
    LearnedPolicy& policy = *owned;
    fly(policy, plan, 0, std::vector<bool>(5, false));
    const Day d = fly(policy, plan, 1, std::vector<bool>(5, false));
    EXPECT_TRUE(policy.has_model());
    EXPECT_EQ(policy.estimate(3, 8), 0.0) << learning::to_string(regressor);
    for (Decision x : d.decisions) EXPECT_EQ(x, Decision::go) << learning::to_string(regressor);
  }
}

TEST(LearnedPolicy, WaitsWhenEventsAreLikely) {
  const auto plan = plan_with(4);
  auto owned = learned();
  LearnedPolicy& policy = *owned;
  fly(policy, plan, 0, std::vector<bool>(4, true));
  const Day d = fly(policy, plan, 1, std::vector<bool>(4, true));
  for (Decision x : d.decisions) EXPECT_EQ(x, Decision::wait);
}

TEST(LearnedPolicy, ATieWaits) {
  // Half of the entries at every POI are events: the tree says p̂ = 0.5 exactly, and with
  // gain = penalty going gains nothing in expectation.
  const auto plan = plan_with(4);
  auto owned = learned();
  LearnedPolicy& policy = *owned;
  fly(policy, plan, 0, std::vector<bool>(4, true));
  fly(policy, plan, 1, std::vector<bool>(4, false));
  const Day tie = fly(policy, plan, 2, std::vector<bool>(4, false), 0, 10, 10);
  for (Decision x : tie.decisions) EXPECT_EQ(x, Decision::wait);
  // Memory now holds 1 event in 3: p̂ = 1/3, go pays with gain 10 vs penalty 10.
  const Day next = fly(policy, plan, 3, std::vector<bool>(4, false), 0, 10, 10);
  EXPECT_DOUBLE_EQ(policy.estimate(1, 8), 1.0 / 3.0);
  for (Decision x : next.decisions) EXPECT_EQ(x, Decision::go);
}

TEST(LearnedPolicy, HourOutsideTheContextAsksTheModel) {
  const auto plan = plan_with(3);
  auto owned = learned({.regressor = learning::RegressorKind::linear});
  LearnedPolicy& policy = *owned;
  fly(policy, plan, 0, {true, false, false});
  fly(policy, plan, 1, {true, false, false});
  policy.begin_mission({&plan, 2, 3, kLearnedStart_s, 10});
  EXPECT_EQ(policy.context_hours(), std::vector<int>({8}));
  // Fitted on hour 8 only: the hour has no weight, p̂ falls linearly with the POI (1, 0, 0).
  EXPECT_NEAR(policy.estimate(1, 15), policy.estimate(1, 8), 1e-12);
  EXPECT_NEAR(policy.estimate(2, 8), 1.0 / 3.0, 1e-12);
}

TEST(LearnedPolicy, Reset1DropsAllButTheLastMission) {
  const auto plan = plan_with(3);
  auto owned = learned({.memory = 2, .reset = ResetMethod::reset1});
  LearnedPolicy& policy = *owned;
  EXPECT_FALSE(fly(policy, plan, 0, {true, true, true}, 30).report.memory_reset);
  EXPECT_FALSE(fly(policy, plan, 1, {true, true, true}, 10).report.memory_reset);
  EXPECT_FALSE(fly(policy, plan, 2, {true, true, true}, 30).report.memory_reset);
  const Day d = fly(policy, plan, 3, {false, false, false}, 31);
  EXPECT_TRUE(d.report.memory_reset);
  ASSERT_EQ(policy.memory().size(), 3u);
  for (const auto& e : policy.memory().entries()) EXPECT_FALSE(e.event);
  ASSERT_EQ(policy.detector_window().size(), 1u);
  EXPECT_EQ(policy.detector_window()[0], 31);
}

// A fork goes on exactly as a policy created with its settings and flown from the start.
TEST(LearnedPolicy, AForkFliesAsAPolicyFlownFromTheStart) {
  const auto plan = plan_with(3);
  const std::vector<std::vector<bool>> events{{true, false, true},  {true, true, false},
                                              {false, false, true}, {true, false, false},
                                              {false, true, true},  {true, true, true}};
  const std::vector<double> penalties{30, 10, 30, 31, 5, 60};
  auto general = learned({.memory = std::nullopt, .reset = ResetMethod::none});
  for (int day = 0; day < 2; ++day)
    fly(*general, plan, day, events[static_cast<std::size_t>(day)],
        penalties[static_cast<std::size_t>(day)]);
  const LearnerSettings settings{.memory = 2, .reset = ResetMethod::reset1};
  auto forked = general->fork(settings);
  ASSERT_TRUE(forked) << forked.error().message;
  auto direct = learned(settings);
  for (int day = 0; day < 2; ++day)
    fly(*direct, plan, day, events[static_cast<std::size_t>(day)],
        penalties[static_cast<std::size_t>(day)]);
  int resets = 0;
  for (int day = 2; day < 6; ++day) {
    const Day a = fly(**forked, plan, day, events[static_cast<std::size_t>(day)],
                      penalties[static_cast<std::size_t>(day)]);
    const Day b = fly(*direct, plan, day, events[static_cast<std::size_t>(day)],
                      penalties[static_cast<std::size_t>(day)]);
    EXPECT_EQ(a.decisions, b.decisions) << "day " << day;
    EXPECT_EQ(a.report.memory_reset, b.report.memory_reset) << "day " << day;
    resets += a.report.memory_reset ? 1 : 0;
  }
  EXPECT_GE(resets, 1);  // the fork's reset1 detector did fire (31 > max(30, 10))
  EXPECT_EQ((**forked).memory().entries(), direct->memory().entries());
  // Two more days flown by the general policy: H = 2 would have checked (and dropped) by now.
  for (int day = 2; day < 4; ++day)
    fly(*general, plan, day, events[static_cast<std::size_t>(day)],
        penalties[static_cast<std::size_t>(day)]);
  EXPECT_FALSE(general->fork(settings));
  // Other settings than H and reset cannot be forked.
  EXPECT_FALSE(general->fork({.regressor = learning::RegressorKind::linear}));
  // The same settings always can.
  EXPECT_TRUE(general->fork(general->config()));
}

TEST(LearnedPolicy, DecideDoesNotAllocate) {
  const auto plan = plan_with(50);
  auto owned = learned();
  LearnedPolicy& policy = *owned;
  fly(policy, plan, 0, std::vector<bool>(50, false));
  policy.begin_mission({&plan, 1, 0, kLearnedStart_s, 10});
  testing_alloc::allocations = 0;
  testing_alloc::counting = true;
  int goes = 0;
  for (int poi = 1; poi <= 50; ++poi) {
    goes += policy.decide({poi, kLearnedStart_s, 8, 10, 20}) == Decision::go;
    goes +=
        policy.decide({poi, kLearnedStart_s, 13, 10, 20}) == Decision::go;  // outside the context
  }
  testing_alloc::counting = false;
  EXPECT_EQ(testing_alloc::allocations, 0);
  EXPECT_EQ(goes, 100);
}

TEST(LearnedPolicy, ParsesOptionsAndNamesItself) {
  EXPECT_EQ(*parse_memory("12"), std::optional<int>(12));
  EXPECT_EQ(*parse_memory("inf"), std::nullopt);
  EXPECT_FALSE(parse_memory("0"));
  EXPECT_FALSE(parse_memory("x"));
  EXPECT_EQ(*parse_reset_method("reset1"), ResetMethod::reset1);
  EXPECT_EQ(learned()->name(), "learned-tree-H12-reset1");
  EXPECT_EQ(learned({.memory = std::nullopt, .reset = ResetMethod::none})->name(),
            "learned-tree-Hinf-none");
}

TEST(LearnedPolicy, TheFactoryRefusesSettingsOutsideTheirDeclarations) {
  // H = 0 and a negative opT are refused as values naming the setting, not thrown.
  const auto zero = LearnedPolicy::make({.memory = 0});
  ASSERT_FALSE(zero);
  EXPECT_EQ(zero.error().code, ErrorCode::invalid_input);
  EXPECT_EQ(zero.error().message, "memory: 0 is outside 1..1000000 or inf entries");
  const auto negative = LearnedPolicy::make({.op_time_s = -1});
  ASSERT_FALSE(negative);
  EXPECT_EQ(negative.error().message, "op_time_s: -1 is outside [0, 86400] s");
  const auto nan = LearnedPolicy::make({.op_time_s = std::nan("")});
  ASSERT_FALSE(nan);
  EXPECT_NE(nan.error().message.find("not a finite number"), std::string::npos)
      << nan.error().message;
}

TEST(LearnedPolicy, DetectorSeedDependsOnSeedStreamAndDay) {
  const auto s = LearnedPolicy::detector_seed(0, 1, 2);
  EXPECT_EQ(s, LearnedPolicy::detector_seed(0, 1, 2));
  EXPECT_NE(s, LearnedPolicy::detector_seed(1, 1, 2));
  EXPECT_NE(s, LearnedPolicy::detector_seed(0, 2, 2));
  EXPECT_NE(s, LearnedPolicy::detector_seed(0, 1, 3));
}

}  // namespace
}  // namespace staygo::policies
