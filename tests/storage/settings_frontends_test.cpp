// One bad value, three front ends: the setup TOML, the command line and the experience store
// read a setting through the same declaration (core/settings.hpp), so each refuses it with the
// same words after its own "where" (file:line: key, --option, store: stored settings: key).
// Each refusal is one line and exit status 2.
#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "store_fixtures.hpp"

namespace staygo::storage {
namespace {

using testing::fixtures::Run;
using testing::fixtures::staygo;
using testing::fixtures::TempDir;

// The paper setup with one line of [learning] replaced.
std::string setup_with(const TempDir& dir, const std::string& key, const std::string& value) {
  const auto path = dir.file("setup.toml");
  std::ifstream in(std::string(STAYGO_SOURCE_DIR) + "/config/paper.toml");
  std::ofstream out(path);
  std::string line;
  bool in_learning = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') in_learning = line == "[learning]";
    if (in_learning && line.rfind(key + " ", 0) == 0) line = key + " = " + value;
    out << line << "\n";
  }
  return path;
}

int line_of(const std::string& path, const std::string& prefix) {
  std::ifstream in(path);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.rfind(prefix, 0) == 0) return n;
  return -1;
}

struct Case {
  std::string key;      // the setting (TOML key, store column but memory_h)
  std::string option;   // its option
  std::string text;     // the bad value as text (CLI)
  std::string toml;     // ... as TOML
  std::string sql;      // ... as SQL
  std::string message;  // the words every front end uses
};

TEST(SettingsFrontEnds, TomlCliAndStoreRefuseABadValueWithTheSameMessage) {
  const std::vector<Case> cases{
      {"memory", "--memory", "0", "0", "0", "0 is outside 1..1000000 or inf entries"},
      {"op_time_s", "--op-time", "-5", "-5", "-5", "-5 is outside [0, 86400] s"},
      {"regressor", "--regressor", "tre", "\"tre\"", "'tre'",
       "'tre' is not one of linear | tree | bayes (did you mean 'tree'?)"},
      {"reset", "--reset", "reset3", "\"reset3\"", "'reset3'",
       "'reset3' is not one of none | reset1 | reset2 (did you mean 'reset1'?)"},
      // A choice is exact: a trailing space is a typo, not 'tree' (CLI11's IsMember refused it).
      {"regressor", "--regressor", "tree ", "\"tree \"", "'tree '",
       "'tree ' is not one of linear | tree | bayes (did you mean 'tree'?)"},
  };
  for (const auto& c : cases) {
    TempDir dir;
    // TOML: reproduce --setup names file:line and the key.
    const auto toml = setup_with(dir, c.key, c.toml);
    const auto from_toml = staygo(dir, "reproduce --quiet --no-figures --setup '" + toml + "'");
    EXPECT_EQ(from_toml.status, 2) << c.key;
    EXPECT_EQ(from_toml.err, fmt::format("staygo: {}:{}: learning.{}: {}\n", toml,
                                         line_of(toml, c.key + " "), c.key, c.message));

    // Command line: the option.
    const auto from_cli = staygo(
        dir, "run --policy learned --traces 0-0 --days 0-0 " + c.option + "='" + c.text + "'");
    EXPECT_EQ(from_cli.status, 2) << c.key;
    EXPECT_EQ(from_cli.err, fmt::format("staygo: {}: {}\n", c.option, c.message));

    // Store: a store whose settings row was edited.
    const auto db = dir.file("edited.db");
    ASSERT_EQ(staygo(dir, "run --policy learned --traces 0-0 --days 0-0 --csv /dev/null --db '" +
                              db + "'")
                  .status,
              0);
    {
      SQLite::Database raw(db, SQLite::OPEN_READWRITE);
      raw.exec(fmt::format("UPDATE settings SET {} = {}", c.key == "memory" ? "memory_h" : c.key,
                           c.sql));
    }
    // The store's check lists it as a problem of the settings (exit status 1: problems)...
    const auto check = staygo(dir, "history --check --db '" + db + "'");
    EXPECT_EQ(check.status, 1) << c.key;
    EXPECT_NE(check.out.find(fmt::format("{}: settings: {}: {}\n", db, c.key, c.message)),
              std::string::npos)
        << check.out;
    // ... and a command that would write refuses the store in one line, exit status 2.
    const auto from_store = staygo(
        dir, "run --policy learned --traces 0-0 --days 1-1 --csv /dev/null --db '" + db + "'");
    EXPECT_EQ(from_store.status, 2) << c.key;
    EXPECT_EQ(std::count(from_store.err.begin(), from_store.err.end(), '\n'), 1) << from_store.err;
    EXPECT_NE(from_store.err.find(fmt::format("staygo: {}: 2 problems (settings: {}: {}; ...)", db,
                                              c.key, c.message)),
              std::string::npos)
        << from_store.err;
  }
}

TEST(SettingsFrontEnds, NonFiniteAndWrappingNumbersAreRefusedOnTheCommandLine) {
  TempDir dir;
  for (const char* nan : {"nan", "inf", "-inf", "1e999"}) {
    for (const char* scenario : {"out", "out-in", "in-out"}) {
      const auto r = staygo(
          dir, fmt::format("simulate --policy oracle --scenario {} --proc-time={}", scenario, nan));
      EXPECT_EQ(r.status, 2) << nan << " " << scenario;
      EXPECT_EQ(r.err, fmt::format("staygo: --proc-time: '{}' is not a finite number (expected "
                                   "[0, 86400] s)\n",
                                   nan))
          << scenario;
    }
  }
  const auto wrap = staygo(dir, "reproduce --quiet --no-figures --traces 4294967297");
  EXPECT_EQ(wrap.status, 2);
  EXPECT_EQ(wrap.err, "staygo: --traces: 4294967297 is outside 1..100000 traces\n");
  const auto huge = staygo(dir, "reproduce --quiet --no-figures --traces 99999999999999999999");
  EXPECT_EQ(huge.status, 2);
  EXPECT_EQ(huge.err, "staygo: --traces: 99999999999999999999 is outside 1..100000 traces\n");
  // The CLI's bound before the settings model (1..100000), kept by the declaration.
  const auto above = staygo(dir, "reproduce --quiet --no-figures --traces 100001");
  EXPECT_EQ(above.status, 2);
  EXPECT_EQ(above.err, "staygo: --traces: 100001 is outside 1..100000 traces\n");
  const auto fraction = staygo(dir, "reproduce --quiet --no-figures --traces 2.5");
  EXPECT_EQ(fraction.status, 2);
  EXPECT_EQ(fraction.err,
            "staygo: --traces: '2.5' is not a whole number (expected 1..100000 traces)\n");
}

// Not a setting, but the same front end's promise: a store another process is writing is one
// line naming it, exit status 2, and the store keeps exactly what it had.
TEST(StoreFrontEnd, ALockedStoreIsOneLineAndExitTwo) {
  TempDir dir;
  const auto db = dir.file("locked.db");
  ASSERT_EQ(
      staygo(dir, "run --policy learned --traces 0-0 --days 0-0 --csv /dev/null --db '" + db + "'")
          .status,
      0);
  const auto before = staygo(dir, "history --db '" + db + "'");
  ASSERT_EQ(before.status, 0);
  SQLite::Database holder(db, SQLite::OPEN_READWRITE);
  holder.exec("BEGIN IMMEDIATE");  // another writer holds the write lock
  const auto locked =
      staygo(dir, "run --policy learned --traces 0-0 --days 1-1 --csv /dev/null --db '" + db + "'");
  EXPECT_EQ(locked.status, 2);
  EXPECT_EQ(std::count(locked.err.begin(), locked.err.end(), '\n'), 1) << locked.err;
  EXPECT_EQ(
      locked.err.rfind(fmt::format("staygo: {}: the store is locked by another process", db), 0),
      0u)
      << locked.err;
  holder.exec("ROLLBACK");
  const auto after = staygo(dir, "history --db '" + db + "'");
  EXPECT_EQ(after.out, before.out);
  EXPECT_EQ(staygo(dir, "history --check --db '" + db + "'").status, 0);
}

}  // namespace
}  // namespace staygo::storage
