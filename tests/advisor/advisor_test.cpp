// The advisor is the simulator's learned policy with a store behind it: same decisions, same
// p̂, same resets and memory, across reopenings; and its p̂ are the frequencies of the last H
// entries when every (poi, hour) cell is separable.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include "../storage/store_fixtures.hpp"
#include "advisor/advisor.hpp"
#include "core/splitmix64.hpp"
#include "core/text.hpp"
#include "flight/flight_model.hpp"
#include "learning/experience_memory.hpp"
#include "mission/plan.hpp"
#include "policies/adaptive_policy.hpp"
#include "policies/learned_policy.hpp"
#include "policies/static_policies.hpp"
#include "sim/campaign.hpp"
#include "sim/mission_setup.hpp"
#include "sim/simulator.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::advisor {
namespace {

using storage::testing::fixtures::TempDir;

struct PaperSetup {
  mission::Plan plan = mission::paper_plan();
  std::unique_ptr<flight::FlightModel> model =
      flight::make_kinematic_model(flight::FlightParams{}, flight::Profile::guided);
  sim::MissionSetup setup{plan, *model, mission::TaskTimes{}};
};

std::unique_ptr<policies::LearnedPolicy> learned(const storage::Settings& s) {
  auto made = policies::LearnedPolicy::make(s);
  if (!made) throw std::logic_error(made.error().message);
  return std::move(*made);
}

void expect_same_p(double advisor_p, double policy_p, const std::string& where) {
  if (std::isnan(policy_p)) {
    EXPECT_TRUE(std::isnan(advisor_p)) << where;
  } else {
    EXPECT_EQ(advisor_p, policy_p) << where;
  }
}

class AdvisorMatchesLearnedPolicy : public ::testing::TestWithParam<learning::ResetMethod> {};

TEST_P(AdvisorMatchesLearnedPolicy, DecisionsEstimatesResetsAndMemory) {
  TempDir dir;
  const auto path = dir.file("adv.db");
  PaperSetup paper;
  auto world = world::builtin_world("changing");
  ASSERT_TRUE(world) << world.error().message;
  const auto trace = world::generate_trace(*world, 3);

  storage::OpenOptions options;
  options.settings_for_new.reset = GetParam();
  options.settings_for_new.seed = 77;
  auto advisor = Advisor::open(path, options);
  ASSERT_TRUE(advisor) << advisor.error().message;
  auto owned_reference = learned(advisor->settings());
  policies::LearnedPolicy& reference = *owned_reference;

  int resets = 0;
  int goes = 0;
  sim::MissionResult result;
  for (int day = 0; day < world->day_count(); ++day) {
    if (day == 15 || day == 28) {
      // A power cycle: the advisor rebuilds its state from the store alone.
      auto reopened = Advisor::open(path);
      ASSERT_TRUE(reopened) << reopened.error().message;
      EXPECT_TRUE(reopened->warnings().empty());
      advisor = std::move(reopened);
    }
    const double start_s = 8 * 3600.0 + 97 * day;  // drifts, so hours differ a little
    // The reference flies the mission in the simulator...
    sim::fly_mission(paper.setup, reference, sim::TraceDay(trace, day),
                     sim::MissionRequest{start_s, day, 0, false}, result);
    // ... and the advisor is asked at the same POIs and clock times.
    auto estimates = advisor->begin_mission(paper.setup, start_s);
    ASSERT_TRUE(estimates) << estimates.error().message;
    EXPECT_EQ(estimates->day, day);
    EXPECT_EQ(estimates->has_experience, reference.has_model());
    EXPECT_EQ(estimates->hours, reference.context_hours());
    ASSERT_EQ(estimates->estimates.size(),
              paper.plan.poi_count() * reference.context_hours().size());
    for (const auto& e : estimates->estimates)
      expect_same_p(e.p, reference.estimate(e.poi, e.hour),
                    fmt::format("day {} poi {} hour {}", day, e.poi, e.hour));
    for (const auto& v : result.visits) {
      auto advice = advisor->decide(v.poi, v.clock_s);
      ASSERT_TRUE(advice) << advice.error().message;
      ASSERT_EQ(advice->decision, v.decision) << "day " << day << " poi " << v.poi;
      EXPECT_EQ(advice->hour, v.hour);
      EXPECT_EQ(advice->gain_s, v.gain_s);
      EXPECT_EQ(advice->penalty_s, v.penalty_s);
      expect_same_p(advice->p, reference.estimate(v.poi, v.hour), "advice");
      ASSERT_TRUE(advisor->record_visit(v.poi, v.clock_s, v.decision, v.event));
      goes += v.decision == policies::Decision::go ? 1 : 0;
    }
    const auto report = reference.end_mission(policies::MissionOutcome{
        day, start_s, result.mission_time_s, result.daily_penalty_s, result.visits});
    auto summary = advisor->end_mission(result.end_clock_s);
    ASSERT_TRUE(summary) << summary.error().message;
    EXPECT_EQ(summary->reset, report.memory_reset) << "day " << day;
    EXPECT_DOUBLE_EQ(summary->daily_penalty_s, result.daily_penalty_s);
    resets += report.memory_reset ? 1 : 0;
    ASSERT_EQ(advisor->experience(), reference.memory().entries()) << "day " << day;
  }
  EXPECT_GT(goes, 100) << "the learner never went: the comparison tested little";
  EXPECT_GT(resets, 0) << "no reset in the changing world: the replay of resets is untested";
  auto reopened = Advisor::open(path);
  ASSERT_TRUE(reopened);
  EXPECT_EQ(reopened->mission_count(), world->day_count());
  EXPECT_EQ(reopened->experience(), reference.memory().entries());
}

INSTANTIATE_TEST_SUITE_P(Resets, AdvisorMatchesLearnedPolicy,
                         ::testing::Values(learning::ResetMethod::reset1,
                                           learning::ResetMethod::reset2));

TEST(AdvisorPolicy, ACampaignThroughTheStoreMatchesTheLearnedPolicy) {
  TempDir dir;
  PaperSetup paper;
  auto world = world::builtin_world("changing");
  ASSERT_TRUE(world);
  const auto trace = world::generate_trace(*world, 5);
  const sim::CampaignRequest request{8 * 3600.0, 5, world->day_count() - 1, 0};

  auto owned_reference = learned(storage::Settings{});
  policies::LearnedPolicy& reference = *owned_reference;
  const auto want = sim::run_campaign(paper.setup, *world, trace, reference, request);
  auto advisor = Advisor::open(dir.file("run.db"));
  ASSERT_TRUE(advisor);
  const auto got = sim::run_campaign(paper.setup, *world, trace, advisor->policy(), request);
  ASSERT_TRUE(advisor->policy_status()) << advisor->policy_status().error().message;
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].mission_time_s, want[i].mission_time_s) << "day " << i;
    EXPECT_EQ(got[i].reset, want[i].reset) << "day " << i;
    EXPECT_EQ(got[i].go_count, want[i].go_count) << "day " << i;
  }
  auto reopened = Advisor::open(dir.file("run.db"));
  ASSERT_TRUE(reopened);
  EXPECT_EQ(reopened->mission_count(), world->day_count());
  EXPECT_EQ(reopened->experience(), reference.memory().entries());
  auto missions = reopened->missions();
  ASSERT_TRUE(missions);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ((*missions)[i].reset, want[i].reset);
    EXPECT_EQ((*missions)[i].stream, 5u);
    EXPECT_DOUBLE_EQ((*missions)[i].daily_penalty_s, want[i].daily_penalty_s);
  }
}

// The adaptive policy through the store: the simulator's AdaptivePolicy flies each day; the
// advisor, reopened now and then (it then replays every stored mission, results observed in
// order), must decide the same at every POI, learning from each record_visit in flight, and
// declare the same changes.
TEST(AdvisorAdaptive, AcrossReopeningsTheAdvisorDecidesAsTheSimulator) {
  TempDir dir;
  const auto path = dir.file("adaptive.db");
  PaperSetup paper;
  auto world = world::builtin_world("changing");
  ASSERT_TRUE(world) << world.error().message;
  const auto trace = world::generate_trace(*world, 4);
  storage::OpenOptions options;
  options.settings_for_new.policy = policies::PolicyKind::adaptive;
  auto advisor = Advisor::open(path, options);
  ASSERT_TRUE(advisor) << advisor.error().message;
  policies::AdaptivePolicy reference;

  int declared = 0;
  int goes = 0;
  int changed_in_flight = 0;  // decisions that differ from the mission's first estimates
  sim::MissionResult result;
  for (int day = 0; day < world->day_count(); ++day) {
    if (day == 9 || day == 21 || day == 22 || day == 33) {
      auto reopened = Advisor::open(path);  // no options: the store says adaptive
      ASSERT_TRUE(reopened) << reopened.error().message;
      EXPECT_EQ(reopened->settings().policy, policies::PolicyKind::adaptive);
      EXPECT_TRUE(reopened->warnings().empty());
      advisor = std::move(reopened);
    }
    const double start_s = 8 * 3600.0 + 97 * day;
    sim::fly_mission(paper.setup, reference, sim::TraceDay(trace, day),
                     sim::MissionRequest{start_s, day, 0, false}, result);
    auto estimates = advisor->begin_mission(paper.setup, start_s);
    ASSERT_TRUE(estimates) << estimates.error().message;
    EXPECT_EQ(estimates->has_experience, day > 0);
    std::map<std::pair<int, int>, policies::Decision> planned;
    for (const auto& e : estimates->estimates) planned[{e.poi, e.hour}] = e.decision;
    for (const auto& v : result.visits) {
      auto advice = advisor->decide(v.poi, v.clock_s);
      ASSERT_TRUE(advice) << advice.error().message;
      ASSERT_EQ(advice->decision, v.decision) << "day " << day << " poi " << v.poi;
      const auto it = planned.find({v.poi, v.hour});
      if (it != planned.end() && it->second != v.decision) ++changed_in_flight;
      ASSERT_TRUE(advisor->record_visit(v.poi, v.clock_s, v.decision, v.event));
      goes += v.decision == policies::Decision::go ? 1 : 0;
    }
    const auto report = reference.end_mission(policies::MissionOutcome{
        day, start_s, result.mission_time_s, result.daily_penalty_s, result.visits});
    auto summary = advisor->end_mission(result.end_clock_s);
    ASSERT_TRUE(summary) << summary.error().message;
    EXPECT_EQ(summary->reset, report.memory_reset) << "day " << day;
    declared += report.memory_reset ? 1 : 0;
  }
  EXPECT_GT(goes, 300) << "the policy hardly went: the comparison tested little";
  EXPECT_GE(declared, 1) << "the swap on day 21 was not declared";
  EXPECT_GT(changed_in_flight, 0) << "no decision moved in flight: observe() is untested";
  auto missions = Advisor::open(path)->missions();
  ASSERT_TRUE(missions);
  EXPECT_TRUE((*missions)[21].reset) << "the change is in the store's history";
}

TEST(AdvisorAdaptive, ACampaignThroughTheStoreMatchesTheAdaptivePolicy) {
  TempDir dir;
  PaperSetup paper;
  auto world = world::builtin_world("changing");
  ASSERT_TRUE(world);
  const auto trace = world::generate_trace(*world, 6);
  const sim::CampaignRequest request{8 * 3600.0, 6, world->day_count() - 1, 0};
  policies::AdaptivePolicy reference;
  const auto want = sim::run_campaign(paper.setup, *world, trace, reference, request);
  storage::OpenOptions options;
  options.settings_for_new.policy = policies::PolicyKind::adaptive;
  auto advisor = Advisor::open(dir.file("run.db"), options);
  ASSERT_TRUE(advisor);
  const auto got = sim::run_campaign(paper.setup, *world, trace, advisor->policy(), request);
  ASSERT_TRUE(advisor->policy_status()) << advisor->policy_status().error().message;
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].mission_time_s, want[i].mission_time_s) << "day " << i;
    EXPECT_EQ(got[i].reset, want[i].reset) << "day " << i;
  }
  // A reopened store replays to the same state: the next day's decisions agree.
  auto reopened = Advisor::open(dir.file("run.db"));
  ASSERT_TRUE(reopened);
  const double start_s = 8 * 3600.0;
  auto estimates = reopened->begin_mission(paper.setup, start_s);
  ASSERT_TRUE(estimates);
  policies::MissionContext context{&paper.plan, world->day_count(), 6, start_s, 10};
  reference.begin_mission(context);
  for (const auto& e : estimates->estimates)
    EXPECT_EQ(e.p, reference.estimate(e.poi, e.hour)) << "poi " << e.poi << " hour " << e.hour;
}

// A store created with other adaptive settings flies and replays with them (schema 5): the
// campaign through the store equals AdaptivePolicy(config), which differs from the defaults'.
TEST(AdvisorAdaptive, AStoreFliesAndReplaysWithItsOwnAdaptiveSettings) {
  TempDir dir;
  PaperSetup paper;
  auto world = world::builtin_world("changing");
  ASSERT_TRUE(world);
  const auto trace = world::generate_trace(*world, 3);
  const sim::CampaignRequest request{8 * 3600.0, 3, world->day_count() - 1, 0};
  policies::AdaptiveConfig config;
  config.cell_switch = 0.1;
  config.change_hazard_visit = 0.01;
  config.neighbour_switch = 0.2;
  policies::AdaptivePolicy reference(config);
  const auto want = sim::run_campaign(paper.setup, *world, trace, reference, request);
  policies::AdaptivePolicy with_defaults;
  const auto defaults = sim::run_campaign(paper.setup, *world, trace, with_defaults, request);
  int differing_days = 0;
  for (std::size_t i = 0; i < want.size(); ++i)
    differing_days += want[i].mission_time_s != defaults[i].mission_time_s ? 1 : 0;
  EXPECT_GT(differing_days, 3) << "these settings hardly matter: the test would prove little";

  storage::OpenOptions options;
  options.settings_for_new.policy = policies::PolicyKind::adaptive;
  options.settings_for_new.adaptive = config;
  auto advisor = Advisor::open(dir.file("run.db"), options);
  ASSERT_TRUE(advisor) << advisor.error().message;
  const auto got = sim::run_campaign(paper.setup, *world, trace, advisor->policy(), request);
  ASSERT_TRUE(advisor->policy_status()) << advisor->policy_status().error().message;
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].mission_time_s, want[i].mission_time_s) << "day " << i;
    EXPECT_EQ(got[i].reset, want[i].reset) << "day " << i;
  }
  auto reopened = Advisor::open(dir.file("run.db"));  // no options: the store's settings
  ASSERT_TRUE(reopened);
  EXPECT_EQ(reopened->settings().adaptive, config);
  const double start_s = 8 * 3600.0;
  auto estimates = reopened->begin_mission(paper.setup, start_s);
  ASSERT_TRUE(estimates);
  policies::MissionContext context{&paper.plan, world->day_count(), 3, start_s, 10};
  reference.begin_mission(context);
  for (const auto& e : estimates->estimates)
    EXPECT_EQ(e.p, reference.estimate(e.poi, e.hour)) << "poi " << e.poi << " hour " << e.hour;
}

// An abandoned mission (fly ended it: the pilot took over, the link was lost, ...) is kept and
// listed, and never learned from: a store that saw one decides the next missions exactly as a
// store that never did, for the learned and the adaptive policy, in the same advisor and after
// a reopening. (The adaptive policy learns from results in flight, so the advisor that saw the
// partial mission must forget it: checked by its decisions moving mid-mission.)
class AdvisorAbandoned : public ::testing::TestWithParam<policies::PolicyKind> {};

TEST_P(AdvisorAbandoned, IsListedAndNeverLearnedFrom) {
  TempDir dir;
  PaperSetup paper;
  auto world = world::builtin_world("changing");
  ASSERT_TRUE(world) << world.error().message;
  const auto trace = world::generate_trace(*world, 7);
  storage::OpenOptions options;
  options.settings_for_new.policy = GetParam();
  const std::string saw = dir.file("saw.db");
  const std::string never = dir.file("never.db");
  const std::string saw_closed = dir.file("saw-closed.db");  // for the reopening
  const std::string never_closed = dir.file("never-closed.db");
  const int warm_days = 8;
  for (const auto& path : {saw, never, saw_closed, never_closed}) {
    auto advisor = Advisor::open(path, options);
    ASSERT_TRUE(advisor) << advisor.error().message;
    sim::run_campaign(paper.setup, *world, trace, advisor->policy(),
                      sim::CampaignRequest{8 * 3600.0, 7, warm_days - 1, 0});
    ASSERT_TRUE(advisor->policy_status()) << advisor->policy_status().error().message;
  }
  auto a = Advisor::open(saw);
  auto b = Advisor::open(never);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->mission_count(), warm_days);

  // Day 8 as flown (a scripted policy's visits; the events are the trace's).
  const double start_s = 8 * 3600.0 + 40;
  sim::MissionResult flown;
  policies::ScriptedPolicy script({policies::Decision::go, policies::Decision::wait});
  sim::fly_mission(paper.setup, script, sim::TraceDay(trace, warm_days),
                   sim::MissionRequest{start_s, warm_days, 0, false}, flown);
  ASSERT_EQ(flown.visits.size(), paper.plan.poi_count());
  const std::size_t done = 20;  // the pilot takes over after POI 20

  // The advisor that sees the partial mission, and the one that does not.
  ASSERT_TRUE(a->begin_mission(paper.setup, start_s));
  ASSERT_TRUE(b->begin_mission(paper.setup, start_s));
  for (std::size_t i = 0; i < done; ++i) {
    const auto& v = flown.visits[i];
    ASSERT_TRUE(a->decide(v.poi, v.clock_s));
    ASSERT_TRUE(a->record_visit(v.poi, v.clock_s, v.decision, v.event));
  }
  int moved = 0;  // later POIs whose p̂ the partial mission changed in flight
  for (std::size_t i = done; i < flown.visits.size(); ++i) {
    const auto& v = flown.visits[i];
    const auto pa = a->decide(v.poi, v.clock_s);
    const auto pb = b->decide(v.poi, v.clock_s);
    ASSERT_TRUE(pa && pb);
    if (!(pa->p == pb->p || (std::isnan(pa->p) && std::isnan(pb->p)))) ++moved;
  }
  if (GetParam() == policies::PolicyKind::adaptive) {
    EXPECT_GT(moved, 0) << "the partial mission taught the adaptive policy nothing in flight";
  }
  b->abandon_mission();  // b never flew it: nothing recorded
  const Error why{ErrorCode::pilot_override,
                  "the vehicle left GUIDED (now mode 5 LOITER, set by the pilot or another GCS) "
                  "at vehicle time 812.4 s"};
  const double ended_s = flown.visits[done - 1].clock_s + 7.5;
  auto abandoned = a->abandon_mission(why, ended_s);
  ASSERT_TRUE(abandoned) << abandoned.error().message;
  EXPECT_EQ(abandoned->id, 1);
  EXPECT_EQ(abandoned->visits, done);
  EXPECT_EQ(a->mission_count(), warm_days);

  // Listed, with what was known when it ended.
  auto listed = a->abandoned_missions();
  ASSERT_TRUE(listed);
  ASSERT_EQ(listed->size(), 1u);
  const auto& rec = listed->front();
  EXPECT_EQ(rec.code, ErrorCode::pilot_override);
  EXPECT_EQ(rec.reason, why.message);
  EXPECT_EQ(rec.day, warm_days);
  EXPECT_EQ(rec.start_clock_s, start_s);
  EXPECT_EQ(rec.end_clock_s, ended_s);
  EXPECT_EQ(rec.poi_count, static_cast<std::int64_t>(paper.plan.poi_count()));
  ASSERT_EQ(rec.visits.size(), done);
  for (std::size_t i = 0; i < done; ++i) {
    EXPECT_EQ(rec.visits[i].poi, flown.visits[i].poi);
    EXPECT_EQ(rec.visits[i].event, flown.visits[i].event);
    EXPECT_EQ(rec.visits[i].decision, flown.visits[i].decision);
    EXPECT_EQ(rec.visits[i].gain_s, paper.setup.legs()[i].gain_s);
  }
  ASSERT_TRUE(b->abandoned_missions());
  EXPECT_TRUE(b->abandoned_missions()->empty());

  // The next missions: day 8 flown again in full, then day 9, in the same advisors and in
  // reopened ones: the same estimates, decisions and resets.
  const auto same_next = [&](Advisor& x, Advisor& y, const std::string& where) {
    for (int day = warm_days; day < warm_days + 2; ++day) {
      sim::MissionResult full;
      policies::ScriptedPolicy fly_script({policies::Decision::wait, policies::Decision::go});
      sim::fly_mission(paper.setup, fly_script, sim::TraceDay(trace, day),
                       sim::MissionRequest{start_s, day, 0, false}, full);
      auto ex = x.begin_mission(paper.setup, start_s);
      auto ey = y.begin_mission(paper.setup, start_s);
      ASSERT_TRUE(ex && ey);
      EXPECT_EQ(ex->day, day) << where;
      EXPECT_EQ(ex->day, ey->day) << where;
      EXPECT_EQ(ex->has_experience, ey->has_experience) << where;
      ASSERT_EQ(ex->estimates.size(), ey->estimates.size());
      for (std::size_t i = 0; i < ex->estimates.size(); ++i) {
        expect_same_p(ex->estimates[i].p, ey->estimates[i].p, where);
        EXPECT_EQ(ex->estimates[i].decision, ey->estimates[i].decision) << where;
      }
      for (const auto& v : full.visits) {
        auto dx = x.decide(v.poi, v.clock_s);
        auto dy = y.decide(v.poi, v.clock_s);
        ASSERT_TRUE(dx && dy);
        ASSERT_EQ(dx->decision, dy->decision) << where << " day " << day << " POI " << v.poi;
        expect_same_p(dx->p, dy->p, where);
        ASSERT_TRUE(x.record_visit(v.poi, v.clock_s, dx->decision, v.event));
        ASSERT_TRUE(y.record_visit(v.poi, v.clock_s, dy->decision, v.event));
      }
      auto sx = x.end_mission(full.end_clock_s);
      auto sy = y.end_mission(full.end_clock_s);
      ASSERT_TRUE(sx && sy);
      EXPECT_EQ(sx->reset, sy->reset) << where;
      EXPECT_EQ(sx->daily_penalty_s, sy->daily_penalty_s) << where;
    }
    EXPECT_EQ(x.experience(), y.experience()) << where;
  };
  same_next(*a, *b, "the same advisors");
  {
    // The same abandoned mission in a store then closed (power cycle).
    auto c = Advisor::open(saw_closed);
    ASSERT_TRUE(c && c->begin_mission(paper.setup, start_s));
    for (std::size_t i = 0; i < done; ++i) {
      const auto& v = flown.visits[i];
      ASSERT_TRUE(c->record_visit(v.poi, v.clock_s, v.decision, v.event));
    }
    ASSERT_TRUE(c->abandon_mission(why, ended_s));
  }
  auto ra = Advisor::open(saw_closed);
  auto rb = Advisor::open(never_closed);
  ASSERT_TRUE(ra && rb);
  same_next(*ra, *rb, "reopened");
  EXPECT_EQ(ra->abandoned_missions()->size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(Policies, AdvisorAbandoned,
                         ::testing::Values(policies::PolicyKind::learned,
                                           policies::PolicyKind::adaptive),
                         [](const ::testing::TestParamInfo<policies::PolicyKind>& info) {
                           return info.param == policies::PolicyKind::learned ? "Learned"
                                                                              : "Adaptive";
                         });

TEST(AdvisorEstimates, TreeEstimatesAreTheFrequenciesOfTheLastHEntries) {
  TempDir dir;
  mission::Plan plan;
  plan.name = "square";
  plan.pois = {{0, 0}, {40, 0}, {40, 40}, {0, 40}, {0, 80}};
  auto model = flight::make_kinematic_model(flight::FlightParams{}, flight::Profile::guided);
  const sim::MissionSetup setup(plan, *model, mission::TaskTimes{});
  storage::OpenOptions options;
  options.settings_for_new.memory = 3;
  options.settings_for_new.reset = learning::ResetMethod::none;
  auto advisor = Advisor::open(dir.file("freq.db"), options);
  ASSERT_TRUE(advisor);

  // Start 08:45, opT 30 min: context hours 8 and 9. Each POI is sensed at 08:5x or 09:0x.
  const double start_s = 8 * 3600.0 + 45 * 60;
  std::map<std::pair<int, int>, std::vector<bool>> cells;  // independent bookkeeping
  SplitMix64 rng(9);
  for (int day = 0; day < 12; ++day) {
    ASSERT_TRUE(advisor->begin_mission(setup, start_s));
    double clock_s = start_s;
    const int first_in_9 = 1 + day % 6;  // POIs before it are sensed in hour 8, the rest in 9
    for (int poi = 1; poi <= 5; ++poi) {
      clock_s = (poi < first_in_9 ? 8 * 3600.0 + 50 * 60 : 9 * 3600.0 + 60) + poi * 30.0;
      const bool event = rng.next_unit() < 0.2 + 0.15 * poi;
      ASSERT_TRUE(advisor->record_visit(poi, clock_s, policies::Decision::wait, event));
      cells[{poi, hour_of(clock_s)}].push_back(event);
    }
    ASSERT_TRUE(advisor->end_mission(clock_s + 100));
  }
  // Reopen: the estimates come from the store.
  auto reopened = Advisor::open(dir.file("freq.db"));
  ASSERT_TRUE(reopened);
  auto estimates = reopened->begin_mission(setup, start_s);
  ASSERT_TRUE(estimates);
  ASSERT_TRUE(estimates->has_experience);
  EXPECT_EQ(estimates->hours, (std::vector<int>{8, 9}));
  int checked = 0;
  for (const auto& e : estimates->estimates) {
    const auto& events = cells[{e.poi, e.hour}];
    if (events.empty()) continue;
    const std::size_t first = events.size() > 3 ? events.size() - 3 : 0;
    double sum = 0;
    for (std::size_t i = first; i < events.size(); ++i) sum += events[i] ? 1 : 0;
    const double want = sum / static_cast<double>(events.size() - first);
    EXPECT_NEAR(e.p, want, 1e-12) << "poi " << e.poi << " hour " << e.hour;
    const auto& leg = setup.leg_after(e.poi);
    EXPECT_EQ(e.decision, policies::go_pays(want, leg.gain_s, leg.penalty_s)
                              ? policies::Decision::go
                              : policies::Decision::wait);
    ++checked;
  }
  EXPECT_EQ(checked, 10);
}

TEST(AdvisorApi, RefusesBadVisitsAndKeepsTheMissionOpen) {
  TempDir dir;
  PaperSetup paper;
  auto advisor = Advisor::open(dir.file("api.db"));
  ASSERT_TRUE(advisor);
  EXPECT_FALSE(advisor->decide(1, 8 * 3600.0));  // nothing begun
  auto estimates = advisor->begin_mission(paper.setup, 8 * 3600.0);
  ASSERT_TRUE(estimates);
  EXPECT_FALSE(estimates->has_experience);
  for (const auto& e : estimates->estimates) EXPECT_EQ(e.decision, policies::Decision::wait);
  EXPECT_FALSE(advisor->begin_mission(paper.setup, 8 * 3600.0));  // already open
  auto advice = advisor->decide(51, 8 * 3600.0 + 60);
  ASSERT_FALSE(advice);
  EXPECT_NE(advice.error().message.find("POI 51 is not in plan"), std::string::npos);
  EXPECT_FALSE(advisor->record_visit(2, 8 * 3600.0 + 60, policies::Decision::wait, false));
  EXPECT_FALSE(advisor->record_visit(1, 8 * 3600.0 - 1, policies::Decision::wait, false));
  double clock_s = 8 * 3600.0;
  for (int poi = 1; poi <= 49; ++poi)
    ASSERT_TRUE(advisor->record_visit(poi, clock_s += 30, policies::Decision::wait, poi % 3 == 0));
  auto early = advisor->end_mission(clock_s + 60);
  ASSERT_FALSE(early);
  EXPECT_NE(early.error().message.find("49 of the plan's 50"), std::string::npos);
  EXPECT_FALSE(advisor->record_visit(50, clock_s - 1, policies::Decision::go, true));
  ASSERT_TRUE(advisor->record_visit(50, clock_s + 30, policies::Decision::go, true));
  EXPECT_FALSE(advisor->end_mission(clock_s));  // ends before the last visit
  auto summary = advisor->end_mission(clock_s + 100);
  ASSERT_TRUE(summary) << summary.error().message;
  EXPECT_EQ(summary->day, 0);
  EXPECT_EQ(summary->visits, 50u);
  // Independent daily penalty: waits without an event cost procT; the go at 50 had an event.
  const double want_s = 33 * 10.0 + paper.setup.leg_after(50).penalty_s;
  EXPECT_NEAR(summary->daily_penalty_s, want_s, 1e-9);

  // Another plan is refused: the store's POI numbers belong to the paper plan.
  mission::Plan other;
  other.name = "other";
  other.pois = {{0, 0}, {10, 0}};
  const sim::MissionSetup other_setup(other, *paper.model, mission::TaskTimes{});
  auto refused = advisor->begin_mission(other_setup, 9 * 3600.0);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("is not the store's plan"), std::string::npos);
}

}  // namespace
}  // namespace staygo::advisor
