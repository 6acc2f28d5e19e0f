// The perceptron predictor (P25): with its weights held at 1 it is the cost-weighted vote of the
// neighbourhood's history (computed here again from scratch), and its training follows a
// hand-computed sequence of updates.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>
#include <stdexcept>
#include <vector>

#include "mission/plan.hpp"
#include "policies/perceptron_policy.hpp"

namespace staygo::policies {
namespace {

constexpr double kStart = 8 * 3600.0;

// One mission: every POI decided, then its outcome, in visiting order; returns the decisions.
std::vector<Decision> fly(PerceptronPolicy& policy, const mission::Plan& plan, int day,
                          const std::vector<bool>& events, double gain_s, double penalty_s,
                          std::vector<double>* outputs = nullptr) {
  policy.begin_mission({&plan, day, 0, kStart, gain_s});
  std::vector<Decision> decisions;
  std::vector<VisitOutcome> visits;
  for (int poi = 1; poi <= static_cast<int>(plan.poi_count()); ++poi) {
    const VisitContext visit{poi, kStart + poi, 8, gain_s, penalty_s};
    if (outputs) outputs->push_back(policy.output(poi, gain_s, penalty_s));
    const Decision d = policy.decide(visit);
    decisions.push_back(d);
    const VisitOutcome outcome{
        poi, 8, visit.clock_s, d, events[static_cast<std::size_t>(poi - 1)], gain_s, penalty_s};
    policy.observe(outcome);
    visits.push_back(outcome);
  }
  policy.end_mission({day, kStart, 1000, daily_penalty_s(visits), visits});
  return decisions;
}

TEST(Perceptron, WithWeightsAtOneIsTheCostWeightedVote) {
  // eta = 0: the weights stay at 1. The vote, from scratch: for POI i, every POI j whose
  // grid position is within 75 m (the paper plan is a 50 m grid, so the 8 around it), every
  // one of j's last H outcomes adds penaltyT if it was an event and takes gain away if not.
  PerceptronConfig config;
  config.learning_rate = 0;
  config.history = 5;
  PerceptronPolicy policy(config);
  const auto plan = mission::paper_plan();
  const int n = static_cast<int>(plan.poi_count());
  const double gain_s = 10, penalty_s = 23.5;
  std::vector<std::deque<bool>> past(static_cast<std::size_t>(n));  // front = latest
  std::mt19937_64 rng(42);
  std::bernoulli_distribution coin(0.3);
  int stays = 0, goes = 0;
  for (int day = 0; day < 25; ++day) {
    std::vector<bool> events;
    for (int i = 0; i < n; ++i) events.push_back(coin(rng));
    std::vector<double> outputs;
    const auto decisions = fly(policy, plan, day, events, gain_s, penalty_s, &outputs);
    for (int i = 0; i < n; ++i) {
      double vote = 0.001;  // B
      for (int j = 0; j < n; ++j) {
        const double dx =
            plan.pois[static_cast<std::size_t>(i)].x_m - plan.pois[static_cast<std::size_t>(j)].x_m;
        const double dy =
            plan.pois[static_cast<std::size_t>(i)].y_m - plan.pois[static_cast<std::size_t>(j)].y_m;
        if (dx * dx + dy * dy > 75.0 * 75.0) continue;
        for (bool e : past[static_cast<std::size_t>(j)]) vote += e ? penalty_s : -gain_s;
      }
      ASSERT_NEAR(outputs[static_cast<std::size_t>(i)], vote, 1e-9)
          << "day " << day << " poi " << i + 1;
      ASSERT_EQ(decisions[static_cast<std::size_t>(i)], vote > 0 ? Decision::wait : Decision::go)
          << "day " << day << " poi " << i + 1;
      (vote > 0 ? stays : goes)++;
    }
    for (int i = 0; i < n; ++i) {
      auto& h = past[static_cast<std::size_t>(i)];
      h.push_front(events[static_cast<std::size_t>(i)]);
      if (h.size() > 5) h.pop_back();
    }
  }
  EXPECT_GT(stays, 50);  // both decisions occur, so the comparison means something
  EXPECT_GT(goes, 50);
  for (int j : policy.neighbourhood(27))
    for (int h = 1; h <= 5; ++h) EXPECT_EQ(policy.weight(27, j, h), 1.0);
}

TEST(Perceptron, NeighbourhoodsOnThePaperGrid) {
  PerceptronPolicy policy;
  const auto plan = mission::paper_plan();
  policy.begin_mission({&plan, 0, 0, kStart, 10});
  // POI 1 is a corner of the 5 x 10 grid (3 neighbours), POI 3 an edge (5), POI 8 inside (8).
  EXPECT_EQ(policy.neighbourhood(1).size(), 4U);
  EXPECT_EQ(policy.neighbourhood(3).size(), 6U);
  EXPECT_EQ(policy.neighbourhood(8).size(), 9U);
  EXPECT_EQ(policy.neighbourhood(8).front(), 8);
}

TEST(Perceptron, TrainingFollowsTheHandComputedSequence) {
  // Two POIs 50 m apart, D = 75 m: each perceptron sees both. H = 2, theta = 12 s, eta = 0.5,
  // gain 10 s, penalty 20 s. Slots: w(i; j, h).
  mission::Plan plan;
  plan.pois = {{0, 0}, {50, 0}};
  PerceptronConfig config;
  config.history = 2;
  config.threshold_s = 12;
  config.learning_rate = 0.5;
  PerceptronPolicy policy(config);
  std::vector<double> y;

  // Mission 1: no history, y = B = 0.001 > 0: stay at both. Outcomes: event at 1, none at 2.
  // Training sees only zero inputs: no weight moves.
  EXPECT_EQ(fly(policy, plan, 0, {true, false}, 10, 20, &y),
            (std::vector<Decision>{Decision::wait, Decision::wait}));
  EXPECT_NEAR(y[0], 0.001, 1e-12);
  EXPECT_EQ(policy.weight(1, 1, 1), 1.0);
  EXPECT_EQ(policy.history(1, 1), 1);
  EXPECT_EQ(policy.history(2, 1), -1);
  EXPECT_EQ(policy.history(1, 2), 0);

  // Mission 2: y1 = B + 20 (1's event) - 10 (2's non-event) = 10.001; y2 the same. Both stay;
  // no events: both mispredicted, so w += 0.5 * (-1) * x:
  // w(1; 1,1) = 0.5, w(1; 2,1) = 1.5, w(2; 2,1) = 1.5, w(2; 1,1) = 0.5; slot 2 had x = 0.
  y.clear();
  EXPECT_EQ(fly(policy, plan, 1, {false, false}, 10, 20, &y),
            (std::vector<Decision>{Decision::wait, Decision::wait}));
  EXPECT_NEAR(y[0], 10.001, 1e-12);
  EXPECT_NEAR(y[1], 10.001, 1e-12);
  EXPECT_EQ(policy.weight(1, 1, 1), 0.5);
  EXPECT_EQ(policy.weight(1, 2, 1), 1.5);
  EXPECT_EQ(policy.weight(2, 2, 1), 1.5);
  EXPECT_EQ(policy.weight(2, 1, 1), 0.5);
  EXPECT_EQ(policy.weight(1, 1, 2), 1.0);

  // Mission 3: history 1: [-1, +1], 2: [-1, -1].
  // y1 = B - 10*0.5 + 20*1 - 10*1.5 - 10*1 = -9.999: go; y2 = B - 10*1.5 - 10*1 - 10*0.5 + 20*1
  // = -9.999: go. Outcomes: event at 1 (mispredicted: w += 0.5 * x), none at 2 (right, but
  // |y2| <= theta: w -= 0.5 * x):
  // w(1; 1,1) = 0, w(1; 1,2) = 1.5, w(1; 2,1) = 1.0, w(1; 2,2) = 0.5;
  // w(2; 2,1) = 2.0, w(2; 2,2) = 1.5, w(2; 1,1) = 1.0, w(2; 1,2) = 0.5.
  y.clear();
  EXPECT_EQ(fly(policy, plan, 2, {true, false}, 10, 20, &y),
            (std::vector<Decision>{Decision::go, Decision::go}));
  EXPECT_NEAR(y[0], -9.999, 1e-12);
  EXPECT_NEAR(y[1], -9.999, 1e-12);
  EXPECT_EQ(policy.weight(1, 1, 1), 0.0);
  EXPECT_EQ(policy.weight(1, 1, 2), 1.5);
  EXPECT_EQ(policy.weight(1, 2, 1), 1.0);
  EXPECT_EQ(policy.weight(1, 2, 2), 0.5);
  EXPECT_EQ(policy.weight(2, 2, 1), 2.0);
  EXPECT_EQ(policy.weight(2, 2, 2), 1.5);
  EXPECT_EQ(policy.weight(2, 1, 1), 1.0);
  EXPECT_EQ(policy.weight(2, 1, 2), 0.5);

  // Mission 4: history 1: [+1, -1], 2: [-1, -1].
  // y1 = B + 20*0 - 10*1.5 - 10*1.0 - 10*0.5 = -29.999; y2 = B - 10*2 - 10*1.5 + 20*1 - 10*0.5
  // = -19.999.
  y.clear();
  fly(policy, plan, 3, {false, false}, 10, 20, &y);
  EXPECT_NEAR(y[0], -29.999, 1e-12);
  EXPECT_NEAR(y[1], -19.999, 1e-12);
}

TEST(Perceptron, ANewPlanStartsOverAndBadConfigsAreRefused) {
  mission::Plan a;
  a.pois = {{0, 0}, {50, 0}};
  mission::Plan b;
  b.pois = {{0, 0}, {500, 0}};
  PerceptronPolicy policy;
  fly(policy, a, 0, {true, true}, 10, 20);
  EXPECT_EQ(policy.history(1, 1), 1);
  policy.begin_mission({&b, 1, 0, kStart, 10});
  EXPECT_EQ(policy.history(1, 1), 0);
  EXPECT_EQ(policy.neighbourhood(1), std::vector<int>{1});
  PerceptronConfig bad;
  bad.history = 0;
  EXPECT_THROW(PerceptronPolicy{bad}, std::invalid_argument);
  bad = {};
  bad.neighbourhood_m = -1;
  EXPECT_NE(check(bad), "");
  bad = {};
  bad.learning_rate = std::nan("");
  EXPECT_NE(check(bad), "");
}

}  // namespace
}  // namespace staygo::policies
