// `staygo bench` as a user runs it: every file written, identical for any --jobs, and bad
// input as one line with exit status 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct Output {
  int status;
  std::string out;
  std::string err;
};

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("staygo_bench_cli_" + std::to_string(getpid()) + "_" + name);
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Output run(const std::string& args) {
  const auto err = scratch("stderr");
  const std::string command = std::string(STAYGO_BINARY) + " " + args + " 2>" + err.string();
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer{};
  while (pipe && fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, read(err)};
}

TEST(BenchCli, WritesEveryOutputIdenticallyForAnyJobs) {
  // The same folder both times (the report names it): the first run's files read in between.
  const auto a = scratch("a");
  const std::string args = "bench --worlds stable,seasonal --traces 2 --days 9 --quiet --out ";
  ASSERT_EQ(run(args + a.string() + " --jobs 1").status, 0);
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(a))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), a).string());
  std::sort(files.begin(), files.end());
  std::vector<std::string> first;
  for (const auto& f : files) first.push_back(read(a / f));
  for (const std::string want : {"bench.csv", "bench.json", "report.md", "figures/bench_stable.svg",
                                 "figures/bench_seasonal.svg", "figures/bench_median_worst.svg",
                                 "figures/bench_median_worst.gp"})
    EXPECT_NE(std::find(files.begin(), files.end(), want), files.end()) << want;
  // PNGs only with --png.
  EXPECT_EQ(std::find(files.begin(), files.end(), "figures/bench_stable.png"), files.end());

  const auto json = nlohmann::json::parse(read(a / "bench.json"));
  EXPECT_EQ(json["days"], 9);
  EXPECT_EQ(json["traces"], 2);
  const auto& m = json["worlds_metrics"]["seasonal"]["policies"]["perceptron"]["in-out"];
  EXPECT_EQ(m["missions"], 2 * 8);
  EXPECT_EQ(m["mean_ri_percent_by_day"].size(), 8U);
  EXPECT_LE(m["ri_percent"]["median"].get<double>(), m["ri_percent"]["max"].get<double>());
  const auto report = read(a / "report.md");
  EXPECT_THAT(report, HasSubstr("## Ranking per world"));
  EXPECT_THAT(report, HasSubstr("### seasonal"));
  EXPECT_THAT(report, HasSubstr(" beats "));
  // The CSV: a header and a row per world, scenario, policy, trace and day.
  const auto csv = read(a / "bench.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'),
            1 + 2 * 3 * static_cast<long>(json["policies"].size()) * 2 * 9);

  fs::remove_all(a);
  ASSERT_EQ(run(args + a.string() + " --jobs 2").status, 0);
  for (std::size_t i = 0; i < files.size(); ++i)
    EXPECT_TRUE(read(a / files[i]) == first[i]) << files[i] << " differs with --jobs 2";
  fs::remove_all(a);
}

TEST(BenchCli, BadInputIsOneLineAndStatusTwo) {
  const auto out = scratch("bad");
  auto r = run("bench --policies wait,nosuch --traces 1 --days 3 --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("--policies: unknown policy 'nosuch'"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);

  const auto world = scratch("world.toml");
  std::ofstream(world) << "days = 10\n[schedule]\nperiod_days = 3\n[[keyframes]]\nday = 0\n"
                          "[[keyframes]]\nday = 4\n";
  r = run("bench --worlds " + world.string() + " --traces 1 --days 3 --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(world.string() + ":3: schedule.period_days"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  r = run("traces --world " + world.string() + " --seed 1 --out -");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(world.string() + ":3: schedule.period_days"));

  EXPECT_EQ(run("bench --days 1 --out " + out.string()).status, 2);
  r = run("bench --external dqn --traces 1 --days 3 --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("--external: 'dqn' is not NAME=FILE.csv"));
  const auto missions = scratch("missions.csv");
  std::ofstream(missions) << "world,scenario,trace,day,mission_time_s\nstable,out,0,0,1400\n"
                             "stable,out,0,1,-3\n";
  r = run("bench --worlds stable --policies wait --external dqn=" + missions.string() +
          " --traces 1 --days 3 --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(missions.string() + ":3: mission_time_s"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  fs::remove(missions);
  // A failed write: exit 1, naming the file.
  r =
      run("bench --worlds stable --policies wait --traces 1 --days 3 --no-figures --out "
          "/proc/staygo_cannot_write");
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("/proc/staygo_cannot_write"));
  fs::remove(world);
  fs::remove_all(out);
}

}  // namespace
