// A policy flown elsewhere joins the benchmark through its mission times: fed the `go` policy's
// own missions it ranks as `go` does, and a malformed file is one error naming file and line.
#include "benchmark/external.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/setup.hpp"
#include "benchmark/benchmark.hpp"
#include "benchmark/output.hpp"

namespace staygo::benchmark {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path external_scratch(const std::string& name) {
  return fs::temp_directory_path() / ("staygo_external_" + std::to_string(getpid()) + "_" + name);
}

BenchRequest external_request() {
  BenchRequest request;
  request.setup = app::paper_setup();
  request.worlds = {"stable", "flip7"};
  request.policies = {"wait", "go"};
  request.traces = 2;
  request.days = 9;
  request.jobs = 2;
  return request;
}

// The rows of bench.csv for one policy, written at full precision (bench.csv keeps 6 decimals).
std::string missions_of(const BenchResult& r, std::size_t policy) {
  std::ostringstream csv;
  csv << "world,scenario,trace,day,mission_time_s,daily_penalty_s,go_count,event_count,reset\n";
  csv.precision(17);
  for (std::size_t w = 0; w < r.worlds.size(); ++w)
    for (std::size_t s = 0; s < r.scenarios.size(); ++s)
      for (const auto& trace : r.cell(w, s, policy).by_trace)
        for (const auto& row : trace)
          csv << r.worlds[w] << ',' << r.scenarios[s] << ',' << row.trace << ',' << row.day << ','
              << row.mission_time_s << ',' << row.daily_penalty_s << ',' << row.go_count << ','
              << row.event_count << ',' << (row.reset ? 1 : 0) << '\n';
  return csv.str();
}

TEST(BenchExternal, AnotherPolicysMissionsRankAsThatPolicy) {
  auto flown = run_benchmark(external_request());
  ASSERT_TRUE(flown) << flown.error().message;
  const auto file = external_scratch("go.csv");
  std::ofstream(file) << missions_of(*flown, 1);

  auto request = external_request();
  request.external = {{"go_elsewhere", file.string()}};
  auto r = run_benchmark(request);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->policies, (std::vector<std::string>{"wait", "go", "go_elsewhere"}));
  EXPECT_EQ(r->policy_sources[2], file.string());
  EXPECT_EQ(r->missions_flown, flown->missions_flown);  // nothing flown for it
  for (std::size_t w = 0; w < r->worlds.size(); ++w) {
    for (std::size_t s = 0; s < r->scenarios.size(); ++s) {
      const auto& go = r->cell(w, s, 1);
      const auto& ext = r->cell(w, s, 2);
      ASSERT_EQ(ext.by_trace.size(), go.by_trace.size());
      for (std::size_t k = 0; k < go.by_trace.size(); ++k) {
        ASSERT_EQ(ext.by_trace[k].size(), go.by_trace[k].size());
        for (std::size_t d = 0; d < go.by_trace[k].size(); ++d) {
          const auto& a = go.by_trace[k][d];
          const auto& b = ext.by_trace[k][d];
          EXPECT_EQ(b.day, a.day);
          EXPECT_DOUBLE_EQ(b.mission_time_s, a.mission_time_s);
          EXPECT_DOUBLE_EQ(b.oracle_time_s, a.oracle_time_s);
          EXPECT_NEAR(b.ri_percent, a.ri_percent, 1e-9);
          EXPECT_EQ(b.go_count, a.go_count);
          EXPECT_EQ(b.event_count, a.event_count);
        }
      }
      const auto m_go = cell_metrics(go), m_ext = cell_metrics(ext);
      EXPECT_NEAR(m_ext.median_ri_percent, m_go.median_ri_percent, 1e-9);
      EXPECT_NEAR(m_ext.max_ri_percent, m_go.max_ri_percent, 1e-9);
    }
  }
  const auto json = bench_json(*r);
  EXPECT_EQ(json["external_policies"]["go_elsewhere"], file.string());
  EXPECT_FALSE(bench_json(*flown).contains("external_policies"));
  const auto report = bench_report(*r, json, bench_figures(*r), "staygo bench", true);
  EXPECT_THAT(report, HasSubstr("`go_elsewhere`: flown outside staygo bench"));
  fs::remove(file);
}

TEST(BenchExternal, AMalformedFileIsOneErrorNamingTheLine) {
  const auto file = external_scratch("bad.csv");
  const std::string header = "world,scenario,trace,day,mission_time_s\n";
  auto error_of = [&](const std::string& text) {
    std::ofstream(file) << text;
    auto r = read_external_missions(file.string());
    return r ? std::string("(accepted)") : r.error().message;
  };
  const std::string f = file.string();
  EXPECT_THAT(error_of("world,scenario,trace,day\nstable,out,0,0\n"),
              HasSubstr(f + ":1: no column 'mission_time_s'"));
  EXPECT_THAT(error_of(header + "stable,out,0,0,1400\nstable,out,0,x,1400\n"),
              HasSubstr(f + ":3: day"));
  EXPECT_THAT(error_of(header + "stable,out,0,0,nan\n"), HasSubstr(f + ":2: mission_time_s"));
  EXPECT_THAT(error_of(header + "stable,out,0,0,0\n"), HasSubstr(f + ":2: mission_time_s"));
  EXPECT_THAT(error_of(header + "stable,out,-1,0,1400\n"), HasSubstr(f + ":2: trace"));
  EXPECT_THAT(error_of(header + "stable,out,0,0\n"), HasSubstr(f + ":2: 4 fields"));
  EXPECT_THAT(error_of(header + "stable,out,0,0,1400\n\nstable,out,0,0,1500\n"),
              HasSubstr(f + ":4: world stable, scenario out, trace 0, day 0 is given twice "
                            "(first on line 2)"));
  EXPECT_THAT(error_of(""), HasSubstr(f + ": empty file"));
  EXPECT_EQ(error_of("\xEF\xBB\xBF" + header + "stable,out,0,0,1400\r\n"), "(accepted)");

  // Missions missing for what the benchmark flies: named, before any output.
  std::ofstream(file) << header << "stable,out,0,0,1400\n";
  auto request = external_request();
  request.external = {{"partial", f}};
  auto r = run_benchmark(request);
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error().message, HasSubstr(f + ": no mission for world stable, scenario out, "
                                               "trace 0, day 1"));
  request.external = {{"go", f}};
  r = run_benchmark(request);
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error().message, HasSubstr("--external: the name 'go' is taken"));
  request.external = {{"a b", f}};
  r = run_benchmark(request);
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error().message, HasSubstr("is not a policy name"));
  request.external = {{"x", external_scratch("absent.csv").string()}};
  r = run_benchmark(request);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::not_found);
  fs::remove(file);
}

}  // namespace
}  // namespace staygo::benchmark
