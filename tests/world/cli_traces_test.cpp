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
