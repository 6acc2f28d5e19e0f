// staygo advise / record / history / export, run as a user would: bad input is one line naming
// the file (and line), exit status 2, and the store byte-for-byte as it was (full dump).
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../storage/store_fixtures.hpp"
#include "advisor/advisor.hpp"
#include "core/text.hpp"
#include "flight/flight_model.hpp"
#include "learning/experience_csv.hpp"
#include "mission/plan.hpp"
#include "policies/static_policies.hpp"
#include "sim/mission_log.hpp"
#include "sim/mission_setup.hpp"
#include "sim/simulator.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::advisor {
namespace {

using storage::testing::fixtures::file_bytes;
using storage::testing::fixtures::Run;
using storage::testing::fixtures::staygo;
using storage::testing::fixtures::TempDir;

// Mission logs of the paper plan, flown by Random (so there are goes and waits) on trace 1.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto model = flight::make_kinematic_model(flight::FlightParams{}, flight::Profile::guided);
    const auto plan = mission::paper_plan();
    const sim::MissionSetup setup(plan, *model, mission::TaskTimes{});
    auto world = world::builtin_world("stable");
    ASSERT_TRUE(world);
    const auto trace = world::generate_trace(*world, 1);
    policies::RandomPolicy random;
    sim::MissionResult result;
    for (int day = 0; day < 4; ++day) {
      sim::fly_mission(setup, random, sim::TraceDay(trace, day),
                       sim::MissionRequest{8 * 3600.0, day, 1, false}, result);
      sim::MissionLog log{plan.name,          plan.fingerprint(), day, result.start_clock_s,
                          result.end_clock_s, result.visits};
      std::ofstream out(log_path(day));
      sim::write_mission_log(out, log);
    }
  }
  std::string log_path(int day) const { return dir.file(fmt::format("day{}.csv", day)); }
  std::string db() const { return dir.file("store.db"); }
  std::string dump() const {
    auto store = storage::Store::open(db());
    return store ? *store->dump() : store.error().message;
  }
  // Writes `lines` of the day-0 log, each passed through `edit`, and returns the path.
  template <typename Edit>
  std::string edited_log(const std::string& name, Edit edit) const {
    std::ifstream in(log_path(0));
    std::ofstream out(dir.file(name));
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (edit(number, line)) out << line << "\n";
    }
    return dir.file(name);
  }

  TempDir dir;
};

TEST_F(CliTest, AdviseWithoutExperienceWaitsEverywhereAndCreatesNothing) {
  auto r = staygo(dir, fmt::format("advise --db '{}' --start 08:00 --json", db()));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["missions"], 0);
  EXPECT_EQ(j["settings"]["regressor"], "tree");
  EXPECT_EQ(j["settings"]["memory"], 12);
  EXPECT_EQ(j["settings"]["reset"], "reset1");
  ASSERT_EQ(j["estimates"].size(), 50u);  // 08:00 + 30 min: hour 8 only
  for (const auto& e : j["estimates"]) EXPECT_EQ(e["decision"], "wait");
  EXPECT_FALSE(std::filesystem::exists(db()));
  r = staygo(dir, fmt::format("advise --db '{}' --start 08:00", db()));
  EXPECT_NE(r.out.find("will wait at every POI"), std::string::npos) << r.out;
}

TEST_F(CliTest, RecordHistoryExportAndAdviseAgreeWithTheApi) {
  for (int day = 0; day < 4; ++day) {
    auto r = staygo(dir, fmt::format("record --db '{}' --log '{}'", db(), log_path(day)));
    ASSERT_EQ(r.status, 0) << r.err;
  }
  auto r = staygo(dir, fmt::format("history --db '{}' --json", db()));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto history = nlohmann::json::parse(r.out);
  ASSERT_EQ(history.size(), 4u);
  for (int day = 0; day < 4; ++day) {
    const auto& m = history[static_cast<std::size_t>(day)];
    EXPECT_EQ(m["day"], day);
    EXPECT_EQ(m["visits"], 50);
    EXPECT_EQ(m["start"], "08:00:00.000");
    EXPECT_TRUE(m.contains("id") && m.contains("daily_penalty_s") && m.contains("reset"));
    // The daily penalty recomputed from the log's own rows.
    std::ifstream in(log_path(day));
    auto log = sim::parse_mission_log(in, log_path(day), 50);
    ASSERT_TRUE(log);
    double want_s = 0;
    for (const auto& v : log->visits) {
      if (v.decision == policies::Decision::go && v.event) want_s += v.penalty_s;
      if (v.decision == policies::Decision::wait && !v.event) want_s += v.gain_s;
    }
    EXPECT_NEAR(m["daily_penalty_s"].get<double>(), want_s, 1e-9);
  }

  const auto csv = dir.file("exp.csv");
  r = staygo(dir, fmt::format("export --db '{}' --out '{}'", db(), csv));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(csv);
  auto entries = learning::parse_experience_csv(in, csv);
  ASSERT_TRUE(entries) << entries.error().message;
  EXPECT_EQ(file_bytes(csv).substr(0, 15), "poi,hour,event\n");
  auto advisor = Advisor::open(db());
  ASSERT_TRUE(advisor);
  const auto memory = advisor->experience();
  ASSERT_EQ(entries->size(), memory.size());
  EXPECT_EQ(entries->size(), 200u);  // 4 missions x 50 POIs, H = 12 not reached
  for (std::size_t i = 0; i < memory.size(); ++i) {
    EXPECT_EQ((*entries)[i].poi, memory[i].poi);
    EXPECT_EQ((*entries)[i].hour, memory[i].hour);
    EXPECT_EQ((*entries)[i].event, memory[i].event);
  }

  r = staygo(dir, fmt::format("advise --db '{}' --start 08:00 --json", db()));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto advice = nlohmann::json::parse(r.out);
  EXPECT_EQ(advice["missions"], 4);
  auto model = flight::make_kinematic_model(flight::FlightParams{}, flight::Profile::guided);
  const sim::MissionSetup setup(mission::paper_plan(), *model, mission::TaskTimes{});
  auto estimates = advisor->begin_mission(setup, 8 * 3600.0);
  ASSERT_TRUE(estimates);
  ASSERT_EQ(advice["estimates"].size(), estimates->estimates.size());
  int goes = 0;
  for (std::size_t i = 0; i < estimates->estimates.size(); ++i) {
    const auto& e = estimates->estimates[i];
    const auto& j = advice["estimates"][i];
    EXPECT_EQ(j["poi"], e.poi);
    EXPECT_EQ(j["hour"], e.hour);
    EXPECT_DOUBLE_EQ(j["p"].get<double>(), e.p);
    EXPECT_EQ(j["decision"], std::string(policies::to_string(e.decision)));
    goes += e.decision == policies::Decision::go ? 1 : 0;
  }
  EXPECT_GT(goes, 0);
}

TEST_F(CliTest, BadInputIsOneLineExitTwoAndTheStoreUnchanged) {
  ASSERT_EQ(staygo(dir, fmt::format("record --db '{}' --log '{}'", db(), log_path(0))).status, 0);
  ASSERT_EQ(staygo(dir, fmt::format("record --db '{}' --log '{}'", db(), log_path(1))).status, 0);
  const auto before = dump();

  const auto truncated = edited_log("truncated.csv", [](int n, std::string&) { return n <= 30; });
  const auto backwards = edited_log("backwards.csv", [](int n, std::string& line) {
    if (n == 10) {  // clock_s of POI 9 before POI 8's
      auto f = split_csv(line);
      std::string out;
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (i) out += ",";
        out += i == 6 ? std::string("100") : std::string(f[i]);
      }
      line = out;
    }
    return true;
  });
  const auto extra_poi = edited_log("extra.csv", [](int n, std::string& line) {
    if (n == 51) line += "\n" + line;  // POI 50 twice: a 51st visit
    return true;
  });
  const auto other_plan = edited_log("other.csv", [](int n, std::string& line) {
    if (n > 1) line.replace(line.find(',') + 1, 16, "0123456789abcdef");
    return true;
  });
  const auto day2_as_day0 = log_path(0);  // already recorded
  struct Case {
    std::string args;
    std::string expect;  // in the message
  };
  const std::vector<Case> cases{
      {fmt::format("record --db '{}' --log '{}'", db(), day2_as_day0), "already recorded"},
      {fmt::format("record --db '{}' --log '{}'", db(), truncated), "truncated.csv:"},
      {fmt::format("record --db '{}' --log '{}'", db(), backwards), "backwards.csv:10"},
      {fmt::format("record --db '{}' --log '{}'", db(), extra_poi), "extra.csv:52"},
      {fmt::format("record --db '{}' --log '{}'", db(), other_plan), "other.csv:"},
      {fmt::format("record --db '{}' --log '{}'", db(), dir.file("missing.csv")), "missing.csv"},
      {fmt::format("record --db '{}' --log '{}' --plan '{}'", db(), log_path(2),
                   dir.file("noplan.csv")),
       "noplan.csv"},
      {fmt::format("advise --db '{}' --start 25:00", db()), "--start"},
      {fmt::format("history --db '{}'", dir.file("none.db")), "no such store"},
      {fmt::format("export --db '{}'", db()), "--out"},
  };
  for (const auto& c : cases) {
    const auto r = staygo(dir, c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(dump(), before) << c.args;
  }
  // A log out of order (day 3 then day 2) is refused too, after day 3 went in.
  ASSERT_EQ(staygo(dir, fmt::format("record --db '{}' --log '{}'", db(), log_path(3))).status, 0);
  const auto after3 = dump();
  const auto r = staygo(dir, fmt::format("record --db '{}' --log '{}'", db(), log_path(2)));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not after the last recorded mission"), std::string::npos) << r.err;
  EXPECT_EQ(dump(), after3);
}

// The adaptive policy's options come from its declarations in every command that flies or
// advises it: a value changes what it decides, a bad one is one line naming the option (exit 2),
// and a store keeps the values it was created with.
TEST_F(CliTest, AdaptiveOptionsReachThePolicyAndTheStore) {
  const std::string campaign =
      "run --policy adaptive --world changing --scenario out --traces 2-2 --days 18-24 --csv -";
  const auto defaults = staygo(dir, campaign);
  ASSERT_EQ(defaults.status, 0) << defaults.err;
  const auto other = staygo(dir, campaign + " --cell-switch 0.2 --change-hazard-visit 0.02");
  ASSERT_EQ(other.status, 0) << other.err;
  EXPECT_NE(defaults.out, other.out) << "the options did not reach the policy";
  const auto again = staygo(dir, campaign + " --cell-switch 0.015");  // the default, given
  EXPECT_EQ(again.out, defaults.out);

  const std::vector<std::string> commands{
      "run --policy adaptive --traces 0-0 --days 0-1 --csv -",
      "simulate --policy adaptive",
      fmt::format("advise --db '{}' --start 08:00", dir.file("none.db")),
      "fly --policy adaptive --connect tcp:127.0.0.1:9 --events trace:0:0",
  };
  for (const auto& command : commands) {
    for (const auto& [option, value] :
         std::vector<std::pair<std::string, std::string>>{{"--cell-switch", "0.5"},
                                                          {"--neighbour-switch", "0"},
                                                          {"--declare-threshold", "nan"},
                                                          {"--level-discount", "x"},
                                                          {"--low-prior-mean", "0.9"}}) {
      const auto r = staygo(dir, command + " " + option + " " + value);
      EXPECT_EQ(r.status, 2) << command << " " << option << " " << value << "\n" << r.err;
      EXPECT_NE(r.err.find(option), std::string::npos) << command << "\n" << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("none.db")));

  // A store created with --cell-switch keeps it; a later command that asks for another value is
  // refused naming both, one that leaves it out flies with the store's.
  const auto store = dir.file("adaptive.db");
  const std::string days =
      "run --policy adaptive --world changing --scenario out --traces 2-2 --csv - --db '" + store +
      "'";
  ASSERT_EQ(staygo(dir, days + " --days 0-20 --cell-switch 0.2 --change-hazard-visit 0.02").status,
            0);
  auto advice = staygo(dir, fmt::format("advise --db '{}' --start 08:00 --json", store));
  ASSERT_EQ(advice.status, 0) << advice.err;
  const auto j = nlohmann::json::parse(advice.out);
  EXPECT_EQ(j["settings"]["policy"], "adaptive");
  EXPECT_EQ(j["settings"]["cell_switch"], 0.2);
  EXPECT_EQ(j["settings"]["change_hazard_visit"], 0.02);
  advice = staygo(dir, fmt::format("advise --db '{}' --start 08:00", store));
  EXPECT_NE(advice.out.find("adaptive (cell_switch 0.2, change_hazard_visit 0.02)"),
            std::string::npos)
      << advice.out;
  const auto refused = staygo(dir, days + " --days 21-24 --cell-switch 0.01");
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("--cell-switch 0.01"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("cell_switch 0.2"), std::string::npos) << refused.err;
  const auto rest = staygo(dir, days + " --days 21-24");
  ASSERT_EQ(rest.status, 0) << rest.err;
  // The store's days 21-24 are those of the campaign flown at once with those settings.
  const auto whole = staygo(dir,
                            "run --policy adaptive --world changing --scenario out --traces 2-2 "
                            "--days 0-24 --csv - --cell-switch 0.2 --change-hazard-visit 0.02");
  ASSERT_EQ(whole.status, 0);
  std::istringstream lines(rest.out);
  std::string line;
  std::getline(lines, line);  // the header
  while (std::getline(lines, line))
    EXPECT_NE(whole.out.find(line), std::string::npos) << line << "\nnot in\n" << whole.out;
}

}  // namespace
}  // namespace staygo::advisor
