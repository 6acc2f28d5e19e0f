#include "experiments/reproduce.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "policies/adaptive_policy.hpp"
#include "policies/learned_policy.hpp"
#include "policies/static_policies.hpp"
#include "report/summary.hpp"
#include "sim/campaign.hpp"
#include "world/trace.hpp"

namespace staygo::experiments {
namespace {

ReproduceRequest small_request(int jobs) {
  ReproduceRequest request;
  request.setup = app::paper_setup();
  request.traces = 3;
  request.jobs = jobs;
  return request;
}

TEST(Reproduce, ResultsDoNotDependOnTheNumberOfThreads) {
  auto one = reproduce(small_request(1));
  auto two = reproduce(small_request(2));
  ASSERT_TRUE(one) << one.error().message;
  ASSERT_TRUE(two);
  ASSERT_EQ(one->runs.size(), two->runs.size());
  for (std::size_t r = 0; r < one->runs.size(); ++r) {
    for (std::size_t k = 0; k < 3; ++k) {
      const auto& a = one->runs[r].by_trace[k];
      const auto& b = two->runs[r].by_trace[k];
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t d = 0; d < a.size(); ++d) {
        EXPECT_EQ(a[d].mission_time_s, b[d].mission_time_s);
        EXPECT_EQ(a[d].reset, b[d].reset);
      }
    }
  }
  auto s1 = report::summarize(*one), s2 = report::summarize(*two);
  s1.erase("wall_time_s");
  s2.erase("wall_time_s");
  EXPECT_EQ(s1.dump(), s2.dump());
}

TEST(Reproduce, SharedRunsAreComputedOnce) {
  auto r = reproduce(small_request(2));
  ASSERT_TRUE(r);
  // E3's tree and E1's H = 12 reset1 tree are one run; E5's learned at procT 10 is it too.
  const experiments::Run* e1 = report::find_run(*r, "E1", "tree-H12-reset1", "out");
  EXPECT_EQ(report::find_run(*r, "E3", "tree", "out"), e1);
  EXPECT_EQ(report::find_run(*r, "E5", "learned", "out", 10.0), e1);
  EXPECT_EQ(report::find_run(*r, "E4", "learned", "in-out"),
            report::find_run(*r, "E2", "tree-H12-reset1", "in-out"));
  // E1 7 + E2 7 + E3 2 new + E4 4 new (wait, go, random, adaptive) + E5 (6 procT x 5 policies
  // - 1 shared) per scenario.
  EXPECT_EQ(r->runs.size(), 3u * (7 + 7 + 2 + 4 + 29));
  // The adaptive policy flies E4 and E5 only, one run per scenario and procT.
  EXPECT_NE(report::find_run(*r, "E4", "adaptive", "out"), nullptr);
  EXPECT_NE(report::find_run(*r, "E5", "adaptive", "in-out", 10.0), nullptr);
  EXPECT_EQ(report::find_run(*r, "E1", "adaptive", "out"), nullptr);
  EXPECT_EQ(report::find_run(*r, "E3", "adaptive", "out"), nullptr);
}

TEST(Reproduce, RunsEqualAnIndependentCampaign) {
  auto r = reproduce(small_request(1));
  ASSERT_TRUE(r);
  const experiments::Run* run = report::find_run(*r, "E2", "tree-H8", "out-in");
  ASSERT_NE(run, nullptr);
  // The same campaign flown directly from the modules.
  auto model = app::make_flight_model(app::paper_setup());
  const sim::MissionSetup setup(mission::paper_plan(), **model, app::paper_setup().tasks);
  const auto world = *world::builtin_world("changing");
  const auto stable = *world::builtin_world("stable");
  const auto start = *sim::scenario_start_clock_s(app::paper_setup().scenarios[1], setup, stable);
  EXPECT_EQ(run->start_clock_s, start);
  const auto trace = world::generate_trace(world, 2);
  policies::LearnerSettings config;
  config.memory = 8;
  config.reset = policies::ResetMethod::none;
  auto policy = std::move(*policies::LearnedPolicy::make(config));
  sim::CampaignRequest request;
  request.start_clock_s = start;
  request.trace_index = 2;
  request.last_day = world.day_count() - 1;
  const auto rows = sim::run_campaign(setup, world, trace, *policy, request);
  ASSERT_EQ(rows.size(), run->by_trace[2].size());
  for (std::size_t d = 0; d < rows.size(); ++d) {
    EXPECT_EQ(rows[d].mission_time_s, run->by_trace[2][d].mission_time_s);
    EXPECT_EQ(rows[d].oracle_time_s, run->by_trace[2][d].oracle_time_s);
  }
}

// Each run of the reproduction on trace k for which make_policy gives a policy, flown alone
// from day 0 in its world with its own oracle: every row must equal the reproduction's. Returns
// the runs compared.
template <class MakePolicy>
std::vector<const Run*> expect_runs_equal_alone(const Reproduction& r, int k,
                                                MakePolicy make_policy) {
  std::vector<const Run*> compared;
  auto model = app::make_flight_model(app::paper_setup());
  const auto stable = *world::builtin_world("stable");
  const auto changing = *world::builtin_world("changing");
  const auto stable_trace = world::generate_trace(stable, static_cast<std::uint64_t>(k));
  const auto changing_trace = world::generate_trace(changing, static_cast<std::uint64_t>(k));
  for (const auto& run : r.runs) {
    const auto& world = run.changing_world ? changing : stable;
    std::unique_ptr<policies::Policy> policy = make_policy(run, world);
    if (!policy) continue;
    auto tasks = app::paper_setup().tasks;
    tasks.proc_s = run.proc_s;
    const sim::MissionSetup setup(mission::paper_plan(), **model, tasks);
    sim::CampaignRequest request;
    request.start_clock_s = run.start_clock_s;
    request.trace_index = k;
    request.last_day = world.day_count() - 1;
    const auto rows = sim::run_campaign(
        setup, world, run.changing_world ? changing_trace : stable_trace, *policy, request);
    const auto& flown = run.by_trace[static_cast<std::size_t>(k)];
    EXPECT_EQ(rows.size(), flown.size()) << run.policy.label;
    for (std::size_t d = 0; d < std::min(rows.size(), flown.size()); ++d) {
      std::string a, b;
      sim::append_csv_fields(a, rows[d]);
      sim::append_csv_fields(b, flown[d]);
      EXPECT_EQ(a, b) << run.policy.label << " " << run.scenario << " procT " << run.proc_s
                      << (run.changing_world ? " changing" : " stable") << " day " << d;
    }
    compared.push_back(&run);
  }
  return compared;
}

// Learned runs that share their first days with another are forked from it (E1's memories from
// H = inf, E2's from E1's until the change day): every learned run, every row, equals its
// campaign flown alone from day 0.
TEST(Reproduce, EveryLearnedRunEqualsItsCampaignFlownAlone) {
  auto r = reproduce(small_request(2));
  ASSERT_TRUE(r);
  const auto compared = expect_runs_equal_alone(
      *r, 1,
      [](const experiments::Run& run, const world::World&) -> std::unique_ptr<policies::Policy> {
        if (run.policy.kind != policies::PolicyKind::learned) return nullptr;
        return std::move(*policies::LearnedPolicy::make(run.policy.learned));
      });
  // E1 7 + E2 7 + E3 2 + E5 5 more procT, per scenario.
  EXPECT_EQ(compared.size(), 3U * (7 + 7 + 2 + 5));
}

// The other policies' runs of the changing world fork from their stable runs at the change day
// (E4's wait, go, random and adaptive from E5's at procT 10), and the changing world's oracle
// takes the stable one's days before it: every such run, every row (the oracle's time
// included), equals its campaign flown alone from day 0 with its own oracle.
TEST(Reproduce, EveryRunOfTheOtherPoliciesEqualsItsCampaignFlownAlone) {
  auto r = reproduce(small_request(2));
  ASSERT_TRUE(r);
  const auto compared = expect_runs_equal_alone(
      *r, 2,
      [](const experiments::Run& run,
         const world::World& world) -> std::unique_ptr<policies::Policy> {
        if (run.policy.kind == policies::PolicyKind::learned) return nullptr;
        if (run.policy.kind == policies::PolicyKind::adaptive)
          return std::make_unique<policies::AdaptivePolicy>();
        return std::move(*policies::make_static_policy(run.policy.label, world));
      });
  // E4's four, per scenario: they are forks, compared here.
  EXPECT_EQ(std::count_if(compared.begin(), compared.end(),
                          [](const experiments::Run* run) { return run->changing_world; }),
            3 * 4);
}

// E4's adaptive line is the adaptive policy with its declared defaults, flown directly.
TEST(Reproduce, TheAdaptiveRunOfE4EqualsAnIndependentCampaign) {
  auto r = reproduce(small_request(1));
  ASSERT_TRUE(r);
  const experiments::Run* run = report::find_run(*r, "E4", "adaptive", "out");
  ASSERT_NE(run, nullptr);
  auto model = app::make_flight_model(app::paper_setup());
  const sim::MissionSetup setup(mission::paper_plan(), **model, app::paper_setup().tasks);
  const auto world = *world::builtin_world("changing");
  const auto trace = world::generate_trace(world, 1);
  policies::AdaptivePolicy policy;
  sim::CampaignRequest request;
  request.start_clock_s = run->start_clock_s;
  request.trace_index = 1;
  request.last_day = world.day_count() - 1;
  const auto rows = sim::run_campaign(setup, world, trace, policy, request);
  ASSERT_EQ(rows.size(), run->by_trace[1].size());
  int resets = 0;
  for (std::size_t d = 0; d < rows.size(); ++d) {
    EXPECT_EQ(rows[d].mission_time_s, run->by_trace[1][d].mission_time_s) << "day " << d;
    EXPECT_EQ(rows[d].reset, run->by_trace[1][d].reset) << "day " << d;
    resets += rows[d].reset ? 1 : 0;
  }
  EXPECT_GE(resets, 1) << "the swap of day 21 was not declared: not the adaptive policy";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Reproduce, CommandWritesByteIdenticalCsvForAnyJobs) {
  for (const char* jobs : {"1", "2"}) {
    const std::string cmd = std::string(STAYGO_BINARY) +
                            " reproduce --quiet --no-figures --traces 2 --jobs " + jobs +
                            " --out /tmp/staygo_repro_jobs" + jobs;
    ASSERT_EQ(std::system(cmd.c_str()), 0);
  }
  for (const char* file : {"E1.csv", "E2.csv", "E3.csv", "E4.csv", "E5.csv"}) {
    const auto a = slurp(std::string("/tmp/staygo_repro_jobs1/") + file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, slurp(std::string("/tmp/staygo_repro_jobs2/") + file)) << file;
  }
  auto drop_wall = [](std::string s) {
    const auto at = s.find("\"wall_time_s\"");
    return at == std::string::npos ? s : s.erase(at, s.find('\n', at) - at);
  };
  EXPECT_EQ(drop_wall(slurp("/tmp/staygo_repro_jobs1/summary.json")),
            drop_wall(slurp("/tmp/staygo_repro_jobs2/summary.json")));
}

}  // namespace
}  // namespace staygo::experiments
