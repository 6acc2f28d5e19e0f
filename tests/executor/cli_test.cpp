// staygo fly / calibrate: against the built-in emulator in simulated time (--connect emulator)
// the flown timeline equals `staygo simulate`'s for the same plan, policy and trace day, and a
// learned mission lands in the store; against `staygo vehicle` run as a subprocess (real time
// over TCP) the same mission flies with the same decisions; bad input exits 2.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../core/read_only_folder.hpp"
#include "fake_vehicle.hpp"
#include "flight/ardupilot_params.hpp"
#include "flight/flight_model.hpp"
#include "flight/params.hpp"
#include "storage/store.hpp"

namespace {

namespace fs = std::filesystem;

// `staygo vehicle` on an ephemeral port; stopped (by its pid) when the test ends.
class VehicleProcess {
 public:
  explicit VehicleProcess(double speedup) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      const std::string s = std::to_string(speedup);
      execl(STAYGO_BINARY, STAYGO_BINARY, "vehicle", "--listen", "tcp:127.0.0.1:0", "--speedup",
            s.c_str(), "--duration", "120", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    FILE* out = fdopen(fds[0], "r");
    char line[256] = {};
    if (!std::fgets(line, sizeof line, out)) throw std::runtime_error("vehicle did not start");
    std::fclose(out);
    const std::string text = line;
    const auto at = text.find("tcp:127.0.0.1:");
    const auto end = text.find(' ', at);
    url_ = text.substr(at, end - at);
  }
  ~VehicleProcess() {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  const std::string& url() const { return url_; }

 private:
  pid_t pid_ = -1;
  std::string url_;
};

struct Run {
  int status = -1;
  std::string out;
};

Run run(const std::string& args) {
  const fs::path out = fs::temp_directory_path() / ("staygo_fly_out_" + std::to_string(getpid()));
  const std::string cmd = std::string(STAYGO_BINARY) + " " + args + " > " + out.string();
  const int rc = std::system(cmd.c_str());
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(out);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

class FlyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("staygo_fly_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    plan_ = (dir_ / "plan.csv").string();
    std::ofstream(plan_) << "x_m,y_m\n0,0\n50,0\n100,0\n100,50\n50,50\n";
    world_ = (dir_ / "world.toml").string();
    std::ofstream(world_) << "name = \"small\"\ndays = 10\ndefault_probability = 0.5\n"
                             "[regions]\nall = { pois = \"1-4\" }\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string plan_;
  std::string world_;
};

// Same events in order; intervals within 0.1 s; mission time within 0.5 %.
void expect_same(const nlohmann::json& sim, const nlohmann::json& fly) {
  const auto& a = sim["events"];
  const auto& b = fly["events"];
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]["kind"], b[i]["kind"]) << i;
    EXPECT_EQ(a[i]["poi"], b[i]["poi"]) << i;
    EXPECT_EQ(a[i]["detail"], b[i]["detail"]) << i;
    if (i > 0) {
      const double da = a[i]["t_s"].get<double>() - a[i - 1]["t_s"].get<double>();
      const double db = b[i]["t_s"].get<double>() - b[i - 1]["t_s"].get<double>();
      EXPECT_NEAR(da, db, 0.1) << "before event " << i << " " << a[i]["kind"];
    }
  }
  const double ta = sim["mission_time_s"].get<double>();
  const double tb = fly["mission_time_s"].get<double>();
  EXPECT_NEAR(ta, tb, 0.005 * ta);
  EXPECT_EQ(sim["decisions"].size(), fly["decisions"].size());
  for (std::size_t i = 0; i < sim["decisions"].size(); ++i) {
    EXPECT_EQ(sim["decisions"][i]["decision"], fly["decisions"][i]["decision"]);
    EXPECT_EQ(sim["decisions"][i]["event"], fly["decisions"][i]["event"]);
  }
}

TEST_F(FlyCli, GoPolicyOnATraceDayMatchesSimulate) {
  const std::string common =
      " --plan " + plan_ + " --world " + world_ + " --policy go --start 12:30 --json";
  auto sim = run("simulate --trace 3 --day 5" + common);
  ASSERT_EQ(sim.status, 0);
  auto fly = run("fly --connect emulator --events trace:3:5" + common + " --timeline " +
                 (dir_ / "t.csv").string());
  ASSERT_EQ(fly.status, 0) << fly.out;
  expect_same(nlohmann::json::parse(sim.out), nlohmann::json::parse(fly.out));
  EXPECT_TRUE(fs::exists(dir_ / "t.csv"));
}

// The same mission over TCP against `staygo vehicle` in real time (speeded up): the same
// decisions and events and the same sequence of timeline events (their times depend on how
// promptly this loaded machine schedules both processes, so they are not compared).
TEST_F(FlyCli, GoPolicyOverTcpAgainstTheVehicleCommand) {
  VehicleProcess vehicle(20);
  const std::string common =
      " --plan " + plan_ + " --world " + world_ + " --policy go --start 12:30 --json";
  auto sim = run("simulate --trace 3 --day 5" + common);
  ASSERT_EQ(sim.status, 0);
  auto fly = run("fly --connect " + vehicle.url() + " --events trace:3:5" + common);
  ASSERT_EQ(fly.status, 0) << fly.out;
  const auto a = nlohmann::json::parse(sim.out), b = nlohmann::json::parse(fly.out);
  ASSERT_EQ(a["decisions"].size(), b["decisions"].size());
  for (std::size_t i = 0; i < a["decisions"].size(); ++i) {
    EXPECT_EQ(a["decisions"][i]["decision"], b["decisions"][i]["decision"]);
    EXPECT_EQ(a["decisions"][i]["event"], b["decisions"][i]["event"]);
  }
  EXPECT_EQ(b["events"].back()["kind"], "landed");
}

TEST_F(FlyCli, LearnedWithAStoreMatchesSimulateAndIsRecorded) {
  const std::string db = (dir_ / "exp.db").string();
  // Days 0..3 from the simulator into the store, then day 4 flown.
  auto warm = run("run --policy learned --db " + db + " --plan " + plan_ + " --world " + world_ +
                  " --start 12:30 --traces 2-2 --days 0-3 --csv -");
  ASSERT_EQ(warm.status, 0);
  const std::string common =
      " --plan " + plan_ + " --world " + world_ + " --policy learned --start 12:30 --json";
  auto sim = run("simulate --trace 2 --day 4" + common);
  ASSERT_EQ(sim.status, 0);
  auto fly = run("fly --connect emulator --db " + db + " --events trace:2:4" + common + " --log " +
                 (dir_ / "log.csv").string());
  ASSERT_EQ(fly.status, 0) << fly.out;
  expect_same(nlohmann::json::parse(sim.out), nlohmann::json::parse(fly.out));
  auto store = staygo::storage::Store::open(db);
  ASSERT_TRUE(store.has_value());
  auto missions = store->missions();
  ASSERT_TRUE(missions.has_value());
  ASSERT_EQ(missions->size(), 5u);
  EXPECT_EQ(missions->back().day, 4);
}

// The adaptive policy learns in flight: fly hands each result to the store's advisor as it
// arrives, so its decisions equal the simulator's, which observes every result too.
TEST_F(FlyCli, AdaptiveWithAStoreMatchesSimulateAndIsRecorded) {
  const std::string db = (dir_ / "adaptive.db").string();
  auto warm = run("run --policy adaptive --db " + db + " --plan " + plan_ + " --world " + world_ +
                  " --start 12:30 --traces 2-2 --days 0-5 --csv -");
  ASSERT_EQ(warm.status, 0);
  const std::string common =
      " --plan " + plan_ + " --world " + world_ + " --policy adaptive --start 12:30 --json";
  auto sim = run("simulate --trace 2 --day 6" + common);
  ASSERT_EQ(sim.status, 0);
  auto fly = run("fly --connect emulator --db " + db + " --events trace:2:6" + common);
  ASSERT_EQ(fly.status, 0) << fly.out;
  expect_same(nlohmann::json::parse(sim.out), nlohmann::json::parse(fly.out));
  auto store = staygo::storage::Store::open(db);
  ASSERT_TRUE(store.has_value());
  EXPECT_EQ(store->settings().policy, staygo::policies::PolicyKind::adaptive);
  auto missions = store->missions();
  ASSERT_TRUE(missions.has_value());
  ASSERT_EQ(missions->size(), 7u);
  // The store keeps its policy: another one is refused with exit status 2.
  EXPECT_EQ(run("fly --connect emulator --db " + db + " --events trace:2:7 --plan " + plan_ +
                " --world " + world_ + " --policy learned --start 12:30 2>/dev/null")
                .status,
            2);
}

TEST_F(FlyCli, ProcessCommandExitStatusIsTheEvent) {
  VehicleProcess vehicle(20);
  // Event at POI 2 only; wait policy.
  auto r = run("fly --connect " + vehicle.url() + " --plan " + plan_ + " --world " + world_ +
               " --policy wait --proc-time 2 --json"
               " --process '[ \"$STAYGO_POI\" = 2 ] && exit 1; exit 0'");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["decisions"].size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(j["decisions"][i]["event"], i == 1 ? 1 : 0);
}

// fly --mode auto: the plan uploaded and flown in AUTO on the emulator, deciding with the store's
// learned policy, against simulate --profile auto with the same experience.
// Issue 15: `fly --mode auto` against the emulator equals `simulate --profile auto` within
// 0.5 %, for wait, go and learned (a store of the days before), on the paper mission (50 POIs)
// and two traces and days; the same decisions and events at every POI. The two share the
// flight model (flight::AutoNavigator) and nothing else: the emulator is flown over MAVLink.
TEST_F(FlyCli, AutoModeMatchesSimulateProfileAutoForWaitGoAndLearned) {
  for (const auto& [trace, day] : {std::pair{0, 5}, std::pair{3, 20}}) {
    const std::string db = (dir_ / fmt::format("auto{}.db", trace)).string();
    auto warm =
        run(fmt::format("run --policy learned --profile auto --db {} --traces {}-{} "
                        "--days 0-{} --csv -",
                        db, trace, trace, day - 1));
    ASSERT_EQ(warm.status, 0);
    for (const std::string policy : {"wait", "go", "learned"}) {
      const std::string what = fmt::format("{} trace {} day {}", policy, trace, day);
      auto sim = run(fmt::format("simulate --profile auto --policy {} --trace {} --day {} --json",
                                 policy, trace, day));
      ASSERT_EQ(sim.status, 0) << what;
      const std::string with =
          policy == "learned" ? "--db " + db : std::string("--policy ") + policy;
      auto fly =
          run(fmt::format("fly --connect emulator --mode auto --plan paper {} --events "
                          "trace:{}:{} --json",
                          with, trace, day));
      ASSERT_EQ(fly.status, 0) << what << fly.out;
      const auto a = nlohmann::json::parse(sim.out), b = nlohmann::json::parse(fly.out);
      ASSERT_EQ(a["decisions"].size(), 50u) << what;
      ASSERT_EQ(a["decisions"].size(), b["decisions"].size()) << what;
      for (std::size_t i = 0; i < a["decisions"].size(); ++i) {
        EXPECT_EQ(a["decisions"][i]["decision"], b["decisions"][i]["decision"]) << what << i;
        EXPECT_EQ(a["decisions"][i]["event"], b["decisions"][i]["event"]) << what << i;
      }
      const double ta = a["mission_time_s"].get<double>(), tb = b["mission_time_s"].get<double>();
      EXPECT_NEAR(tb, ta, 0.005 * ta) << what;
      if (policy == "go") {  // the case the start delay used to break: wrong goes do happen
        EXPECT_TRUE(std::any_of(a["events"].begin(), a["events"].end(), [](const auto& e) {
          return e["kind"] == "back";
        })) << what;
      }
    }
  }
}

TEST_F(FlyCli, AutoModeBadOptionsAreOneLineExitTwo) {
  const std::string err = (dir_ / "err.txt").string();
  const auto stderr_of = [&] {
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  for (const std::string& bad : {std::string("--mode bogus --plan ") + plan_,
                                 "--mode auto --profile guided --plan " + plan_}) {
    auto r = run("fly --connect emulator --events trace:0:0 " + bad + " 2>" + err);
    EXPECT_EQ(r.status, 2) << bad;
    const std::string e = stderr_of();
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
    EXPECT_EQ(e.find("staygo: --mode "), 0u) << e;
  }
  // Without --plan, the vehicle's mission: the built-in emulator holds none.
  auto none = run("fly --connect emulator --mode auto --events trace:0:0 --world stable 2>" + err);
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(stderr_of().find("the vehicle holds no mission"), std::string::npos) << stderr_of();
}

TEST_F(FlyCli, BadInputExitsTwo) {
  EXPECT_EQ(run("fly --connect tcp:127.0.0.1:1 --plan " + plan_ + " --events nonsense 2>/dev/null")
                .status,
            2);
  EXPECT_EQ(run("fly --connect bogus:x --plan " + plan_ + " --events trace:0:0 2>/dev/null").status,
            2);
  EXPECT_EQ(run("calibrate --connect tcp:127.0.0.1:1 --legs 25,x 2>/dev/null").status, 2);
}

// A refused takeoff ends the mission on the ground: the store keeps its missions, and gains an
// abandoned one (vehicle_refused, the message, no results) that `history` lists and the next
// decisions never see (`advise` gives the same as before).
TEST_F(FlyCli, DeniedTakeoffIsRecordedAsAnAbandonedMission) {
  const std::string db = (dir_ / "exp.db").string();
  auto warm = run("run --policy learned --db " + db + " --plan " + plan_ + " --world " + world_ +
                  " --start 12:30 --traces 1-1 --days 0-1 --csv -");
  ASSERT_EQ(warm.status, 0);
  const std::string advise = "advise --db " + db + " --plan " + plan_ + " --start 12:30 --json";
  auto advice_before = run(advise);
  ASSERT_EQ(advice_before.status, 0);
  // A vehicle that refuses NAV_TAKEOFF (the in-process emulator with a denial).
  staygo::testing::FakeVehicle vehicle(
      20, [](uint16_t c, float) { return c == staygo::mavlink::cmd::nav_takeoff; });
  auto fly =
      run("fly --connect " + vehicle.url() + " --db " + db + " --plan " + plan_ + " --world " +
          world_ + " --events trace:1:2 --start 12:30 2>" + (dir_ / "err.txt").string());
  std::ifstream err(dir_ / "err.txt");
  std::stringstream e;
  e << err.rdbuf();
  EXPECT_EQ(fly.status, 1) << e.str();
  EXPECT_NE(e.str().find("mission aborted"), std::string::npos) << e.str();
  EXPECT_NE(e.str().find("staygo fly: vehicle_refused: recorded in the store " + db +
                         " as abandoned mission 1 (day 2, 0 of its results; not learned from)"),
            std::string::npos)
      << e.str();
  {
    auto store = staygo::storage::Store::open(db);
    ASSERT_TRUE(store.has_value());
    EXPECT_EQ(store->missions()->size(), 2u);
    auto abandoned = store->abandoned_missions();
    ASSERT_TRUE(abandoned.has_value());
    ASSERT_EQ(abandoned->size(), 1u);
    EXPECT_EQ(abandoned->front().code, staygo::ErrorCode::vehicle_refused);
    EXPECT_NE(abandoned->front().reason.find("MAV_CMD_NAV_TAKEOFF refused (DENIED) twice"),
              std::string::npos)
        << abandoned->front().reason;
    EXPECT_EQ(abandoned->front().day, 2);
    EXPECT_TRUE(abandoned->front().visits.empty());
  }
  auto history = run("history --json --db " + db);
  ASSERT_EQ(history.status, 0);
  const auto rows = nlohmann::json::parse(history.out);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2]["status"], "abandoned");
  EXPECT_EQ(rows[2]["code"], "vehicle_refused");
  EXPECT_EQ(rows[2]["start"], "12:30:00.000");
  auto advice_after = run(advise);
  ASSERT_EQ(advice_after.status, 0);
  EXPECT_EQ(advice_after.out, advice_before.out);
}

// Outputs that cannot be written: a read-only folder is refused before the flight (the probe),
// a full disk after it; both exit 1 naming the file (tests/core/write_failures_test.cpp has the
// other commands).
TEST_F(FlyCli, OutputsThatCannotBeWrittenFailNamingTheFile) {
  staygo::testing::ReadOnlyFolder folder(dir_ / "ro");
  ASSERT_TRUE(folder.ok()) << "cannot make a read-only folder on this machine";
  const std::string err = (dir_ / "err.txt").string();
  auto stderr_text = [&] {
    std::ifstream in(err);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string flight = " --plan " + plan_ + " --world " + world_ + " --events trace:1:2";
  for (const std::string option : {"--timeline", "--log"}) {
    const std::string out = (folder.path() / "out.csv").string();
    // No vehicle listens on port 1: the refusal comes before any connection.
    auto r = run("fly --connect tcp:127.0.0.1:1" + flight + " " + option + " " + out + " 2>" + err);
    EXPECT_EQ(r.status, 1) << option << ": " << stderr_text();
    EXPECT_NE(stderr_text().find(out), std::string::npos) << stderr_text();
    r = run("fly --connect emulator" + flight + " " + option + " /dev/full 2>" + err);
    EXPECT_EQ(r.status, 1) << option << ": " << stderr_text();
    EXPECT_NE(stderr_text().find("/dev/full"), std::string::npos) << stderr_text();
  }
  const std::string table = (folder.path() / "calibration.csv").string();
  auto r = run("calibrate --connect tcp:127.0.0.1:1 --out " + table + " 2>" + err);
  EXPECT_EQ(r.status, 1) << stderr_text();
  EXPECT_NE(stderr_text().find(table), std::string::npos) << stderr_text();
  r = run("calibrate --connect emulator --legs 25 --proc-times 2 --out /dev/full 2>" + err);
  EXPECT_EQ(r.status, 1) << stderr_text();
  EXPECT_NE(stderr_text().find("/dev/full"), std::string::npos) << stderr_text();
}

// calibrate's CSV: the header checked, then each row split into kind, leg_m, proc_s, time_s
// (with the row's text for messages).
std::vector<std::pair<std::vector<std::string>, std::string>> calibration_rows(
    const std::string& csv) {
  std::vector<std::pair<std::vector<std::string>, std::string>> out;
  std::istringstream rows(csv);
  std::string line;
  std::getline(rows, line);
  EXPECT_EQ(line, "kind,leg_m,proc_s,time_s");
  while (std::getline(rows, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    EXPECT_EQ(f.size(), 4u) << line;
    if (f.size() != 4) f.resize(4, "0");
    out.emplace_back(std::move(f), line);
  }
  return out;
}

// calibrate against the built-in emulator: the table gives back the flight model's GUIDED
// times (the emulator flies that model), within 2 %.
TEST_F(FlyCli, CalibrateAgainstTheEmulatorGivesBackTheModel) {
  auto cal = run("calibrate --connect emulator --legs 50,200 --proc-times 6 --out - 2>/dev/null");
  ASSERT_EQ(cal.status, 0) << cal.out;
  auto timings = run("timings --json");
  ASSERT_EQ(timings.status, 0);
  const auto model = nlohmann::json::parse(timings.out);
  std::vector<std::string> kinds;
  for (const auto& [f, line] : calibration_rows(cal.out)) {
    const double time_s = std::stod(f[3]);
    double expected = 0;
    if (f[0] == "takeoff") expected = model["takeoff_s"].get<double>();
    if (f[0] == "land") expected = model["land_s"].get<double>();
    if (f[0] == "leg") expected = model["leg_s"][f[1]].get<double>();
    if (f[0] == "penalty") expected = model["penalty_s"][f[2]].get<double>();
    EXPECT_NEAR(time_s, expected, 0.02 * expected) << line;
    kinds.push_back(f[0]);
  }
  EXPECT_EQ(kinds, (std::vector<std::string>{"takeoff", "leg", "leg", "penalty", "land"}));
}

// calibrate --mode auto against the built-in emulator (which flies flight::AutoNavigator): the
// AUTO table of the SITL README's rows (legs 25/50/100 m, penalties procT 4/8/12 s) equals
// `timings --profile auto` (legs leg_s, penalties mission_penalty_s: procT from the AUTO
// command) to 0.05 s, measured over MAVLink (mission upload, mode AUTO, DO_SET_MISSION_CURRENT).
TEST_F(FlyCli, CalibrateAutoAgainstTheEmulatorGivesBackTimingsProfileAuto) {
  auto cal = run("calibrate --connect emulator --mode auto --out - 2>/dev/null");
  ASSERT_EQ(cal.status, 0) << cal.out;
  auto timings = run("timings --profile auto --json");
  ASSERT_EQ(timings.status, 0);
  const auto model = nlohmann::json::parse(timings.out);
  std::vector<std::string> kinds;
  for (const auto& [f, line] : calibration_rows(cal.out)) {
    const double time_s = std::stod(f[3]);
    if (f[0] == "leg") {
      EXPECT_NEAR(time_s, model["leg_s"][f[1]].get<double>(), 0.05) << line;
    } else if (f[0] == "penalty") {
      EXPECT_NEAR(time_s, model["mission_penalty_s"][f[2]].get<double>(), 0.05) << line;
    }
    kinds.push_back(f[0] == "leg" || f[0] == "penalty" ? f[0] + f[1] + "/" + f[2] : f[0]);
  }
  EXPECT_EQ(kinds,
            (std::vector<std::string>{"takeoff", "leg25/", "leg50/", "leg100/", "penalty50/4",
                                      "penalty50/8", "penalty50/12", "land"}));
}

// ---- the vehicle's own parameters (issue 15.4) ----

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> decisions_of(const nlohmann::json& j) {
  std::vector<std::string> out;
  for (const auto& d : j["decisions"]) out.push_back(d["decision"].get<std::string>());
  return out;
}

// A vehicle at ArduCopter's defaults (WPNAV_SPEED 1000 cm/s, served over TCP) and `fly` given
// no --params: it reads the vehicle's parameters and decides with the 10 m/s model, i.e. as an
// independent `simulate --params` of a file saying WPNAV_SPEED 1000, and not as the paper's
// 4 m/s (whose decisions differ here: the oracle weighs the legs' times). The timeline's times
// are compared in simulated time (--connect emulator, given the same file).
TEST_F(FlyCli, TheVehiclesOwnParametersMakeTheModel) {
  const std::string copter = (dir_ / "copter.parm").string();
  std::ofstream(copter) << "WPNAV_SPEED,1000\n";
  // p = 0.3 and procT 4 s: the oracle goes everywhere with 4 m/s legs, waits with 10 m/s.
  const std::string world = (dir_ / "world03.toml").string();
  std::ofstream(world) << "name = \"small\"\ndays = 10\ndefault_probability = 0.3\n"
                          "[regions]\nall = { pois = \"1-4\" }\n";
  const std::string common = " --plan " + plan_ + " --world " + world +
                             " --policy oracle --proc-time 4 --start 12:30 --json";
  auto sim10 = run("simulate --trace 3 --day 5 --params " + copter + common);
  auto sim4 = run("simulate --trace 3 --day 5" + common);
  ASSERT_EQ(sim10.status, 0);
  ASSERT_EQ(sim4.status, 0);
  const auto s10 = nlohmann::json::parse(sim10.out), s4 = nlohmann::json::parse(sim4.out);
  ASSERT_NE(decisions_of(s10), decisions_of(s4)) << "the models must decide differently here";

  staygo::vehicle::VehicleConfig config;
  config.params = staygo::flight::arducopter_defaults();
  staygo::testing::FakeVehicle vehicle(20, {}, config);
  auto fly = run("fly --connect " + vehicle.url() + " --events trace:3:5" + common);
  ASSERT_EQ(fly.status, 0) << fly.out;
  const auto f = nlohmann::json::parse(fly.out);
  EXPECT_EQ(decisions_of(f), decisions_of(s10));
  EXPECT_EQ(f["params_from"], "check");
  ASSERT_FALSE(f["flight_params"].empty());
  EXPECT_EQ(f["flight_params"][0]["name"], "WPNAV_SPEED");
  EXPECT_EQ(f["flight_params"][0]["value"], 1000.0);
  EXPECT_EQ(f["flight_params"][0]["unit"], "cm/s");
  EXPECT_EQ(f["flight_params"][0]["source"], "vehicle");
  EXPECT_EQ(f["flight_params"].size(),
            staygo::flight::vehicle_params_used(staygo::flight::Profile::guided).size());

  auto rehearsed = run("fly --connect emulator --events trace:3:5 --params " + copter + common);
  ASSERT_EQ(rehearsed.status, 0) << rehearsed.out;
  expect_same(s10, nlohmann::json::parse(rehearsed.out));
}

// A --params that disagrees with the vehicle: refused before takeoff in one line naming the
// parameter, both values and their sources, exit status 2, the vehicle never commanded;
// --params-from file flies the file's model (as simulate --params does), --params-from
// vehicle the vehicle's, each with a warning.
TEST_F(FlyCli, ADisagreeingParamsFileIsRefusedUnlessTheUserChose) {
  const std::string paper = (dir_ / "paper.parm").string();
  std::ofstream(paper) << "# the paper's vehicle\nWPNAV_SPEED,400\nWPNAV_ACCEL,250\n";
  const std::string copter = (dir_ / "copter.parm").string();
  std::ofstream(copter) << "WPNAV_SPEED,1000\n";
  // p = 0.3 and procT 4 s: the oracle goes everywhere with 4 m/s legs, waits with 10 m/s.
  const std::string world = (dir_ / "world03.toml").string();
  std::ofstream(world) << "name = \"small\"\ndays = 10\ndefault_probability = 0.3\n"
                          "[regions]\nall = { pois = \"1-4\" }\n";
  const std::string common = " --plan " + plan_ + " --world " + world +
                             " --policy oracle --proc-time 4 --start 12:30 --json";
  staygo::vehicle::VehicleConfig config;
  config.params = staygo::flight::arducopter_defaults();
  staygo::testing::FakeVehicle vehicle(20, {}, config);
  const std::string err = (dir_ / "err.txt").string();

  auto refused = run("fly --connect " + vehicle.url() + " --events trace:3:5 --params " + paper +
                     common + " 2>" + err);
  EXPECT_EQ(refused.status, 2) << read_text(err);
  const std::string text = read_text(err);
  const std::string expected_line = "staygo: " + paper +
                                    " disagrees with the vehicle: WPNAV_SPEED 400 cm/s (" + paper +
                                    ":2) vs 1000 cm/s (vehicle); choose with --params-from "
                                    "vehicle or --params-from file\n";
  EXPECT_NE(text.find(expected_line), std::string::npos) << text;
  EXPECT_EQ(text.find("WPNAV_ACCEL"), std::string::npos) << text;  // the file agrees there
  EXPECT_TRUE(refused.out.empty());
  for (const auto& c : vehicle.log()) EXPECT_EQ(c.rfind("param:", 0), 0u) << c;
  EXPECT_FALSE(vehicle.armed());

  auto file_sim = run("simulate --trace 3 --day 5 --params " + paper + common);
  auto vehicle_sim = run("simulate --trace 3 --day 5 --params " + copter + common);
  ASSERT_EQ(file_sim.status, 0);
  ASSERT_EQ(vehicle_sim.status, 0);
  auto file_wins = run("fly --connect " + vehicle.url() + " --events trace:3:5 --params " + paper +
                       " --params-from file" + common + " 2>" + err);
  ASSERT_EQ(file_wins.status, 0) << read_text(err);
  EXPECT_NE(read_text(err).find("using the file's"), std::string::npos) << read_text(err);
  const auto fw = nlohmann::json::parse(file_wins.out);
  EXPECT_EQ(decisions_of(fw), decisions_of(nlohmann::json::parse(file_sim.out)));
  EXPECT_EQ(fw["flight_params"][0]["source"], paper + ":2");
  EXPECT_EQ(fw["flight_params"][1]["source"], paper + ":3");
  EXPECT_EQ(fw["flight_params"][2]["source"], "vehicle");

  auto vehicle_wins = run("fly --connect " + vehicle.url() + " --events trace:3:5 --params " +
                          paper + " --params-from vehicle" + common + " 2>" + err);
  ASSERT_EQ(vehicle_wins.status, 0) << read_text(err);
  EXPECT_NE(read_text(err).find("using the vehicle's"), std::string::npos) << read_text(err);
  EXPECT_EQ(decisions_of(nlohmann::json::parse(vehicle_wins.out)),
            decisions_of(nlohmann::json::parse(vehicle_sim.out)));

  // --params-from file without a file: bad input, before connecting.
  EXPECT_EQ(run("fly --connect tcp:127.0.0.1:1 --events trace:3:5 --params-from file" + common +
                " 2>/dev/null")
                .status,
            2);
  EXPECT_EQ(run("fly --connect emulator --events trace:3:5 --params-from nonsense" + common +
                " 2>/dev/null")
                .status,
            2);
}

}  // namespace
