// The decision benchmark: deterministic for any number of threads, equal to campaigns flown
// directly, metrics equal to a second computation from the CSV, and the issue's checks on
// the full stable and flip7 worlds.
#include "benchmark/benchmark.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "benchmark/output.hpp"
#include "mission/plan.hpp"
#include "policies/registry.hpp"
#include "sim/mission_setup.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::benchmark {
namespace {

BenchRequest small_request(int jobs) {
  BenchRequest request;
  request.setup = app::paper_setup();
  request.worlds = {"stable", "flip7"};
  request.traces = 3;
  request.days = 16;
  request.jobs = jobs;
  return request;
}

TEST(Bench, OutputsDoNotDependOnTheNumberOfThreads) {
  auto one = run_benchmark(small_request(1));
  auto three = run_benchmark(small_request(3));
  ASSERT_TRUE(one) << one.error().message;
  ASSERT_TRUE(three) << three.error().message;
  EXPECT_EQ(bench_csv(*one), bench_csv(*three));
  EXPECT_EQ(bench_json(*one).dump(), bench_json(*three).dump());
  const auto f1 = bench_figures(*one), f3 = bench_figures(*three);
  ASSERT_EQ(f1.size(), 3U);  // a figure per world and the median/worst one
  for (std::size_t i = 0; i < f1.size(); ++i) {
    EXPECT_EQ(f1[i].dat, f3[i].dat);
    EXPECT_EQ(f1[i].script, f3[i].script);
  }
  EXPECT_EQ(bench_report(*one, {}, f1, "staygo bench", true),
            bench_report(*three, {}, f3, "staygo bench", true));
}

TEST(Bench, EveryBenchmarkedPolicyOfTheRegistryIsFlown) {
  auto r = run_benchmark(small_request(2));
  ASSERT_TRUE(r);
  std::vector<std::string> want;
  for (const auto& p : policies::registered_policies())
    if (p.benchmarked) want.emplace_back(p.name);
  EXPECT_EQ(r->policies, want);
  for (const std::string name : {"wait", "go", "random", "learned", "perceptron"})
    EXPECT_NE(std::find(want.begin(), want.end(), name), want.end()) << name;
  EXPECT_EQ(std::find(want.begin(), want.end(), "oracle"), want.end());
  EXPECT_EQ(r->scenarios, (std::vector<std::string>{"out", "out-in", "in-out"}));
  EXPECT_EQ(r->cells.size(), 2 * 3 * want.size());
}

TEST(Bench, CellsEqualCampaignsFlownDirectly) {
  auto r = run_benchmark(small_request(2));
  ASSERT_TRUE(r);
  const auto& setup = app::paper_setup();
  auto model = app::make_flight_model(setup);
  ASSERT_TRUE(model);
  const sim::MissionSetup mission(mission::paper_plan(), **model, setup.tasks);
  const auto world = world::builtin_world("flip7")->extended(16);
  const std::size_t p = static_cast<std::size_t>(
      std::find(r->policies.begin(), r->policies.end(), "perceptron") - r->policies.begin());
  for (std::size_t s = 0; s < 3; ++s) {
    const auto& cell = r->cell(1, s, p);
    for (int k = 0; k < 3; ++k) {
      auto policy = policies::find_policy("perceptron")->make_default({&world, 0});
      sim::CampaignRequest c;
      c.start_clock_s = cell.start_clock_s;
      c.trace_index = k;
      c.last_day = 15;
      const auto rows =
          sim::run_campaign(mission, world, world::generate_trace(world, k), *policy, c);
      ASSERT_EQ(rows.size(), 16U);
      for (int d = 0; d < 16; ++d) {
        EXPECT_EQ(rows[d].mission_time_s, cell.by_trace[k][d].mission_time_s);
        EXPECT_EQ(rows[d].oracle_time_s, cell.by_trace[k][d].oracle_time_s);
      }
    }
  }
}

// NumPy's default quantile (linear), by hand.
TEST(Bench, QuantileIsLinearBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.95), 3.85);  // numpy.quantile([1,2,3,4], .95)
  EXPECT_DOUBLE_EQ(quantile({7}, 0.95), 7);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4, 5}, 1.0), 5);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

TEST(Bench, MetricsEqualASecondComputationFromTheCsv) {
  auto r = run_benchmark(small_request(2));
  ASSERT_TRUE(r);
  // From the CSV text: the learned policy, world flip7, scenario in-out, days >= 1.
  std::istringstream csv(bench_csv(*r));
  std::string line;
  std::getline(csv, line);
  std::vector<double> ri, minutes;
  std::vector<double> day_sum(16, 0.0);
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 13U);
    if (f[0] != "flip7" || f[1] != "in-out" || f[2] != "learned") continue;
    const int day = std::stoi(f[4]);
    day_sum[static_cast<std::size_t>(day)] += std::stod(f[8]);
    if (day < 1) continue;
    ri.push_back(std::stod(f[8]));
    minutes.push_back(std::stod(f[6]) / 60);
  }
  ASSERT_EQ(ri.size(), 3U * 15);
  std::sort(ri.begin(), ri.end());
  std::sort(minutes.begin(), minutes.end());
  double mean = 0;
  for (double v : ri) mean += v / static_cast<double>(ri.size());
  const std::size_t p = static_cast<std::size_t>(
      std::find(r->policies.begin(), r->policies.end(), "learned") - r->policies.begin());
  const auto m = cell_metrics(r->cell(1, 2, p));
  // The CSV holds 6 decimals.
  EXPECT_NEAR(m.mean_ri_percent, mean, 1e-5);
  EXPECT_NEAR(m.median_ri_percent, ri[22], 1e-5);                         // (45 - 1) * 0.5 = 22
  EXPECT_NEAR(m.p95_ri_percent, ri[41] + (ri[42] - ri[41]) * 0.8, 1e-5);  // 44 * 0.95 = 41.8
  EXPECT_NEAR(m.max_ri_percent, ri.back(), 1e-5);
  EXPECT_NEAR(m.median_time_min, minutes[22], 1e-6);
  EXPECT_NEAR(m.max_time_min, minutes.back(), 1e-6);
  for (int d = 0; d < 16; ++d)
    EXPECT_NEAR(m.mean_ri_by_day[static_cast<std::size_t>(d)],
                day_sum[static_cast<std::size_t>(d)] / 3, 1e-5);
}

TEST(Bench, TheIssuesChecksOnTheFullStableAndFlip7Worlds) {
  BenchRequest request;
  request.setup = app::paper_setup();
  request.worlds = {"stable", "flip7"};
  request.policies = {"learned", "perceptron"};
  request.jobs = 2;
  auto r = run_benchmark(request);  // 20 traces, 61 days
  ASSERT_TRUE(r) << r.error().message;
  for (std::size_t p = 0; p < 2; ++p) {
    for (std::size_t s = 0; s < 3; ++s) {
      // stable, after day 12: within a few percent of the oracle, on average per day
      // (measured: learned 0.3-1.0 %, perceptron 1.5-3.5 % by scenario).
      const auto m = cell_metrics(r->cell(0, s, p));
      double after12 = 0;
      for (int d = 13; d < 61; ++d) after12 += m.mean_ri_by_day[static_cast<std::size_t>(d)] / 48;
      EXPECT_LT(after12, 5.0) << r->policies[p] << " " << r->scenarios[s];
    }
  }
  // flip7: the learned policy's worst case is clearly worse than its median.
  for (std::size_t s = 0; s < 3; ++s) {
    const auto m = cell_metrics(r->cell(1, s, 0));
    EXPECT_GT(m.max_ri_percent, 2 * m.median_ri_percent) << r->scenarios[s];
    EXPECT_GT(m.max_ri_percent - m.median_ri_percent, 10) << r->scenarios[s];
  }
}

}  // namespace
}  // namespace staygo::benchmark
