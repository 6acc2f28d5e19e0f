// The settings registry through the command line: `staygo settings --json` lists every setting
// with its commands, and `--set NAME=VALUE` is the same path as the named options: setting each
// setting simulate uses to the value it already has changes nothing; a bad value exits 2 naming
// the setting; a faster WPNAV_SPEED flies a shorter mission.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace settings_cli {
namespace {

struct Output {
  int status;
  std::string out;
  std::string err;
};

std::string err_path() { return "/tmp/staygo_settings_cli_test_err." + std::to_string(getpid()); }

Output run(const std::string& args) {
  const std::string command = std::string(STAYGO_BINARY) + " " + args + " 2>" + err_path();
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer{};
  while (pipe && fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  const int status = pipe ? pclose(pipe) : -1;
  std::ifstream in(err_path());
  std::stringstream err;
  err << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, err.str()};
}

// A shell word: the value in single quotes.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

nlohmann::json registry() { return nlohmann::json::parse(run("settings --json").out); }

TEST(SettingsCli, ListsEverySettingWithItsCommands) {
  const auto all = registry();
  ASSERT_TRUE(all.is_array());
  EXPECT_GE(all.size(), 60u);
  std::set<std::string> names;
  for (const auto& s : all) {
    const std::string name = s["name"];
    EXPECT_TRUE(names.insert(name).second) << name << " is listed twice";
    EXPECT_EQ(name.substr(0, name.find('.')), s["section"].get<std::string>());
    EXPECT_FALSE(s["description"].get<std::string>().empty()) << name;
    EXPECT_FALSE(s["range"].get<std::string>().empty()) << name;
    EXPECT_FALSE(s["commands"].empty()) << name << " is used by no command";
    // Each command that uses it takes it: --set with its value is accepted by --help's parse.
    for (const auto& command : s["commands"]) {
      const auto help = run(command.get<std::string>() + " --help");
      EXPECT_NE(help.out.find("--set"), std::string::npos) << command;
      const std::string option = s["option"];
      if (!option.empty()) {
        EXPECT_NE(help.out.find(option), std::string::npos) << name;
      }
    }
  }
  for (const char* name : {"mission.proc_time_s", "flight.WPNAV_SPEED", "policy.memory",
                           "fly.link_timeout_s", "campaign.trace", "world.name"})
    EXPECT_TRUE(names.count(name)) << name;
  // ArduCopter's own default, the paper setup's value beside it.
  for (const auto& s : all) {
    if (s["name"] != "flight.WPNAV_SPEED") continue;
    EXPECT_EQ(s["default"], "1000");
    EXPECT_EQ(s["paper"], "400");
    EXPECT_EQ(s["unit"], "cm/s");
  }
}

// For every setting simulate uses (the registry's list, not a hand-written one), setting it to
// the value simulate starts from (the paper setup's, else the declared default) flies the same
// mission as not setting it.
TEST(SettingsCli, SimulateSetToItsOwnValueChangesNothing) {
  const std::string base_args = "simulate --json --policy learned --trace 3 --day 4";
  const auto base = run(base_args);
  ASSERT_EQ(base.status, 0) << base.err;
  int checked = 0;
  for (const auto& s : registry()) {
    bool used = false;
    for (const auto& c : s["commands"]) used = used || c == "simulate";
    if (!used) continue;
    const std::string name = s["name"];
    if (name == "policy.policy" || name == "campaign.trace" || name == "campaign.day") continue;
    const std::string value = s.contains("paper") ? s["paper"] : s["default"];
    const auto set = run(base_args + " --set " + quoted(name + "=" + value));
    ASSERT_EQ(set.status, 0) << name << "=" << value << ": " << set.err;
    EXPECT_EQ(set.out, base.out) << name << "=" << value;
    ++checked;
  }
  EXPECT_GE(checked, 40);
  // And the three left out, set to the values given above.
  EXPECT_EQ(run("simulate --json --set policy.policy=learned --set campaign.trace=3 --set "
                "campaign.day=4")
                .out,
            base.out);
}

TEST(SettingsCli, ABadValueExitsTwoNamingTheSetting) {
  const auto bad = run("simulate --set flight.WPNAV_SPEED=fast");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("flight.WPNAV_SPEED"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("fast"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  // Outside ArduPilot's @Range (10..2000 cm/s): the range check of the declaration.
  const auto fast = run("simulate --set flight.WPNAV_SPEED=5000");
  EXPECT_EQ(fast.status, 2);
  EXPECT_NE(fast.err.find("2000"), std::string::npos) << fast.err;
  // The named option and --set say the same after their own spelling.
  const auto named = run("simulate --proc-time -1");
  const auto set = run("simulate --set mission.proc_time_s=-1");
  EXPECT_EQ(named.status, 2);
  EXPECT_EQ(set.status, 2);
  EXPECT_EQ(named.err.substr(named.err.find("-1 is")), set.err.substr(set.err.find("-1 is")));
}

TEST(SettingsCli, AFasterWaypointSpeedFliesAShorterMission) {
  const auto base = nlohmann::json::parse(run("simulate --json --policy wait").out);
  const auto fast_run = run("simulate --json --policy wait --set flight.WPNAV_SPEED=600");
  ASSERT_EQ(fast_run.status, 0) << fast_run.err;
  const auto fast = nlohmann::json::parse(fast_run.out);
  EXPECT_LT(fast["mission_time_s"].get<double>(), base["mission_time_s"].get<double>());
  // timings, which builds the same flight model, agrees that the legs are shorter.
  const auto legs = nlohmann::json::parse(run("timings --json").out);
  const auto fast_legs =
      nlohmann::json::parse(run("timings --json --set flight.WPNAV_SPEED=600").out);
  EXPECT_LT(fast_legs["leg_s"]["500"].get<double>(), legs["leg_s"]["500"].get<double>());
}

TEST(SettingsCli, UnknownNamesGetADidYouMean) {
  const auto typo = run("simulate --set flight.WPNAV_SPED=600");
  EXPECT_EQ(typo.status, 2);
  EXPECT_NE(typo.err.find("did you mean 'flight.WPNAV_SPEED'"), std::string::npos) << typo.err;
  const auto bare = run("simulate --set proc_time_s=5");
  EXPECT_EQ(bare.status, 2);
  EXPECT_NE(bare.err.find("did you mean 'mission.proc_time_s'"), std::string::npos) << bare.err;
  // A setting of another command: named as such.
  const auto other = run("simulate --set fly.sysid=3");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("simulate does not use"), std::string::npos) << other.err;
  const auto form = run("simulate --set WPNAV_SPEED");
  EXPECT_EQ(form.status, 2);
  EXPECT_NE(form.err.find("NAME=VALUE"), std::string::npos) << form.err;
}

}  // namespace
}  // namespace settings_cli
