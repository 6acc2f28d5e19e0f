// The adaptive policy: its pooled class posterior against brute-force enumeration of the class
// chain, in-mission learning (today's results move p̂ of the POIs ahead; a mission that
// contradicts p̂ changes the decisions ahead and declares a change), and no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "allocation_counter.hpp"
#include "core/splitmix64.hpp"
#include "mission/plan.hpp"
#include "policies/adaptive_policy.hpp"

namespace staygo::policies {
namespace {

mission::Plan line_plan(int pois) {
  mission::Plan plan;
  plan.name = "line";
  for (int k = 0; k < pois; ++k) plan.pois.push_back({50.0 * k, 0});
  return plan;
}

constexpr double kStart = 8 * 3600.0;
constexpr double kGain = 10;
constexpr double kPenalty = 15;  // go pays iff p < 0.4

// Flies one mission at hour 8: decide, then observe the result, at every POI.
std::vector<Decision> fly(AdaptivePolicy& policy, const mission::Plan& plan, int day,
                          const std::vector<bool>& events, MissionReport* report = nullptr) {
  policy.begin_mission({&plan, day, 0, kStart, 10});
  std::vector<Decision> decisions;
  std::vector<VisitOutcome> visits;
  for (int poi = 1; poi <= static_cast<int>(plan.poi_count()); ++poi) {
    const VisitContext visit{poi, kStart + poi, 8, kGain, kPenalty};
    decisions.push_back(policy.decide(visit));
    visits.push_back({poi, 8, visit.clock_s, decisions.back(),
                      events[static_cast<std::size_t>(poi - 1)], kGain, kPenalty});
    policy.observe(visits.back());
  }
  const auto r = policy.end_mission({day, kStart, 1000, 0, visits});
  if (report) *report = r;
  return decisions;
}

// Levels pinned at their prior means (0.2 and 0.7), no forgetting, (almost) no change: the
// class posterior is then exactly the chain's, which enumeration computes independently.
AdaptiveConfig pinned_config() {
  AdaptiveConfig c;
  c.cell_switch = 0;
  c.change_hazard_mission = 1e-13;
  c.change_hazard_visit = 1e-13;
  c.local_change_hazard = 0;
  c.neighbour_switch = 0.2;
  c.level_prior_count = 1e13;
  return c;
}

// P(class of POI i is high | evidence) by summing over all 2^n class assignments of the chain.
std::vector<double> enumerate_marginals(const std::vector<double>& log_lr, double s) {
  const std::size_t n = log_lr.size();
  std::vector<double> high(n, 0);
  std::vector<int> z(n, 0);
  double total = 0;
  for (unsigned code = 0; code < (1u << n); ++code) {
    for (std::size_t i = 0; i < n; ++i) z[i] = static_cast<int>((code >> i) & 1u);
    double w = 0.5;
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) w *= z[i] == z[i - 1] ? 1 - s : s;
      w *= std::exp(z[i] == 1 ? log_lr[i] / 2 : -log_lr[i] / 2);
    }
    total += w;
    for (std::size_t i = 0; i < n; ++i)
      if (z[i] == 1) high[i] += w;
  }
  for (double& h : high) h /= total;
  return high;
}

const std::vector<std::vector<bool>> kEvents = {
    {true, false, false, true, true, true, false, false},
    {false, false, true, true, false, true, false, true},
    {false, true, false, true, true, false, false, false},
};

std::vector<double> evidence(int missions) {
  const double log_event = std::log(0.7 / 0.2);
  const double log_none = std::log(0.3 / 0.8);
  std::vector<double> llr(8, 0);
  for (int m = 0; m < missions; ++m)
    for (std::size_t i = 0; i < 8; ++i) llr[i] += kEvents[m][i] ? log_event : log_none;
  return llr;
}

TEST(AdaptivePolicy, PooledClassPosteriorEqualsEnumerationOfTheChain) {
  const auto plan = line_plan(8);
  AdaptivePolicy policy(pinned_config());
  for (int day = 0; day < 3; ++day) fly(policy, plan, day, kEvents[static_cast<std::size_t>(day)]);
  policy.begin_mission({&plan, 3, 0, kStart, 10});
  EXPECT_NEAR(policy.low_level(), 0.2, 1e-9);
  EXPECT_NEAR(policy.high_level(), 0.7, 1e-9);
  const auto want = enumerate_marginals(evidence(3), 0.2);
  for (int poi = 1; poi <= 8; ++poi) {
    EXPECT_NEAR(policy.high_class_probability(poi, 8), want[static_cast<std::size_t>(poi - 1)],
                1e-9)
        << "poi " << poi;
  }
  // An hour without evidence is the prior.
  EXPECT_DOUBLE_EQ(policy.high_class_probability(3, 14), 0.5);
}

TEST(AdaptivePolicy, TodaysResultsMoveTheEstimateOfTheNextPoiAsTheChainSays) {
  const auto plan = line_plan(8);
  AdaptivePolicy policy(pinned_config());
  for (int day = 0; day < 3; ++day) fly(policy, plan, day, kEvents[static_cast<std::size_t>(day)]);
  policy.begin_mission({&plan, 3, 0, kStart, 10});
  const std::vector<bool> today = {true, true, true, false, true, false, true, true};
  auto llr = evidence(3);
  for (int poi = 1; poi < 8; ++poi) {
    const auto i = static_cast<std::size_t>(poi - 1);
    policy.observe({poi, 8, kStart + poi, Decision::wait, today[i], kGain, kPenalty});
    llr[i] += today[i] ? std::log(0.7 / 0.2) : std::log(0.3 / 0.8);
    // Today's results of POIs 1..poi count as evidence; POI poi + 1's own is the history.
    const double high = enumerate_marginals(llr, 0.2)[i + 1];
    EXPECT_NEAR(policy.estimate(poi + 1, 8), high * 0.7 + (1 - high) * 0.2, 1e-9)
        << "after poi " << poi;
  }
}

// A plan whose first half is low (p = 0.1) and second half high (p = 0.6) at hour 8.
std::vector<bool> draw_day(SplitMix64& rng, bool swapped) {
  std::vector<bool> events;
  for (int poi = 1; poi <= 50; ++poi) {
    const bool high = (poi > 25) != swapped;
    events.push_back(rng.next_unit() < (high ? 0.6 : 0.1));
  }
  return events;
}

TEST(AdaptivePolicy, AMissionThatContradictsItChangesTheDecisionsAheadAndDeclaresAChange) {
  const auto plan = line_plan(50);
  AdaptivePolicy policy;
  SplitMix64 rng(11);
  MissionReport report;
  for (int day = 0; day < 20; ++day) {
    fly(policy, plan, day, draw_day(rng, false), &report);
    EXPECT_FALSE(report.memory_reset) << "day " << day;
  }
  AdaptivePolicy agreeing = policy;
  std::vector<bool> contradicting;
  for (int poi = 1; poi <= 50; ++poi) contradicting.push_back(poi <= 25);  // every result wrong
  MissionReport agreeing_report;
  const auto same = fly(agreeing, plan, 20, draw_day(rng, false), &agreeing_report);
  const auto changed = fly(policy, plan, 20, contradicting, &report);
  // The learned world: go in the low half, wait in the high half (POI 25, below, either way).
  for (int poi = 1; poi <= 50; ++poi) {
    if (poi == 25) continue;
    EXPECT_EQ(same[static_cast<std::size_t>(poi - 1)], poi < 25 ? Decision::go : Decision::wait)
        << "poi " << poi;
  }
  EXPECT_FALSE(agreeing_report.memory_reset);
  // The first POI is decided before any result; a few results later the decisions flip, for
  // the rest of the low half and for the whole high half ahead. (POI 25, next to the boundary,
  // has an ambiguous history on this trace: P(high) = 0.73, so either decision is near Bayes.)
  EXPECT_EQ(changed[0], Decision::go);
  EXPECT_GT(policy.high_class_probability(25, 8), 0.2);
  EXPECT_LT(policy.high_class_probability(25, 8), 0.8);
  for (int poi = 10; poi <= 24; ++poi)
    EXPECT_EQ(changed[static_cast<std::size_t>(poi - 1)], Decision::wait) << "poi " << poi;
  for (int poi = 26; poi <= 50; ++poi)
    EXPECT_EQ(changed[static_cast<std::size_t>(poi - 1)], Decision::go) << "poi " << poi;
  EXPECT_TRUE(report.memory_reset);
  // The next day starts from the swapped classes.
  policy.begin_mission({&plan, 21, 0, kStart, 10});
  EXPECT_GT(policy.estimate(5, 8), 0.4);
  EXPECT_LT(policy.estimate(40, 8), 0.4);
}

// The first POI of a mission to be decided as the swapped world says (50: never).
int first_swapped_decision(const std::vector<Decision>& decisions) {
  for (std::size_t k = 0; k < 25; ++k)
    if (decisions[k] == Decision::wait) return static_cast<int>(k) + 1;
  return 50;
}

// The mission hazard is the mean of its Beta posterior: (a h0 + changes) / (a + missions), the
// changes counted at each mission's first POI. A world that swaps at every mission teaches it,
// and the policy then acts on a swap after fewer results than with the prior alone (a = 1e15).
TEST(AdaptivePolicy, LearnsTheMissionHazardFromTheChangesItSees) {
  const auto plan = line_plan(50);
  AdaptiveConfig learning;
  AdaptiveConfig fixed;
  fixed.change_prior_count = 1e15;
  AdaptivePolicy policy(learning);
  AdaptivePolicy prior_only(fixed);
  SplitMix64 rng(3);
  const int quiet = 15;
  for (int day = 0; day < quiet; ++day) {
    const auto events = draw_day(rng, false);
    fly(policy, plan, day, events);
    fly(prior_only, plan, day, events);
  }
  policy.begin_mission({&plan, quiet, 0, kStart, 10});
  prior_only.begin_mission({&plan, quiet, 0, kStart, 10});
  const double a = learning.change_prior_count;
  const double h0 = learning.change_hazard_mission;
  // P(changed at the first POI) = g + q (1 - g): the global hazard g and a local change's q.
  const double q = learning.local_change_hazard;
  const auto with_local = [q](double global) { return global + q * (1 - global); };
  // Nothing changed: the hazard has fallen below its prior mean, to a h0 / (a + 15) and a hair.
  EXPECT_NEAR(policy.change_probability(), with_local(a * h0 / (a + quiet)), 1e-3);
  EXPECT_LT(policy.change_probability(), with_local(h0));
  EXPECT_NEAR(prior_only.change_probability(), with_local(h0), 1e-12);
  // Every mission from here on swaps the world (every result says so, from the first POI).
  std::vector<bool> swapped;
  for (int poi = 1; poi <= 50; ++poi) swapped.push_back(poi <= 25);
  const int flips = 5;  // the last one swaps the world again: the low half is high
  std::vector<Decision> learnt_last;
  std::vector<Decision> prior_last;
  for (int k = 0; k < flips; ++k) {
    std::vector<bool> day_events = swapped;
    if (k % 2 == 1)
      for (int poi = 1; poi <= 50; ++poi) day_events[static_cast<std::size_t>(poi - 1)] = poi > 25;
    learnt_last = fly(policy, plan, quiet + k, day_events);
    prior_last = fly(prior_only, plan, quiet + k, day_events);
  }
  policy.begin_mission({&plan, quiet + flips, 0, kStart, 10});
  prior_only.begin_mission({&plan, quiet + flips, 0, kStart, 10});
  // Each flip's first POI is a (global) change with smoothed probability ~1.
  EXPECT_NEAR(policy.change_probability(), with_local((a * h0 + flips) / (a + quiet + flips)),
              0.01);
  EXPECT_NEAR(prior_only.change_probability(), with_local(h0), 1e-12);
  // On the last flip the learning policy stopped going in the (now high) low half sooner.
  EXPECT_LT(first_swapped_decision(learnt_last), first_swapped_decision(prior_last));
}

// A run of POIs that changed (a column of `moving`) is a local change: the change chain's local
// state explains it, acts on it while it lasts and re-learns those POIs, without taking the
// world for changed. The global-only chain (local_change_hazard 0, the model of the stores
// before schema version 8) is the second method the test compares with.
TEST(AdaptivePolicy, ARunOfChangedPoisIsALocalChange) {
  const auto plan = line_plan(50);
  AdaptiveConfig global_only;
  global_only.local_change_hazard = 0;
  AdaptivePolicy local_policy;
  AdaptivePolicy global_policy(global_only);
  SplitMix64 rng(11);
  for (int day = 0; day < 15; ++day) {
    const auto events = draw_day(rng, false);
    fly(local_policy, plan, day, events);
    fly(global_policy, plan, day, events);
  }
  // Day 15: POIs 10-14 of the low half have turned high (an event at each); every other result
  // is as the history says (no event in the low half, events at 3 of 5 high POIs).
  std::vector<bool> events(50, false);
  for (int poi = 10; poi <= 14; ++poi) events[static_cast<std::size_t>(poi - 1)] = true;
  for (int poi = 26; poi <= 50; ++poi) events[static_cast<std::size_t>(poi - 1)] = poi % 5 < 3;
  MissionReport local_report;
  MissionReport global_report;
  const auto local_decisions = fly(local_policy, plan, 15, events, &local_report);
  fly(global_policy, plan, 15, events, &global_report);
  // In the mission: both wait once the run of events says so; the local change ends with the
  // run, so the policy goes again at POI 17. (The global chain expects a change to last,
  // persistence 0.98; its decision there is no longer its model's alone: the guard, model item
  // 8, blends in each cell's own frequency, which says low. The models differ after the
  // mission, below.)
  for (int poi = 1; poi <= 13; ++poi)
    EXPECT_EQ(local_decisions[static_cast<std::size_t>(poi - 1)], Decision::go) << "poi " << poi;
  EXPECT_EQ(local_decisions[13], Decision::wait);
  EXPECT_EQ(local_decisions[16], Decision::go);
  for (int poi = 18; poi <= 25; ++poi)
    EXPECT_EQ(local_decisions[static_cast<std::size_t>(poi - 1)], Decision::go) << "poi " << poi;
  // Neither declares a change of the world.
  EXPECT_FALSE(local_report.memory_reset);
  EXPECT_FALSE(global_report.memory_reset);
  // After it, POIs 10-14 are high for the local model; the global chain, which could explain the
  // run only as a change of the whole world that ended at once (probability 1 - 0.98), half
  // believes it. The POIs around the run, and the high half, keep their class in both.
  local_policy.begin_mission({&plan, 16, 0, kStart, 10});
  global_policy.begin_mission({&plan, 16, 0, kStart, 10});
  for (int poi = 10; poi <= 14; ++poi) {
    EXPECT_GT(local_policy.high_class_probability(poi, 8), 0.9) << "poi " << poi;
    EXPECT_LT(global_policy.high_class_probability(poi, 8), 0.8) << "poi " << poi;
  }
  for (int poi = 1; poi <= 50; ++poi) {
    if (poi >= 9 && poi <= 15) continue;  // the run and the POI on each side of it
    const double p = local_policy.high_class_probability(poi, 8);
    if (poi <= 25)
      EXPECT_LT(p, 0.15) << "poi " << poi;
    else
      EXPECT_GT(p, 0.95) << "poi " << poi;
  }
}

TEST(AdaptivePolicy, DecideAndObserveDoNotAllocate) {
  const auto plan = line_plan(50);
  AdaptivePolicy policy;
  SplitMix64 rng(5);
  for (int day = 0; day < 5; ++day) fly(policy, plan, day, draw_day(rng, false));
  policy.begin_mission({&plan, 5, 0, kStart, 10});
  const auto events = draw_day(rng, false);
  int goes = 0;
  testing_alloc::allocations = 0;
  testing_alloc::counting = true;
  for (int poi = 1; poi <= 50; ++poi) {
    const double clock_s = kStart + 60.0 * poi;  // crosses into hour 8 and 9 columns
    const VisitContext visit{poi, clock_s, static_cast<int>(clock_s / 3600), kGain, kPenalty};
    const Decision d = policy.decide(visit);
    goes += d == Decision::go ? 1 : 0;
    policy.observe(
        {poi, visit.hour, clock_s, d, events[static_cast<std::size_t>(poi - 1)], kGain, kPenalty});
  }
  testing_alloc::counting = false;
  EXPECT_EQ(testing_alloc::allocations, 0);
  EXPECT_GT(goes, 10);
}

TEST(AdaptivePolicy, RefusesSettingsOutsideTheirRanges) {
  AdaptiveConfig c;
  c.neighbour_switch = 0;
  EXPECT_THROW(AdaptivePolicy{c}, std::invalid_argument);
  c = {};
  c.low_prior_mean = 0.8;
  EXPECT_THROW(AdaptivePolicy{c}, std::invalid_argument);
}

}  // namespace
}  // namespace staygo::policies
