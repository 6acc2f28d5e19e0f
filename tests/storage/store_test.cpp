// The experience store: round trip, refusals that leave the file unchanged, schema migration,
// corrupt and foreign files, locks.
#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <tuple>

#include "storage/schema.hpp"
#include "storage/store.hpp"
#include "store_fixtures.hpp"

namespace staygo::storage {
namespace {

using testing::fixtures::file_bytes;
using testing::fixtures::make_mission;
using testing::fixtures::TempDir;

TEST(Store, RoundTripKeepsEveryField) {
  TempDir dir;
  Settings settings;
  settings.regressor = learning::RegressorKind::bayes;
  settings.memory.reset();
  settings.reset = learning::ResetMethod::reset2;
  settings.op_time_s = 900;
  settings.seed = 0x7FFFFFFFFFFFFFF0ULL;  // the largest seeds fit the int64 column
  OpenOptions options;
  options.settings_for_new = settings;
  auto store = Store::open(dir.file("a.db"), options);
  ASSERT_TRUE(store) << store.error().message;
  EXPECT_EQ(store->settings(), settings);
  EXPECT_EQ(store->schema_version(), kSchemaVersion);

  auto m0 = make_mission(0, 8 * 3600.0, 5, 11);
  auto m1 = make_mission(1, 8 * 3600.0, 5, 12);
  m1.reset = true;
  m1.stream = 0x8000000000000001ULL;
  ASSERT_TRUE(store->insert_mission(m0));
  ASSERT_TRUE(store->insert_mission(m1));
  // Reopened, with other settings: the stored ones win.
  store = Store::open(dir.file("a.db"));
  ASSERT_TRUE(store);
  EXPECT_EQ(store->settings(), settings);
  auto missions = store->missions();
  ASSERT_TRUE(missions);
  ASSERT_EQ(missions->size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& want = k == 0 ? m0 : m1;
    const auto& got = (*missions)[k];
    EXPECT_EQ(got.day, want.day);
    EXPECT_EQ(got.fingerprint, want.fingerprint);
    EXPECT_EQ(got.plan_name, want.plan_name);
    EXPECT_EQ(got.start_clock_s, want.start_clock_s);
    EXPECT_EQ(got.end_clock_s, want.end_clock_s);
    EXPECT_EQ(got.daily_penalty_s, want.daily_penalty_s);
    EXPECT_EQ(got.reset, want.reset);
    EXPECT_EQ(got.stream, want.stream);
    EXPECT_FALSE(got.recorded_at.empty());
    ASSERT_EQ(got.visits.size(), want.visits.size());
    for (std::size_t i = 0; i < want.visits.size(); ++i) {
      EXPECT_EQ(got.visits[i].poi, want.visits[i].poi);
      EXPECT_EQ(got.visits[i].clock_s, want.visits[i].clock_s);
      EXPECT_EQ(got.visits[i].hour, want.visits[i].hour);
      EXPECT_EQ(got.visits[i].decision, want.visits[i].decision);
      EXPECT_EQ(got.visits[i].event, want.visits[i].event);
      EXPECT_EQ(got.visits[i].gain_s, want.visits[i].gain_s);
      EXPECT_EQ(got.visits[i].penalty_s, want.visits[i].penalty_s);
    }
  }
  EXPECT_TRUE(store->integrity_check());
  EXPECT_EQ(*store->plan_fingerprint(), std::optional<std::string>("fp-test"));
}

TEST(Store, BadMissionsAreRefusedAndLeaveTheStoreUnchanged) {
  TempDir dir;
  auto store = Store::open(dir.file("a.db"));
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->insert_mission(make_mission(3, 8 * 3600.0, 6, 1)));
  const auto before = store->dump();
  ASSERT_TRUE(before);

  std::vector<std::pair<std::string, MissionRecord>> bad;
  bad.emplace_back("already recorded", make_mission(3, 8 * 3600.0, 6, 1));
  bad.emplace_back("not after the last", make_mission(2, 9 * 3600.0, 6, 1));
  bad.emplace_back("not after the last", make_mission(3, 7 * 3600.0, 6, 1));
  auto other_plan = make_mission(4, 8 * 3600.0, 6, 1);
  other_plan.fingerprint = "another";
  bad.emplace_back("store holds plan", other_plan);
  bad.emplace_back("6 POIs", make_mission(4, 8 * 3600.0, 5, 1));
  auto backwards = make_mission(4, 8 * 3600.0, 6, 1);
  backwards.visits[3].clock_s = backwards.visits[2].clock_s - 1;
  bad.emplace_back("goes backwards", backwards);
  auto skipped = make_mission(4, 8 * 3600.0, 6, 1);
  skipped.visits[2].poi = 9;
  bad.emplace_back("expected POI 3", skipped);
  auto wrong_hour = make_mission(4, 8 * 3600.0, 6, 1);
  wrong_hour.visits[0].hour = 11;
  bad.emplace_back("not the hour", wrong_hour);
  auto empty = make_mission(4, 8 * 3600.0, 6, 1);
  empty.visits.clear();
  bad.emplace_back("no visits", empty);

  for (const auto& [what, mission] : bad) {
    auto r = store->insert_mission(mission);
    ASSERT_FALSE(r) << what;
    EXPECT_NE(r.error().message.find(what), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(dir.file("a.db")), std::string::npos);
    EXPECT_FALSE(store->check_new_mission(mission));
  }
  EXPECT_EQ(*store->dump(), *before);
  EXPECT_TRUE(store->insert_mission(make_mission(4, 8 * 3600.0, 6, 1)));
  EXPECT_NE(*store->dump(), *before);
}

TEST(Store, MigratesAVersion1StoreKeepingItsData) {
  TempDir dir;
  const auto path = dir.file("v1.db");
  Settings settings;
  settings.memory = 8;
  {
    // The version-1 code path: schema v1 and rows as v1 wrote them (no visit_count).
    SQLite::Database db(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    schema::migrate(db, 1, settings);
    ASSERT_EQ(schema::user_version(db), 1);
    ASSERT_FALSE(db.execAndGet("SELECT count(*) FROM pragma_table_info('missions') WHERE "
                               "name = 'visit_count'")
                     .getInt());
    db.exec(
        "INSERT INTO missions (id, plan_name, fingerprint, day, start_clock_s, end_clock_s, "
        "daily_penalty_s, reset, recorded_at) VALUES (7, 'paper', 'fp1', 0, 28800, 30000, "
        "12.5, 0, '2024-01-01T00:00:00Z')");
    db.exec(
        "INSERT INTO visits VALUES (7, 1, 28900, 8, 'wait', 1, 10, 20), "
        "(7, 2, 29000, 8, 'go', 0, 10, 21)");
  }
  auto store = Store::open(path);
  ASSERT_TRUE(store) << store.error().message;
  EXPECT_EQ(store->schema_version(), kSchemaVersion);
  EXPECT_EQ(store->settings().memory, std::optional<int>(8));
  EXPECT_TRUE(store->problems().empty());
  EXPECT_EQ(store->settings().policy, policies::PolicyKind::learned);
  auto missions = store->missions();
  ASSERT_TRUE(missions);
  ASSERT_EQ(missions->size(), 1u);
  const auto& m = (*missions)[0];
  EXPECT_EQ(m.id, 7);
  EXPECT_EQ(m.daily_penalty_s, 12.5);
  EXPECT_EQ(m.recorded_at, "2024-01-01T00:00:00Z");
  EXPECT_EQ(m.stream, 0u);
  ASSERT_EQ(m.visits.size(), 2u);
  EXPECT_EQ(m.visits[1].decision, policies::Decision::go);
  EXPECT_EQ(m.visits[0].event, true);
  EXPECT_EQ(m.visits[1].penalty_s, 21);
  // v2 back-filled the visit count and enforces "once".
  EXPECT_TRUE(store->integrity_check());
  SQLite::Database raw(path, SQLite::OPEN_READWRITE);
  EXPECT_EQ(raw.execAndGet("SELECT visit_count FROM missions WHERE id = 7").getInt(), 2);
  EXPECT_THROW(raw.exec("INSERT INTO missions (plan_name, fingerprint, day, start_clock_s, "
                        "end_clock_s, daily_penalty_s, reset) VALUES ('paper', 'fp1', 0, "
                        "28800, 1, 1, 0)"),
               SQLite::Exception);
}

TEST(Store, MigratesAVersion2StoreToTheLearnedPolicyAndKeepsItsMissions) {
  TempDir dir;
  const auto path = dir.file("v2.db");
  Settings settings;
  settings.reset = learning::ResetMethod::reset2;
  {
    // The version-2 code path: a store as the build before the adaptive policy wrote it.
    SQLite::Database db(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    schema::migrate(db, 2, settings);
    ASSERT_EQ(schema::user_version(db), 2);
    ASSERT_FALSE(db.execAndGet("SELECT count(*) FROM pragma_table_info('settings') WHERE "
                               "name = 'policy'")
                     .getInt());
    db.exec(
        "INSERT INTO missions (id, plan_name, fingerprint, day, start_clock_s, end_clock_s, "
        "daily_penalty_s, reset, recorded_at, visit_count, stream) VALUES (3, 'paper', 'fp2', 0, "
        "28800, 30000, 4.5, 1, '2025-01-01T00:00:00Z', 1, 9)");
    db.exec("INSERT INTO visits VALUES (3, 1, 28900, 8, 'go', 1, 10, 20)");
  }
  auto store = Store::open(path);
  ASSERT_TRUE(store) << store.error().message;
  EXPECT_EQ(store->schema_version(), kSchemaVersion);
  EXPECT_EQ(store->settings().policy, policies::PolicyKind::learned);
  EXPECT_EQ(store->settings().reset, learning::ResetMethod::reset2);
  auto missions = store->missions();
  ASSERT_TRUE(missions);
  ASSERT_EQ(missions->size(), 1u);
  EXPECT_EQ((*missions)[0].stream, 9u);
  EXPECT_TRUE((*missions)[0].reset);
  ASSERT_EQ((*missions)[0].visits.size(), 1u);
  EXPECT_TRUE((*missions)[0].visits[0].event);
  EXPECT_TRUE(store->integrity_check());
  // The new column refuses a policy this build does not know.
  SQLite::Database raw(path, SQLite::OPEN_READWRITE);
  EXPECT_THROW(raw.exec("UPDATE settings SET policy = 'perceptron'"), SQLite::Exception);
}

TEST(Store, ANewStoreKeepsItsPolicy) {
  TempDir dir;
  OpenOptions options;
  options.settings_for_new.policy = policies::PolicyKind::adaptive;
  ASSERT_TRUE(Store::open(dir.file("a.db"), options));
  auto reopened = Store::open(dir.file("a.db"));  // the stored policy wins over the default
  ASSERT_TRUE(reopened);
  EXPECT_EQ(reopened->settings().policy, policies::PolicyKind::adaptive);
  // A policy that does not learn from a store is refused as the declaration says.
  options.settings_for_new.policy = policies::PolicyKind::wait;
  auto bad = Store::open(dir.file("b.db"), options);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message,
            dir.file("b.db") + ": settings: policy: 'wait' is not one of learned | adaptive");
}

// Schema version 5: the adaptive policy's settings are the store's too.
TEST(Store, ANewStoreKeepsItsAdaptiveSettings) {
  TempDir dir;
  const auto path = dir.file("a.db");
  OpenOptions options;
  options.settings_for_new.policy = policies::PolicyKind::adaptive;
  options.settings_for_new.adaptive.cell_switch = 0.05;
  options.settings_for_new.adaptive.change_hazard_visit = 0.002;
  ASSERT_TRUE(Store::open(path, options));
  auto reopened = Store::open(path);  // the stored settings win over the defaults
  ASSERT_TRUE(reopened) << reopened.error().message;
  EXPECT_EQ(reopened->settings(), options.settings_for_new);
  EXPECT_TRUE(reopened->problems().empty());
  EXPECT_EQ(describe(reopened->settings()),
            "adaptive (cell_switch 0.05, change_hazard_visit 0.002)");
  {
    SQLite::Database raw(path, SQLite::OPEN_READONLY);
    EXPECT_EQ(raw.execAndGet("SELECT cell_switch FROM settings").getDouble(), 0.05);
    EXPECT_EQ(raw.execAndGet("SELECT neighbour_switch FROM settings").getDouble(),
              policies::AdaptiveConfig{}.neighbour_switch);
  }
  // The settings checksum covers them: a value changed behind staygo's back is found.
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    raw.exec("UPDATE settings SET cell_switch = 0.06");
  }
  OpenOptions read_only;
  read_only.mode = OpenMode::read_only;
  auto edited = Store::open(path, read_only);
  ASSERT_TRUE(edited) << edited.error().message;
  ASSERT_EQ(edited->problems().size(), 1u);
  EXPECT_EQ(edited->problems()[0].message(),
            "settings: they do not match their checksum (changed outside staygo)");
  // Outside a declaration, or the levels' priors in the wrong order: refused, no file.
  options.settings_for_new.adaptive.cell_switch = 0.5;
  auto bad = Store::open(dir.file("b.db"), options);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message,
            dir.file("b.db") + ": settings: cell_switch: 0.5 is outside [0, 0.5)");
  options.settings_for_new.adaptive = {};
  options.settings_for_new.adaptive.low_prior_mean = 0.8;
  bad = Store::open(dir.file("c.db"), options);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message,
            dir.file("c.db") + ": settings: low_prior_mean 0.8 is not below high_prior_mean 0.7");
  EXPECT_FALSE(std::filesystem::exists(dir.file("b.db")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("c.db")));
}

// A version-4 store (the build before the adaptive settings were stored) reads, read-only,
// with its checksums as they were, and migrates to the settings it was flown with: the
// defaults of that build (cell_switch 0.01, change_hazard_mission 0.002), no hazard learning.
TEST(Store, MigratesAVersion4AdaptiveStoreToTheSettingsItWasFlownWith) {
  TempDir dir;
  const auto path = dir.file("v4.db");
  Settings settings;
  settings.policy = policies::PolicyKind::adaptive;
  {
    SQLite::Database db(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    schema::migrate(db, 4, settings);
    ASSERT_EQ(schema::user_version(db), 4);
    ASSERT_FALSE(db.execAndGet("SELECT count(*) FROM pragma_table_info('settings') WHERE "
                               "name = 'cell_switch'")
                     .getInt());
  }
  policies::AdaptiveConfig flown;
  flown.cell_switch = 0.01;
  flown.change_hazard_mission = 0.002;
  flown.change_prior_count = 1e15;
  flown.local_change_hazard = 0;
  ASSERT_EQ(adaptive_as_flown_before(), flown);
  OpenOptions read_only;
  read_only.mode = OpenMode::read_only;
  {
    auto old = Store::open(path, read_only);
    ASSERT_TRUE(old) << old.error().message;
    EXPECT_EQ(old->schema_version(), 4);
    EXPECT_TRUE(old->problems().empty()) << old->problem_summary();
    EXPECT_EQ(old->settings().adaptive, flown);
  }
  // Options for a new store do not reach an existing one.
  OpenOptions options;
  options.settings_for_new.policy = policies::PolicyKind::adaptive;
  options.settings_for_new.adaptive.cell_switch = 0.2;
  auto store = Store::open(path, options);
  ASSERT_TRUE(store) << store.error().message;
  EXPECT_EQ(store->schema_version(), kSchemaVersion);
  settings.adaptive = flown;
  EXPECT_EQ(store->settings(), settings);
  EXPECT_TRUE(store->problems().empty()) << store->problem_summary();
  EXPECT_EQ(describe(store->settings()),
            "adaptive (cell_switch 0.01, change_hazard_mission 0.002, local_change_hazard 0, "
            "change_prior_count 1e+15)");
}

// A version-5 store keeps the adaptive settings it recorded and gains change_prior_count 1e15
// (its hazard was never learnt), with a settings checksum over the new column.
TEST(Store, MigratesAVersion5AdaptiveStoreKeepingItsSettings) {
  TempDir dir;
  const auto path = dir.file("v5.db");
  Settings settings;
  settings.policy = policies::PolicyKind::adaptive;
  settings.adaptive.cell_switch = 0.05;
  settings.adaptive.change_hazard_visit = 0.003;
  {
    SQLite::Database db(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    schema::migrate(db, 5, settings);
    ASSERT_EQ(schema::user_version(db), 5);
    ASSERT_FALSE(db.execAndGet("SELECT count(*) FROM pragma_table_info('settings') WHERE "
                               "name = 'change_prior_count'")
                     .getInt());
    EXPECT_EQ(db.execAndGet("SELECT cell_switch FROM settings").getDouble(), 0.05);
  }
  OpenOptions read_only;
  read_only.mode = OpenMode::read_only;
  {
    auto old = Store::open(path, read_only);
    ASSERT_TRUE(old) << old.error().message;
    EXPECT_EQ(old->schema_version(), 5);
    EXPECT_TRUE(old->problems().empty()) << old->problem_summary();
    EXPECT_EQ(old->settings().adaptive.change_prior_count, 1e15);
  }
  auto store = Store::open(path);
  ASSERT_TRUE(store) << store.error().message;
  EXPECT_EQ(store->schema_version(), kSchemaVersion);
  EXPECT_TRUE(store->problems().empty()) << store->problem_summary();
  EXPECT_EQ(store->settings().adaptive.cell_switch, 0.05);
  EXPECT_EQ(store->settings().adaptive.change_hazard_visit, 0.003);
  EXPECT_EQ(store->settings().adaptive.change_hazard_mission, 0.004);  // as created in v5
  EXPECT_EQ(store->settings().adaptive.change_prior_count, 1e15);
  store = Error{ErrorCode::invalid_input, "closed"};
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    raw.exec("UPDATE settings SET change_prior_count = 30");
  }
  // The checksum covers the new column: an edit behind the store's back is a problem.
  OpenOptions check;
  check.mode = OpenMode::read_only;
  auto edited = Store::open(path, check);
  ASSERT_TRUE(edited) << edited.error().message;
  EXPECT_FALSE(edited->problems().empty());
}

// A version-7 store keeps its settings and gains the local changes' columns: hazard 0 (its
// change chain knew only global changes, so its decisions stay as they were) and the declared
// persistence; the settings checksum covers both.
TEST(Store, MigratesAVersion7AdaptiveStoreWithoutLocalChanges) {
  TempDir dir;
  const auto path = dir.file("v7.db");
  Settings settings;
  settings.policy = policies::PolicyKind::adaptive;
  settings.adaptive.change_prior_count = 7;
  {
    SQLite::Database db(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    schema::migrate(db, 7, settings);
    ASSERT_EQ(schema::user_version(db), 7);
    ASSERT_FALSE(db.execAndGet("SELECT count(*) FROM pragma_table_info('settings') WHERE "
                               "name = 'local_change_hazard'")
                     .getInt());
  }
  OpenOptions read_only;
  read_only.mode = OpenMode::read_only;
  {
    auto old = Store::open(path, read_only);
    ASSERT_TRUE(old) << old.error().message;
    EXPECT_EQ(old->schema_version(), 7);
    EXPECT_TRUE(old->problems().empty()) << old->problem_summary();
    EXPECT_EQ(old->settings().adaptive.local_change_hazard, 0);
    EXPECT_EQ(old->settings().adaptive.change_prior_count, 7);
  }
  auto store = Store::open(path);
  ASSERT_TRUE(store) << store.error().message;
  EXPECT_EQ(store->schema_version(), kSchemaVersion);
  EXPECT_TRUE(store->problems().empty()) << store->problem_summary();
  EXPECT_EQ(store->settings().adaptive.change_prior_count, 7);
  EXPECT_EQ(store->settings().adaptive.local_change_hazard, 0);
  EXPECT_EQ(store->settings().adaptive.local_change_persistence,
            policies::AdaptiveConfig{}.local_change_persistence);
  store = Error{ErrorCode::invalid_input, "closed"};
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    raw.exec("UPDATE settings SET local_change_hazard = 0.001");
  }
  OpenOptions check;
  check.mode = OpenMode::read_only;
  auto edited = Store::open(path, check);
  ASSERT_TRUE(edited) << edited.error().message;
  EXPECT_FALSE(edited->problems().empty());
}

TEST(Store, RefusesANewerSchemaWithoutTouchingIt) {
  TempDir dir;
  const auto path = dir.file("new.db");
  ASSERT_TRUE(Store::open(path));
  {
    SQLite::Database db(path, SQLite::OPEN_READWRITE);
    db.exec(fmt::format("PRAGMA user_version = {}", kSchemaVersion + 1));
  }
  const auto bytes = file_bytes(path);
  for (const auto mode : {OpenMode::create_if_missing, OpenMode::read_only}) {
    OpenOptions options;
    options.mode = mode;
    auto store = Store::open(path, options);
    ASSERT_FALSE(store);
    EXPECT_NE(
        store.error().message.find(fmt::format("schema version {} is newer", kSchemaVersion + 1)),
        std::string::npos)
        << store.error().message;
    EXPECT_EQ(store.error().code, ErrorCode::store_newer);
    EXPECT_EQ(file_bytes(path), bytes);
  }
}

TEST(Store, RefusesFilesThatAreNotStoresAndNeverOverwritesThem) {
  TempDir dir;
  const auto garbage = dir.file("garbage.db");
  {
    std::ofstream out(garbage, std::ios::binary);
    for (int i = 0; i < 5000; ++i) out << "this is not a database " << i << "\n";
  }
  const auto foreign = dir.file("foreign.db");
  {
    SQLite::Database db(foreign, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    db.exec("CREATE TABLE t (x); INSERT INTO t VALUES (1)");
  }
  for (const auto& [path, what, code] :
       {std::tuple{garbage, std::string("not a SQLite database"), ErrorCode::store_corrupt},
        std::tuple{foreign, std::string("not a staygo store"), ErrorCode::store_foreign}}) {
    const auto bytes = file_bytes(path);
    auto store = Store::open(path);
    ASSERT_FALSE(store) << path;
    EXPECT_NE(store.error().message.find(what), std::string::npos) << store.error().message;
    EXPECT_NE(store.error().message.find(path), std::string::npos);
    EXPECT_EQ(store.error().code, code) << to_string(store.error().code);
    EXPECT_EQ(file_bytes(path), bytes);
  }
}

TEST(Store, ReportsACorruptStoreAndLeavesItAlone) {
  TempDir dir;
  const auto path = dir.file("corrupt.db");
  {
    auto store = Store::open(path);
    ASSERT_TRUE(store);
    for (int d = 0; d < 30; ++d)
      ASSERT_TRUE(store->insert_mission(make_mission(d, 8 * 3600.0, 50, d)));
  }
  {
    // Fold the WAL into the main file, then scribble over the middle of it.
    SQLite::Database db(path, SQLite::OPEN_READWRITE);
    db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  auto bytes = file_bytes(path);
  ASSERT_GT(bytes.size(), 5u * 4096u);
  for (std::size_t i = 2 * 4096 + 100; i < 4 * 4096; ++i) bytes[i] = static_cast<char>(i * 7);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  auto store = Store::open(path);
  ASSERT_FALSE(store);
  EXPECT_NE(store.error().message.find("corrupt"), std::string::npos) << store.error().message;
  // A caller tells corrupt from locked by the code, not the text.
  EXPECT_EQ(store.error().code, ErrorCode::store_corrupt) << to_string(store.error().code);
  EXPECT_EQ(file_bytes(path), bytes);
}

TEST(Store, ALockedStoreIsWaitedForThenReported) {
  TempDir dir;
  const auto path = dir.file("locked.db");
  ASSERT_TRUE(Store::open(path));
  SQLite::Database holder(path, SQLite::OPEN_READWRITE);
  holder.exec("BEGIN IMMEDIATE");  // another writer holds the write lock
  OpenOptions options;
  options.busy_timeout_ms = 50;
  auto store = Store::open(path, options);
  ASSERT_TRUE(store) << store.error().message;  // reading is not blocked (WAL)
  EXPECT_TRUE(store->missions());
  auto r = store->insert_mission(make_mission(0, 8 * 3600.0, 3, 0));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("locked by another process"), std::string::npos)
      << r.error().message;
  EXPECT_EQ(r.error().code, ErrorCode::store_locked) << to_string(r.error().code);
  holder.exec("ROLLBACK");
  EXPECT_TRUE(store->insert_mission(make_mission(0, 8 * 3600.0, 3, 0)));
}

TEST(Store, MustExistDoesNotCreate) {
  TempDir dir;
  OpenOptions options;
  options.mode = OpenMode::must_exist;
  auto store = Store::open(dir.file("none.db"), options);
  ASSERT_FALSE(store);
  EXPECT_NE(store.error().message.find("no such store"), std::string::npos);
  EXPECT_EQ(store.error().code, ErrorCode::not_found);
  EXPECT_FALSE(std::filesystem::exists(dir.file("none.db")));
}

TEST(Store, RejectsBadSettingsForANewStore) {
  TempDir dir;
  OpenOptions options;
  options.settings_for_new.memory = 0;
  auto store = Store::open(dir.file("s.db"), options);
  ASSERT_FALSE(store);
  EXPECT_EQ(store.error().message,
            dir.file("s.db") + ": settings: memory: 0 is outside 1..1000000 or inf entries");
  EXPECT_FALSE(std::filesystem::exists(dir.file("s.db")));
}

TEST(Store, RefusesStoredSettingsOutsideTheirDeclarations) {
  TempDir dir;
  const auto path = dir.file("edited.db");
  ASSERT_TRUE(Store::open(path));
  for (const auto& [edit, message] : std::vector<std::pair<std::string, std::string>>{
           {"UPDATE settings SET memory_h = 0", "memory: 0 is outside 1..1000000 or inf entries"},
           {"UPDATE settings SET regressor = 'tre'",
            "regressor: 'tre' is not one of linear | tree | bayes (did you mean 'tree'?)"},
           {"UPDATE settings SET op_time_s = -5", "op_time_s: -5 is outside [0, 86400] s"},
           {"UPDATE settings SET memory_h = 2.5",
            "memory: 2.5 is not a whole number (expected 1..1000000 or inf entries)"}}) {
    {
      SQLite::Database db(path, SQLite::OPEN_READWRITE);
      db.exec("UPDATE settings SET regressor = 'tree', memory_h = 12, op_time_s = 1800");
      db.exec(edit);
    }
    // Refused for writing, with the declaration's words; read-only, it is a problem of meaning.
    auto store = Store::open(path);
    ASSERT_FALSE(store) << edit;
    EXPECT_EQ(store.error().code, ErrorCode::store_corrupt) << edit;
    EXPECT_NE(store.error().message.find(path + ": 2 problems (settings: " + message + "; ...)"),
              std::string::npos)
        << store.error().message;
    OpenOptions read_only;
    read_only.mode = OpenMode::read_only;
    auto read = Store::open(path, read_only);
    ASSERT_TRUE(read) << read.error().message;
    ASSERT_EQ(read->problems().size(), 2u) << edit;
    EXPECT_EQ(read->problems()[0].message(), "settings: " + message);
    EXPECT_EQ(read->problems()[1].message(),
              "settings: they do not match their checksum (changed outside staygo)");
  }
}

}  // namespace
}  // namespace staygo::storage

namespace staygo::storage {
namespace {

TEST(Store, IntegrityCheckFindsAHalfMission) {
  testing::fixtures::TempDir dir;
  const auto path = dir.file("half.db");
  auto store = Store::open(path);
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->insert_mission(testing::fixtures::make_mission(0, 8 * 3600.0, 5, 1)));
  EXPECT_TRUE(store->integrity_check());
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    raw.exec("DELETE FROM visits WHERE poi = 5");
  }
  auto check = store->integrity_check();
  ASSERT_FALSE(check);
  EXPECT_NE(check.error().message.find("has 4 of its 5 visits"), std::string::npos)
      << check.error().message;
}

}  // namespace
}  // namespace staygo::storage
