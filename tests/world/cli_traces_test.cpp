// `staygo traces` run as a user would, its output compared with generate_trace.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "mission/plan.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::world {
namespace {

struct Run {
  int status;
  std::string out;
};

// Runs the command through the shell, capturing stdout (and stderr when asked).
Run run(const std::string& args) {
  const std::string command = std::string(STAYGO_BINARY) + " " + args;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {-1, ""};
  std::string out;
  char buf[65536];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string expected_csv(const std::string& world, std::uint64_t seed) {
  std::ostringstream out;
  write_trace_csv(out, generate_trace(*builtin_world(world), seed));
  return out.str();
}

TEST(CliTraces, FileOutputEqualsGenerateTrace) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("staygo_traces_test_" + std::to_string(::getpid()) + ".csv");
  const auto r = run("traces --world changing --seed 11 --quiet --out " + path.string());
  ASSERT_EQ(r.status, 0);
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(text.str(), expected_csv("changing", 11));
  std::filesystem::remove(path);
}

// --world-param sets a parameter the world declares (every command that takes --world).
TEST(CliTraces, WorldParamSetsTheWorldsDeclaredParameters) {
  const auto r =
      run("traces --world flip7 --world-param high=0.9 --world-param low=0.05 --seed 2 "
          "--out - 2>/dev/null");
  ASSERT_EQ(r.status, 0);
  std::ostringstream want;
  write_trace_csv(
      want, generate_trace(
                *load_world("flip7", mission::paper_plan(), {{"high", 0.9}, {"low", 0.05}}), 2));
  EXPECT_EQ(r.out, want.str());
  EXPECT_NE(r.out, expected_csv("flip7", 2));
  for (const std::string bad : {"hgh=0.9", "high=1.5", "high", "high=0.5 --world-param high=0.6"}) {
    const auto e =
        run("traces --world stable --seed 1 --out /dev/null --world-param " + bad + " 2>&1");
    EXPECT_EQ(e.status, 2) << bad;
    EXPECT_THAT(e.out, ::testing::StartsWith("staygo: --world-param: ")) << bad;
    EXPECT_EQ(std::count(e.out.begin(), e.out.end(), '\n'), 1) << e.out;
  }
  const auto same = run("run --traces 0-0 --days 0-2 --world-param high=0.6 --csv - 2>/dev/null");
  const auto plain = run("run --traces 0-0 --days 0-2 --csv - 2>/dev/null");
  const auto other = run("run --traces 0-0 --days 0-2 --world-param high=0.7 --csv - 2>/dev/null");
  ASSERT_EQ(same.status, 0);
  EXPECT_EQ(same.out, plain.out) << "0.6 is the default";
  EXPECT_NE(other.out, plain.out);
}

TEST(CliTraces, StdoutOutputEqualsGenerateTraceAndSummaryGoesToStderr) {
  const auto r = run("traces --world stable --plan paper --seed 4 --out - 2>/dev/null");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(r.out, expected_csv("stable", 4));
  const auto summary = run("traces --world stable --seed 4 --out - 2>&1 >/dev/null");
  long long events = 0;
  const auto t = generate_trace(*builtin_world("stable"), 4);
  for (int d = 0; d < 31; ++d)
    for (int p = 1; p <= 50; ++p)
      for (int h = 0; h < 24; ++h) events += t.event(d, p, h);
  EXPECT_THAT(summary.out, ::testing::HasSubstr(std::to_string(events) + " events"));
  EXPECT_THAT(summary.out, ::testing::HasSubstr("31 days"));
}

TEST(CliTraces, BadInputIsOneLineAndExitStatus2) {
  const auto world = run("traces --world /nonexistent/w.toml --seed 1 --out - 2>&1");
  EXPECT_EQ(world.status, 2);
  EXPECT_THAT(world.out, ::testing::HasSubstr("/nonexistent/w.toml"));
  EXPECT_EQ(std::count(world.out.begin(), world.out.end(), '\n'), 1);
  const auto plan = run("traces --world stable --plan /nonexistent/p.csv --seed 1 --out - 2>&1");
  EXPECT_EQ(plan.status, 2);
  EXPECT_THAT(plan.out, ::testing::HasSubstr("/nonexistent/p.csv"));
  // An output that cannot be written is a failed write (status 1) naming the file, one line.
  const auto out = run("traces --world stable --seed 1 --out /nonexistent/dir/t.csv 2>&1");
  EXPECT_EQ(out.status, 1);
  EXPECT_THAT(out.out, ::testing::HasSubstr("/nonexistent/dir/t.csv"));
  EXPECT_EQ(std::count(out.out.begin(), out.out.end(), '\n'), 1);
  EXPECT_EQ(run("traces --world stable --out - 2>&1").status, 2);            // --seed is required
  EXPECT_EQ(run("traces --world stable --seed -1 --out - 2>&1").status, 2);  // seeds are >= 0
}

}  // namespace
}  // namespace staygo::world
