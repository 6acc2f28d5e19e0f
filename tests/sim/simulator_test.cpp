#include "sim/simulator.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/splitmix64.hpp"
#include "core/text.hpp"
#include "fake_flight.hpp"
#include "policies/static_policies.hpp"
#include "sim/campaign.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::sim {
namespace {

using policies::Decision;

mission::Plan line_plan(int n, double spacing_m) {
  mission::Plan plan;
  plan.name = "line";
  plan.home = {-spacing_m, 0};
  for (int i = 0; i < n; ++i) plan.pois.push_back({spacing_m * i, 0});
  return plan;
}

// Eqs. (1)-(2) written out here from the flight model's own answers, independent of both the
// simulator and sim::mission_time_from_equations.
double eq1(const flight::FlightModel& model, const mission::Plan& plan, const mission::TaskTimes& t,
           std::span<const policies::VisitOutcome> visits) {
  double total = model.takeoff_time_s() + model.leg_time_s(plan.leg_m(0)) + model.land_time_s();
  for (const auto& v : visits) {
    const double flight = model.leg_time_s(plan.leg_m(static_cast<std::size_t>(v.poi)));
    const double penalty =
        model.penalty_time_s(plan.leg_m(static_cast<std::size_t>(v.poi)), t.proc_s);
    const double gain = std::min(t.proc_s, flight);
    const int e = v.event, d = v.decision == Decision::go;
    total += t.sense_s + t.proc_s + flight + e * d * penalty - (1 - e) * d * gain + e * t.action_s;
  }
  return total;
}

TEST(Simulator, EveryPolicyMatchesEquationsOneAndTwo) {
  const testing::AffineFlight model;
  const auto plan = line_plan(12, 50);
  const mission::TaskTimes tasks{1, 10, 5};
  const MissionSetup setup(plan, model, tasks);
  world::World w("test", 3, 12, 0.0);
  SplitMix64 rng(7);
  for (int day = 0; day < 3; ++day)
    for (int poi = 1; poi <= 12; ++poi)
      for (int h = 0; h < 24; ++h) w.set_p(day, poi, h, rng.next_unit());
  for (const char* name : {"wait", "go", "random", "oracle"}) {
    auto made = policies::make_static_policy(name, w);
    ASSERT_TRUE(made);
    auto policy = std::move(*made);
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      const auto trace = world::generate_trace(w, seed);
      for (int day = 0; day < 3; ++day) {
        MissionResult r;
        fly_mission(setup, *policy, TraceDay(trace, day),
                    {8 * 3600.0 + 59 * 60 + 30, day, seed, true}, r);
        ASSERT_EQ(r.visits.size(), 12u);
        EXPECT_NEAR(r.mission_time_s, eq1(model, plan, tasks, r.visits), 1e-9) << name;
        EXPECT_NEAR(r.mission_time_s, mission_time_from_equations(setup, r.visits), 1e-9);
        for (const auto& v : r.visits) {
          EXPECT_EQ(v.event, trace.event(day, v.poi, v.hour));
          EXPECT_EQ(v.hour, hour_of(v.clock_s));
        }
        // The timeline is in clock order and ends with the landing.
        for (std::size_t i = 1; i < r.timeline.size(); ++i) {
          EXPECT_LE(r.timeline[i - 1].clock_s, r.timeline[i].clock_s + 1e-9);
        }
        EXPECT_EQ(r.timeline.back().kind, EventKind::landed);
        EXPECT_DOUBLE_EQ(r.timeline.back().clock_s - r.timeline.front().clock_s, r.mission_time_s);
      }
    }
  }
}

TEST(Simulator, OracleFollowsEquationThree) {
  const testing::AffineFlight model;
  const auto plan = line_plan(10, 50);
  const MissionSetup setup(plan, model, {1, 10, 5});
  world::World w("test", 1, 10, 0.0);
  for (int poi = 1; poi <= 10; ++poi)
    for (int h = 0; h < 24; ++h) w.set_p(0, poi, h, poi / 10.0);
  policies::OraclePolicy oracle(w);
  const auto trace = world::generate_trace(w, 3);
  MissionResult r;
  fly_mission(setup, oracle, TraceDay(trace, 0), {12 * 3600.0, 0, 0, false}, r);
  const double penalty = model.penalty_time_s(50, 10);  // 10.5 s
  for (const auto& v : r.visits) {
    const double p = v.poi / 10.0;
    // eq. (3): go iff (1 - p) procT > p penaltyT.
    EXPECT_EQ(v.decision == Decision::go, (1 - p) * 10 > p * penalty) << "poi " << v.poi;
  }
}

// oracle-yesterday decides with the true p of the day before (day 0 with day 0's, a day past
// the world's last with the last day's), eq. (3) written out here.
TEST(Simulator, YesterdaysOracleDecidesWithTheDayBefore) {
  const testing::AffineFlight model;
  const auto plan = line_plan(10, 50);
  const MissionSetup setup(plan, model, {1, 10, 5});
  world::World w("test", 3, 10, 0.0);
  auto p_of = [](int day, int poi) {
    return day == 1 ? 1 - poi / 10.0 : (day == 0 ? poi / 10.0 : 0.5 + 0.05 * (poi % 3));
  };
  for (int day = 0; day < 3; ++day)
    for (int poi = 1; poi <= 10; ++poi)
      for (int h = 0; h < 24; ++h) w.set_p(day, poi, h, p_of(day, poi));
  auto made = policies::make_static_policy("oracle-yesterday", w);
  ASSERT_TRUE(made);
  EXPECT_EQ((*made)->name(), "oracle-yesterday");
  const auto trace = world::generate_trace(w, 3);
  const double penalty = model.penalty_time_s(50, 10);
  int changed = 0;  // decisions that differ from today's oracle: the lag is seen
  const std::pair<int, int> days[] = {{0, 0}, {1, 0}, {2, 1}, {5, 2}};  // (day, p known)
  for (const auto& [day, known_day] : days) {
    MissionResult r;
    fly_mission(setup, **made, TraceDay(trace, std::min(day, 2)), {12 * 3600.0, day, 0, false}, r);
    ASSERT_EQ(r.visits.size(), 10U);
    for (const auto& v : r.visits) {
      const double p = p_of(known_day, v.poi);
      EXPECT_EQ(v.decision == Decision::go, (1 - p) * 10 > p * penalty)
          << "day " << day << " poi " << v.poi;
      const double today = p_of(std::min(day, 2), v.poi);
      changed += ((1 - p) * 10 > p * penalty) != ((1 - today) * 10 > today * penalty);
    }
  }
  EXPECT_GT(changed, 0);
}

TEST(Simulator, RandomPolicyUsesTheSpecStream) {
  const testing::AffineFlight model;
  const auto plan = line_plan(30, 50);
  const MissionSetup setup(plan, model, {1, 10, 5});
  world::World w("test", 5, 30, 0.3);
  const auto trace = world::generate_trace(w, 0);
  policies::RandomPolicy random;
  for (std::uint64_t k : {0ULL, 7ULL, 19ULL}) {
    for (int day : {0, 4}) {
      MissionResult r;
      fly_mission(setup, random, TraceDay(trace, day), {8 * 3600.0, day, k, false}, r);
      SplitMix64 coin(k * 1000003ULL + static_cast<std::uint64_t>(day) + (0x5EEDULL << 32));
      for (const auto& v : r.visits) {
        EXPECT_EQ(v.decision == Decision::go,
                  static_cast<double>(coin.next() >> 11) * 0x1.0p-53 < 0.5);
      }
    }
  }
}

TEST(Simulator, WrongGoTimelineHasAbortBackAndWholeLegAgain) {
  const testing::AffineFlight model;
  const auto plan = line_plan(2, 50);
  const MissionSetup setup(plan, model, {1, 10, 5});
  policies::GoPolicy go;
  MissionResult r;
  fly_mission(setup, go, FixedEvents({true, false}), {0, 0, 0, true}, r);
  // takeoff 10, leg 15 -> arrive 25, sense to 26, result at 36, back at 36 + 10.5, action to 51.5,
  // leg 15 -> arrive POI 2 at 66.5, sense to 67.5, go, leg to home (100 m) 27.5 -> 95, land 115.
  EXPECT_NEAR(r.mission_time_s, 115.0, 1e-9);
  std::vector<EventKind> kinds;
  for (const auto& e : r.timeline)
    if (e.poi == 1) kinds.push_back(e.kind);
  const std::vector<EventKind> expected{
      EventKind::arrive,       EventKind::sense_start, EventKind::sense_end, EventKind::decision,
      EventKind::depart,       EventKind::result,      EventKind::abort,     EventKind::back,
      EventKind::action_start, EventKind::action_end,  EventKind::depart};
  EXPECT_EQ(kinds, expected);
}

TEST(Simulator, ProcessingLongerThanTheLegWaitsAtTheNextPoi) {
  const testing::AffineFlight model;
  const auto plan = line_plan(2, 10);  // legs 10 m: 5 s of flight
  const MissionSetup setup(plan, model, {1, 12, 5});
  EXPECT_TRUE(setup.leg_after(1).result_after_arrival);
  EXPECT_DOUBLE_EQ(setup.leg_after(1).gain_s, 5.0);
  EXPECT_DOUBLE_EQ(setup.leg_after(1).penalty_s, 5.0);
  policies::GoPolicy go;
  MissionResult none, event;
  fly_mission(setup, go, FixedEvents({false, false}), {0, 0, 0, true}, none);
  fly_mission(setup, go, FixedEvents({true, false}), {0, 0, 0, true}, event);
  // No event: POI 2's sensing starts when POI 1's result arrives (12 s after leaving).
  EXPECT_DOUBLE_EQ(none.visits[1].clock_s - none.visits[0].clock_s, 1 + 12);
  // An event: hover at POI 2 until the result, a whole leg back, act, the whole leg again.
  EXPECT_DOUBLE_EQ(event.visits[1].clock_s - event.visits[0].clock_s, 1 + 12 + 5 + 5 + 5);
  EXPECT_NEAR(none.mission_time_s, eq1(model, plan, setup.tasks(), none.visits), 1e-9);
  EXPECT_NEAR(event.mission_time_s, eq1(model, plan, setup.tasks(), event.visits), 1e-9);
}

TEST(Campaign, RelativeIncreaseIsAgainstTheOracleOnTheSameEvents) {
  const testing::AffineFlight model;
  const auto plan = line_plan(8, 50);
  const MissionSetup setup(plan, model, {1, 10, 5});
  world::World w("test", 4, 8, 0.4);
  const auto trace = world::generate_trace(w, 11);
  policies::WaitPolicy wait;
  const auto rows = run_campaign(setup, w, trace, wait, {9 * 3600.0, 11, 3, 0});
  ASSERT_EQ(rows.size(), 4u);
  policies::OraclePolicy oracle(w);
  for (const auto& row : rows) {
    MissionResult best;
    fly_mission(setup, oracle, TraceDay(trace, row.day), {9 * 3600.0, row.day, 11, false}, best);
    EXPECT_DOUBLE_EQ(row.oracle_time_s, best.mission_time_s);
    EXPECT_NEAR(row.ri_percent, 100 * (row.mission_time_s / best.mission_time_s - 1), 1e-9);
  }
}

// The shared oracle is the same oracle: a campaign compared with oracle_campaign's times (flown
// once, through SharedOracle) has the rows of one that flies its own oracle beside it.
TEST(Campaign, SharedOracleGivesTheRowsOfTheOracleFlownBeside) {
  const testing::AffineFlight model;
  const auto plan = line_plan(8, 50);
  const MissionSetup setup(plan, model, {1, 10, 5});
  world::World w("test", 6, 8, 0.4);
  const auto trace = world::generate_trace(w, 5);
  const CampaignRequest request{9 * 3600.0, 5, 5, 1};
  SharedOracle shared(2);
  const auto times = shared.times(1, setup, w, trace, request);
  ASSERT_EQ(times.size(), 5u);
  EXPECT_EQ(shared.times(1, setup, w, trace, request).data(), times.data());  // flown once
  for (const char* name : {"go", "random"}) {
    auto a = policies::make_static_policy(name, w);
    auto b = policies::make_static_policy(name, w);
    const auto beside = run_campaign(setup, w, trace, **a, request);
    const auto against = run_campaign(setup, trace, **b, request, times);
    ASSERT_EQ(beside.size(), against.size());
    for (std::size_t d = 0; d < beside.size(); ++d) {
      EXPECT_EQ(beside[d].oracle_time_s, against[d].oracle_time_s);
      EXPECT_EQ(beside[d].mission_time_s, against[d].mission_time_s);
      EXPECT_EQ(beside[d].ri_percent, against[d].ri_percent);
    }
  }
  policies::WaitPolicy wait;
  EXPECT_THROW(run_campaign(setup, trace, wait, request, times.first(4)), std::logic_error);
}

// The CSV fields of a row, against fmt formatting them one by one.
TEST(Campaign, CsvFieldsAreTheRowsNumbers) {
  DayRow row{3, 12, 28800.0, 1560.5450001, 1406.715, 10.935406249, 242.3399999, true, 30, 15};
  std::string out;
  append_csv_fields(out, row);
  EXPECT_EQ(out, fmt::format("{},{},{:.6f},{:.6f},{:.6f},{:.6f},{},{:.6f},{},{}\n", 3, 12, 28800.0,
                             1560.5450001, 1406.715, 10.935406249, 1, 242.3399999, 30, 15));
}

}  // namespace
}  // namespace staygo::sim
