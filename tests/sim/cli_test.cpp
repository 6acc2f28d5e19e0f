// The simulator through the command line, checked against eqs. (1)-(2) evaluated from what
// `staygo timings` and `staygo traces` print, as a user could do by hand.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace {

struct Output {
  int status;
  std::string out;
};

// Per process: ctest runs these tests in parallel.
std::string err_path() { return "/tmp/staygo_cli_test_err." + std::to_string(getpid()); }

Output run(const std::string& args) {
  const std::string command = std::string(STAYGO_BINARY) + " " + args + " 2>" + err_path();
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer{};
  while (pipe && fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string last_stderr() {
  std::ifstream in(err_path());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Cli, SimulatedMissionTimeEqualsEquationsFromPrintedTimingsAndTrace) {
  const auto timings = nlohmann::json::parse(run("timings --json").out);
  const double takeoff = timings["takeoff_s"], land = timings["land_s"];
  const double leg50 = timings["leg_s"]["50"], leg500 = timings["leg_s"]["500"];
  const double penalty = timings["penalty_s"]["10"];
  // The trace as a table (day, poi, hour) -> event.
  const auto trace_csv = run("traces --world stable --seed 4 --out - --quiet").out;
  std::map<std::array<int, 3>, int> events;
  std::istringstream lines(trace_csv);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::array<int, 4> v{};
    std::sscanf(line.c_str(), "%d,%d,%d,%d", &v[0], &v[1], &v[2], &v[3]);
    events[{v[0], v[1], v[2]}] = v[3];
  }
  for (const char* policy : {"wait", "go", "random", "oracle", "learned"}) {
    for (const char* scenario : {"out", "in-out"}) {
      const auto out = run(std::string("simulate --json --trace 4 --day 3 --policy ") + policy +
                           " --scenario " + scenario);
      ASSERT_EQ(out.status, 0) << last_stderr();
      const auto j = nlohmann::json::parse(out.out);
      double total = takeoff + leg50 + land;  // takeoff, home -> POI 1 (50 m), landing
      ASSERT_EQ(j["decisions"].size(), 50u);
      for (const auto& d : j["decisions"]) {
        const int poi = d["poi"], hour = d["hour"], e = d["event"];
        EXPECT_EQ(e, (events[{3, poi, hour}])) << policy << " poi " << poi;
        const int go = d["decision"] == "go";
        const double flight = poi == 50 ? leg500 : leg50;
        total += 1 + 10 + flight + e * go * penalty - (1 - e) * go * 10 + e * 5;
      }
      EXPECT_NEAR(j["mission_time_s"].get<double>(), total, 1e-6) << policy << " " << scenario;
      // The oracle's decisions follow eq. (3) with the stable world's p.
      if (std::string(policy) == "oracle") {
        for (const auto& d : j["decisions"]) {
          const int poi = d["poi"], hour = d["hour"];
          const bool red = poi >= 21 && poi <= 45, window = hour >= 12 && hour <= 15;
          const double p = red != window ? 0.6 : 0.1;
          EXPECT_EQ(d["decision"] == "go", (1 - p) * 10 > p * penalty);
        }
      }
    }
  }
}

TEST(Cli, RunRowsMatchSimulateAndCarryRelativeIncrease) {
  const auto csv = run("run --policy go --scenario out-in --traces 2-2 --days 5-6").out;
  std::istringstream lines(csv);
  std::string header, row;
  std::getline(lines, header);
  EXPECT_NE(header.find("trace,day,start_clock_s,mission_time_s,oracle_time_s,ri"),
            std::string::npos);
  int rows = 0;
  while (std::getline(lines, row)) {
    ++rows;
    std::vector<std::string> f;
    std::stringstream ss(row);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    const int day = std::stoi(f[5]);
    const double t = std::stod(f[7]), oracle = std::stod(f[8]), ri = std::stod(f[9]);
    const auto sim = nlohmann::json::parse(
        run("simulate --json --policy go --scenario out-in --trace 2 --day " + std::to_string(day))
            .out);
    const auto best = nlohmann::json::parse(
        run("simulate --json --policy oracle --scenario out-in --trace 2 --day " +
            std::to_string(day))
            .out);
    EXPECT_NEAR(t, sim["mission_time_s"].get<double>(), 1e-5);
    EXPECT_NEAR(oracle, best["mission_time_s"].get<double>(), 1e-5);
    EXPECT_NEAR(ri, 100 * (t - oracle) / oracle, 1e-5);
  }
  EXPECT_EQ(rows, 2);
}

TEST(Cli, RunWithAStoreContinuesTheCampaign) {
  const std::string db = "/tmp/staygo_cli_test.db";
  std::remove(db.c_str());
  std::remove((db + "-wal").c_str());
  std::remove((db + "-shm").c_str());
  const auto whole = run("run --policy learned --traces 1-1 --days 0-14").out;
  const auto first = run("run --policy learned --traces 1-1 --days 0-9 --db " + db);
  ASSERT_EQ(first.status, 0) << last_stderr();
  const auto second = run("run --policy learned --traces 1-1 --db " + db + " --days 10-14");
  ASSERT_EQ(second.status, 0) << last_stderr();
  // Header + days 0-9, then header + days 10-14: together the uninterrupted campaign.
  auto body = [](const std::string& s) { return s.substr(s.find('\n') + 1); };
  EXPECT_EQ(body(first.out) + body(second.out), body(whole));
  // Starting again at day 0 would rewrite history: refused.
  EXPECT_EQ(run("run --policy learned --traces 1-1 --days 0-3 --db " + db).status, 2);
}

TEST(Cli, BadInputIsOneLineAndStatusTwo) {
  for (const char* args :
       {"simulate --policy sometimes", "simulate --proc-time -3",
        "simulate --plan /nonexistent.csv", "simulate --params /nonexistent.parm",
        "simulate --trace-file /nonexistent.csv", "simulate --scenario noon", "simulate --day 99",
        "run --policy go --traces 5-2", "run --policy learned --memory 0",
        "run --policy learned --regressor forest", "reproduce --png --no-figures --out /tmp",
        "bench --png --no-figures --out /tmp", "sweep merge /tmp --png --no-figures"}) {
    const auto out = run(args);
    EXPECT_EQ(out.status, 2) << args;
    const auto err = last_stderr();
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
  }
}

// A calibration table that does not cover the paper plan's 50 m legs: every command that would
// fly it says so in one line naming the table and its range (checked before any mission).
TEST(Cli, ACalibrationTableTooSmallForThePlanIsOneLine) {
  const std::string table = "/tmp/staygo_cli_test_small." + std::to_string(getpid()) + ".csv";
  {
    std::ofstream out(table);
    out << "kind,leg_m,proc_s,time_s\ntakeoff,10,,10\nland,10,,20\nleg,10,,5\nleg,20,,8\n"
           "penalty,10,0,1\npenalty,20,20,30\n";
  }
  const std::string expected =
      "staygo: calibration table " + table + ": leg_m = 50 is outside the table's range [10, 20]\n";
  for (const std::string command : {"simulate", "run --traces 0-0", "validate v1",
                                    "reproduce --quiet --no-figures --out /tmp"}) {
    const auto out = run(command + " --calibration " + table);
    EXPECT_EQ(out.status, 2) << command;
    EXPECT_EQ(last_stderr(), expected) << command;
  }
  // timings answers what the table covers and prints null for the rest.
  const auto timings = run("timings --json --calibration " + table);
  ASSERT_EQ(timings.status, 0) << last_stderr();
  const auto j = nlohmann::json::parse(timings.out);
  EXPECT_EQ(j["takeoff_s"], 10);
  EXPECT_TRUE(j["leg_s"]["50"].is_null()) << j.dump();
  std::remove(table.c_str());
}

// Found by tests/cli/adversarial_heldout.py: each was accepted, or refused without naming what.
TEST(Cli, HeldOutSweepFindsAreRefusedNamingTheOptionOrCommand) {
  const std::pair<const char*, const char*> cases[] = {
      {"simulat", "unknown command 'simulat' (did you mean 'simulate'?)"},
      {"simulate --policy go --start ''", "--start: an empty value"},
      {"simulate --policy go --params ''", "--params: an empty value"},
      {"simulate --policy go --timeline ''", "--timeline: an empty value"},
      {"simulate --policy go --proc-time nan", "--proc-time"},
      {"simulate --policy go --sense-time 1e308", "--sense-time"},
      {"simulate --policy go --action-time inf", "--action-time"},
      {"run --policy learned --traces 0-0 --days 0-1 --op-time nan", "--op-time"},
      // Each value by [mission] proc_time_s's declaration: simulate's --proc-time's words.
      {"validate v1 --proc-time 8,nan",
       "--proc-time: 'nan' is not a finite number (expected [0, 86400] s)"},
      {"simulate --policy go --proc-time nan",
       "--proc-time: 'nan' is not a finite number (expected [0, 86400] s)"},
      {"validate v2 --proc-time 86401", "--proc-time: 86401 is outside [0, 86400] s"},
  };
  for (const auto& [args, names] : cases) {
    const auto out = run(args);
    EXPECT_EQ(out.status, 2) << args;
    const auto err = last_stderr();
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
    EXPECT_NE(err.find(names), std::string::npos) << args << ": " << err;
  }
}

}  // namespace
