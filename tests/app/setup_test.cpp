// The setup TOML read through the settings model: every key declared, typos refused with "did
// you mean", values checked before conversion, every refusal naming file:line and the key.
#include "app/setup.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <string>

namespace staygo::app {
namespace {

// The paper setup with `from` replaced by `to` (the first occurrence).
Expected<SetupConfig> paper_with(const std::string& from, const std::string& to) {
  std::string text = paper_setup_toml();
  const auto at = text.find(from);
  if (at == std::string::npos)
    return Error{ErrorCode::invalid_input, "test: '" + from + "' is not in paper.toml"};
  text.replace(at, from.size(), to);
  std::istringstream in(text);
  return parse_setup_toml(in, "my.toml");
}

int line_of(const std::string& needle) {
  const std::string& text = paper_setup_toml();
  const auto at = text.find(needle);
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

std::string refusal(const std::string& from, const std::string& to) {
  auto r = paper_with(from, to);
  return r ? std::string("accepted") : r.error().message;
}

TEST(SetupToml, ThePaperSetupReadsIntoTypedSettings) {
  const auto& s = paper_setup();
  EXPECT_EQ(s.learning.regressor, learning::RegressorKind::tree);
  EXPECT_EQ(s.learning.memory, std::optional<int>(12));
  EXPECT_EQ(s.learning.reset, learning::ResetMethod::reset1);
  EXPECT_EQ(s.learning.op_time_s, 1800);
  EXPECT_EQ(s.traces, 20);
  EXPECT_EQ(s.memories, (std::vector<std::optional<int>>{8, 12, 16, 20, std::nullopt}));
  EXPECT_EQ(s.proc_times_s, (std::vector<double>{2, 4, 6, 8, 10, 12}));
  EXPECT_EQ(s.tasks.proc_s, 10);
  EXPECT_EQ(s.profile, flight::Profile::guided);
  // [flight.params] in ArduPilot's units, converted once: 400 cm/s.
  EXPECT_DOUBLE_EQ(s.params.wpnav_speed_mps, 4.0);
  EXPECT_DOUBLE_EQ(s.params.takeoff_delay_s, 3.19);
  EXPECT_EQ(s.scenarios.size(), 3u);
}

// Found by setup_toml_fuzz (scripts/fuzz-all.sh): toml++'s description quoted the newline it
// saw after "i", so the message spanned two lines.
TEST(SetupToml, ASyntaxErrorIsOneLineEvenWhenTheBadTextEndsTheLine) {
  std::istringstream in("## a comment\nred = i\n[flight.params]\n");
  const auto r = parse_setup_toml(in, "my.toml");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.find('\n'), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().message.rfind("my.toml:2: ", 0), 0U) << r.error().message;
}

TEST(SetupToml, UnknownSectionsAndKeysAreRefusedWithDidYouMean) {
  EXPECT_EQ(refusal("[mission]", "[mision]"),
            fmt::format("my.toml:{}: unknown section [mision] (did you mean 'mission'?)",
                        line_of("[mission]")));
  EXPECT_EQ(refusal("sense_time_s = 1.0", "sense_tme_s = 1.0"),
            fmt::format("my.toml:{}: unknown key sense_tme_s in [mission] (did you mean "
                        "'sense_time_s'?)",
                        line_of("sense_time_s")));
  EXPECT_EQ(refusal("WPNAV_SPEED = 400", "WPNAV_SPED = 400"),
            fmt::format("my.toml:{}: unknown key WPNAV_SPED in [flight.params] (did you mean "
                        "'WPNAV_SPEED'?)",
                        line_of("WPNAV_SPEED =")));
  // Far from every name: no guess.
  EXPECT_EQ(refusal("[worlds]", "[zzz]"),
            fmt::format("my.toml:{}: unknown section [zzz]", line_of("[worlds]")));
}

TEST(SetupToml, ScenariosWithUnknownKeysOrTwiceTheSameNameAreRefused) {
  EXPECT_EQ(refusal("start = \"08:00\"", "start = \"08:00\"\nstrat = \"09:00\""),
            fmt::format("my.toml:{}: unknown key strat in [[scenario]] (did you mean 'start'?) "
                        "(keys: name, start, boundary)",
                        line_of("start = \"08:00\"") + 1));
  EXPECT_EQ(refusal("name = \"out-in\"", "name = \"out\""),
            fmt::format("my.toml:{}: scenario out is given twice", line_of("name = \"out-in\"")));
}

TEST(SetupToml, ValuesAreCheckedBeforeAnyConversion) {
  const int traces_line = line_of("traces = 20");
  EXPECT_EQ(refusal("traces = 20", "traces = 2.5"),
            fmt::format("my.toml:{}: experiments.traces: 2.5 is not a whole number (expected "
                        "1..100000 traces)",
                        traces_line));
  EXPECT_EQ(refusal("traces = 20", "traces = 4294967297"),
            fmt::format("my.toml:{}: experiments.traces: 4294967297 is outside 1..100000 traces",
                        traces_line));
  EXPECT_EQ(refusal("proc_time_s = 10.0", "proc_time_s = nan"),
            fmt::format("my.toml:{}: mission.proc_time_s: nan is not a finite number (expected "
                        "[0, 86400] s)",
                        line_of("proc_time_s = 10.0")));
  EXPECT_EQ(refusal("sense_time_s = 1.0", "sense_time_s = -inf"),
            fmt::format("my.toml:{}: mission.sense_time_s: -inf is not a finite number (expected "
                        "[0, 86400] s)",
                        line_of("sense_time_s")));
  EXPECT_EQ(refusal("memory = \"12\"", "memory = 0"),
            fmt::format("my.toml:{}: learning.memory: 0 is outside 1..1000000 or inf entries",
                        line_of("memory = \"12\"")));
  EXPECT_EQ(refusal("seed = 0 ", "seed = -1 "),
            fmt::format("my.toml:{}: learning.seed: -1 is outside 0..9223372036854775807",
                        line_of("seed = 0 ")));
  EXPECT_EQ(refusal("memories = [\"8\"", "memories = [\"0\""),
            fmt::format("my.toml:{}: experiments.memories: item 1: 0 is outside 1..1000000 or inf "
                        "entries",
                        line_of("memories = ")));
  EXPECT_EQ(refusal("profile = \"guided\"", "profile = \"guide\""),
            fmt::format("my.toml:{}: flight.profile: 'guide' is not one of guided | auto (did you "
                        "mean 'guided'?)",
                        line_of("profile = \"guided\"")));
  EXPECT_EQ(refusal("WPNAV_SPEED = 400", "WPNAV_SPEED = 5000"),
            fmt::format("my.toml:{}: flight.params.WPNAV_SPEED: 5000 is outside [10, 2000] cm/s",
                        line_of("WPNAV_SPEED =")));
  // A memory may be written as a number or as text; both read the same.
  auto numeric = paper_with("memory = \"12\"", "memory = 16");
  ASSERT_TRUE(numeric) << numeric.error().message;
  EXPECT_EQ(numeric->learning.memory, std::optional<int>(16));
}

TEST(SetupToml, TomlIsTypedANumberInQuotesOrAScalarForAListIsRefused) {
  EXPECT_EQ(refusal("proc_time_s = 10.0", "proc_time_s = \"10\""),
            fmt::format("my.toml:{}: mission.proc_time_s: '10' is text, not a number (write it "
                        "without quotes; expected [0, 86400] s)",
                        line_of("proc_time_s = 10.0")));
  EXPECT_EQ(refusal("traces = 20", "traces = \"20\""),
            fmt::format("my.toml:{}: experiments.traces: '20' is text, not a whole number (write "
                        "it without quotes; expected 1..100000 traces)",
                        line_of("traces = 20")));
  EXPECT_EQ(refusal("WPNAV_SPEED = 400", "WPNAV_SPEED = \"400\""),
            fmt::format("my.toml:{}: flight.params.WPNAV_SPEED: '400' is text, not a number "
                        "(write it without quotes; expected [10, 2000] cm/s)",
                        line_of("WPNAV_SPEED =")));
  const int lists = line_of("proc_times_s = ");
  EXPECT_EQ(refusal("proc_times_s = [2, 4, 6, 8, 10, 12]", "proc_times_s = 2"),
            fmt::format("my.toml:{}: experiments.proc_times_s: 2 is not a list (write [a, b, "
                        "...]; items [0, 86400] s)",
                        lists));
  EXPECT_EQ(refusal("proc_times_s = [2, 4, 6, 8, 10, 12]", "proc_times_s = [2, \"4\"]"),
            fmt::format("my.toml:{}: experiments.proc_times_s: item 2: '4' is text, not a number "
                        "(write it without quotes; expected [0, 86400] s)",
                        lists));
  EXPECT_EQ(refusal("memories = [\"8\", \"12\", \"16\", \"20\", \"inf\"]", "memories = \"8\""),
            fmt::format("my.toml:{}: experiments.memories: '8' is not a list (write [a, b, ...]; "
                        "items 1..1000000 or inf entries)",
                        line_of("memories = ")));
  // A memory may be "inf", so it is text or a whole number alike (paper.toml writes "12").
  auto whole = paper_with("memory = \"12\"", "memory = 16");
  ASSERT_TRUE(whole) << whole.error().message;
  EXPECT_EQ(whole->learning.memory, std::optional<int>(16));
  auto mixed = paper_with("memories = [\"8\", \"12\"", "memories = [8, \"12\"");
  ASSERT_TRUE(mixed) << mixed.error().message;
  EXPECT_EQ(mixed->memories, paper_setup().memories);
}

TEST(SetupToml, AFileASettingNamesIsReportedAtThatSetting) {
  auto setup = paper_with("plan = \"paper\"", "plan = \"no-such-plan.csv\"");
  ASSERT_TRUE(setup) << setup.error().message;  // a file is read when the setup is used
  const Error missing{ErrorCode::not_found, "no-such-plan.csv: cannot open the plan file"};
  const auto at = at_setting(*setup, "mission.plan", missing);
  EXPECT_EQ(at.message, fmt::format("my.toml:{}: mission.plan: no-such-plan.csv: cannot open the "
                                    "plan file",
                                    line_of("plan = \"paper\"")));
  EXPECT_EQ(at.code, ErrorCode::not_found);
  // Changed since (a command line's --plan): the file's line is not where it came from.
  setup->plan = "other.csv";
  EXPECT_EQ(at_setting(*setup, "mission.plan", missing).message, missing.message);
  // A setup built in code was read from no file.
  EXPECT_EQ(at_setting(SetupConfig{}, "mission.plan", missing).message, missing.message);
}

TEST(SettingsModel, EverySettingIsListedOnceWithItsDeclaration) {
  std::set<std::string> names;
  for (const auto& section : setup_settings()) {
    for (const auto& f : section.fields()) {
      const std::string qualified = section.section() + "." + f.info.name;
      EXPECT_TRUE(names.insert(qualified).second) << qualified << " declared twice";
      EXPECT_FALSE(f.info.description.empty()) << qualified;
      EXPECT_FALSE(f.info.default_text.empty() && f.info.kind != settings::Kind::text &&
                   f.info.kind != settings::Kind::counts && f.info.kind != settings::Kind::numbers)
          << qualified;
    }
  }
  for (const char* expected : {"mission.proc_time_s", "learning.memory", "learning.regressor",
                               "experiments.traces", "flight.params.WPNAV_SPEED", "flight.profile"})
    EXPECT_EQ(names.count(expected), 1u) << expected;
  const auto* learning = setup_section("learning");
  ASSERT_NE(learning, nullptr);
  const auto* memory = learning->find("memory");
  ASSERT_NE(memory, nullptr);
  EXPECT_EQ(memory->info.help(),
            "Learned policy: experience memory H per (POI, hour) [1..1000000 or inf entries; "
            "default 12]");
}

TEST(SettingsModel, SetsAnySettingByNameFromText) {
  SetupConfig s = paper_setup();
  ASSERT_TRUE(set_setting(s, "learning.memory", "inf"));
  EXPECT_EQ(s.learning.memory, std::nullopt);
  ASSERT_TRUE(set_setting(s, "flight.params.WPNAV_SPEED", "500"));
  EXPECT_DOUBLE_EQ(s.params.wpnav_speed_mps, 5.0);
  ASSERT_TRUE(set_setting(s, "experiments.proc_times_s", "2,4.5"));
  EXPECT_EQ(s.proc_times_s, (std::vector<double>{2, 4.5}));
  const auto bad = set_setting(s, "learning.memory", "-3");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "learning.memory: -3 is outside 1..1000000 or inf entries");
  const auto typo = set_setting(s, "learning.memroy", "3");
  ASSERT_FALSE(typo);
  EXPECT_EQ(typo.error().message,
            "learning.memroy: unknown setting 'memroy' in [learning] (did you mean 'memory'?)");
  EXPECT_FALSE(set_setting(s, "lerning.memory", "3"));
}

}  // namespace
}  // namespace staygo::app
