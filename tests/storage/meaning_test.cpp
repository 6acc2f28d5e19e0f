// The store checks its meaning on open: crafted stores (a half mission, a visit outside the
// plan, a wrong visit count, a byte flipped inside a page, settings out of range) are
// reported by `history --check` (one line per problem, exit 1), refused for writing, and
// repaired by `repair`, after which the remaining experience replays exactly as a store that
// only ever held those missions. Read-only commands leave any file byte-identical. A
// schema-2 store made by the previous code migrates to the current schema with its checksums.
#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "advisor/advisor.hpp"
#include "learning/experience_memory.hpp"
#include "storage/schema.hpp"
#include "storage/store.hpp"
#include "store_fixtures.hpp"

namespace staygo::storage {
namespace {

using testing::fixtures::file_bytes;
using testing::fixtures::make_mission;
using testing::fixtures::Run;
using testing::fixtures::staygo;
using testing::fixtures::TempDir;

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// A penalty no other value in the store shares, so its 8 bytes can be found in the file.
constexpr double kMarkedPenaltyS = 17.123456789012345;

// Six missions of 5 POIs; mission 5 carries kMarkedPenaltyS at its POI 3.
std::vector<MissionRecord> six_missions() {
  std::vector<MissionRecord> out;
  for (int day = 0; day < 6; ++day) {
    auto m = make_mission(day, 8 * 3600.0, 5, 100 + static_cast<std::uint64_t>(day));
    if (day == 4) m.visits[2].penalty_s = kMarkedPenaltyS;
    out.push_back(m);
  }
  return out;
}

void fill(const std::string& path, const std::vector<MissionRecord>& missions) {
  auto store = Store::open(path);
  ASSERT_TRUE(store) << store.error().message;
  for (const auto& m : missions) ASSERT_TRUE(store->insert_mission(m));
}

// Flips the last byte of the big-endian IEEE double `value` where it occurs in the file (once).
void flip_double_in_file(const std::string& path, double value) {
  unsigned char be[8];
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, 8);
  for (int i = 0; i < 8; ++i) be[i] = static_cast<unsigned char>(bits >> (56 - 8 * i));
  std::string bytes = file_bytes(path);
  const auto at = bytes.find(std::string(reinterpret_cast<const char*>(be), 8));
  ASSERT_NE(at, std::string::npos) << "the value is not in the file";
  ASSERT_EQ(bytes.find(std::string(reinterpret_cast<const char*>(be), 8), at + 1),
            std::string::npos);
  bytes[at + 7] = static_cast<char>(bytes[at + 7] ^ 0x01);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::vector<learning::Entry> experience_of(const std::string& path) {
  OpenOptions options;
  options.mode = OpenMode::read_only;
  auto advisor = advisor::Advisor::open(path, options);
  if (!advisor) ADD_FAILURE() << advisor.error().message;
  return advisor ? advisor->experience() : std::vector<learning::Entry>{};
}

TEST(StoreMeaning, ACraftedStoreIsReportedRefusedAndRepaired) {
  TempDir dir;
  const auto path = dir.file("crafted.db");
  const auto missions = six_missions();
  fill(path, missions);
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    raw.exec("DELETE FROM visits WHERE mission_id = 2 AND poi > 2");         // half mission
    raw.exec("UPDATE visits SET poi = 9 WHERE mission_id = 3 AND poi = 5");  // outside plan
    raw.exec("UPDATE missions SET visit_count = 4 WHERE id = 4");            // wrong count
  }
  flip_double_in_file(path, kMarkedPenaltyS);  // mission 5: a penalty silently changed
  {
    SQLite::Database raw(path, SQLite::OPEN_READONLY);
    ASSERT_EQ(raw.execAndGet("PRAGMA quick_check").getString(), "ok");  // SQLite sees nothing
    EXPECT_NE(
        raw.execAndGet("SELECT penalty_s FROM visits WHERE mission_id = 5 AND poi = 3").getDouble(),
        kMarkedPenaltyS);
  }
  const auto before = file_bytes(path);

  // Read-only: opens, lists the problems, never writes.
  OpenOptions read_only;
  read_only.mode = OpenMode::read_only;
  auto store = Store::open(path, read_only);
  ASSERT_TRUE(store) << store.error().message;
  std::set<std::int64_t> bad;
  for (const auto& p : store->problems()) {
    ASSERT_TRUE(p.mission) << p.message();
    bad.insert(*p.mission);
  }
  EXPECT_EQ(bad, (std::set<std::int64_t>{2, 3, 4, 5}));
  const auto has = [&](std::int64_t id, const std::string& text) {
    return std::any_of(store->problems().begin(), store->problems().end(), [&](const Problem& p) {
      return p.mission == id && p.what.find(text) != std::string::npos;
    });
  };
  EXPECT_TRUE(has(2, "has 2 of its 5 visits"));
  EXPECT_TRUE(has(3, "a visit at POI 9 is outside the plan (POIs 1..5)"));
  EXPECT_TRUE(has(4, "has 5 of its 4 visits"));
  EXPECT_TRUE(has(5, "do not match its checksum"));
  // Only the checksum could see mission 5: its values are all in range.
  EXPECT_EQ(std::count_if(store->problems().begin(), store->problems().end(),
                          [](const Problem& p) { return p.mission == 5; }),
            1);
  const auto problem_count = store->problems().size();
  store = Error{ErrorCode::invalid_input, "closed"};

  // Refused for writing, by the store and by every writing command.
  auto writable = Store::open(path);
  ASSERT_FALSE(writable);
  EXPECT_NE(writable.error().message.find("refused for writing"), std::string::npos);
  EXPECT_NE(writable.error().message.find("staygo repair --db"), std::string::npos);
  EXPECT_FALSE(advisor::Advisor::open(path, read_only));  // nor replayed
  auto r = staygo(dir, fmt::format("run --policy learned --db '{}' --plan paper --traces 0-0 "
                                   "--csv '{}'",
                                   path, dir.file("run.csv")));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_EQ(file_bytes(path), before);

  // history --check: one line per problem, exit 1, file untouched.
  r = staygo(dir, fmt::format("history --check --db '{}'", path));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(lines(r.out), problem_count) << r.out;
  for (const auto id : {2, 3, 4, 5})
    EXPECT_NE(r.out.find(fmt::format("{}: mission {} (day {}", path, id, id - 1)),
              std::string::npos)
        << r.out;
  EXPECT_EQ(r.out.find("mission 1 "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("mission 6 "), std::string::npos) << r.out;
  r = staygo(dir, fmt::format("history --check --json --db '{}'", path));
  EXPECT_EQ(r.status, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["clean"], false);
  EXPECT_EQ(j["problems"].size(), problem_count);
  EXPECT_EQ(file_bytes(path), before);

  // repair: drops exactly the four, says so, and the store is clean.
  r = staygo(dir, fmt::format("repair --db '{}'", path));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(lines(r.out), 5u) << r.out;  // four dropped, one summary
  for (const auto id : {2, 3, 4, 5})
    EXPECT_NE(r.out.find(fmt::format("dropped mission {} (day {}", id, id - 1)), std::string::npos)
        << r.out;
  EXPECT_NE(r.out.find("2 missions left"), std::string::npos) << r.out;
  r = staygo(dir, fmt::format("history --check --db '{}'", path));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("2 missions, no problems"), std::string::npos) << r.out;

  // The experience that remains replays as a store that only ever held missions 1 and 6.
  const auto reference = dir.file("reference.db");
  fill(reference, {missions[0], missions[5]});
  const auto repaired = experience_of(path);
  const auto want = experience_of(reference);
  ASSERT_EQ(repaired.size(), want.size());
  ASSERT_EQ(repaired.size(), 10u);
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(repaired[i].poi, want[i].poi);
    EXPECT_EQ(repaired[i].hour, want[i].hour);
    EXPECT_EQ(repaired[i].event, want[i].event);
  }
  // And it is writable again.
  auto again = Store::open(path);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_TRUE(again->insert_mission(make_mission(7, 8 * 3600.0, 5, 7)));
  EXPECT_TRUE(again->integrity_check());
}

TEST(StoreMeaning, SettingsOutOfRangeAreReportedAndCannotBeRepairedByDropping) {
  TempDir dir;
  const auto path = dir.file("settings.db");
  fill(path, {make_mission(0, 8 * 3600.0, 3, 1)});
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    raw.exec("UPDATE settings SET memory_h = 0");
  }
  const auto before = file_bytes(path);
  auto r = staygo(dir, fmt::format("history --check --db '{}'", path));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("settings: memory: 0 is outside 1..1000000 or inf entries"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("settings: they do not match their checksum"), std::string::npos) << r.out;
  r = staygo(dir, fmt::format("repair --db '{}'", path));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot repair"), std::string::npos) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_EQ(file_bytes(path), before);
}

TEST(StoreMeaning, ASoundStoreChecksCleanAndRepairDropsNothing) {
  TempDir dir;
  const auto path = dir.file("sound.db");
  fill(path, six_missions());
  auto r = staygo(dir, fmt::format("history --check --db '{}'", path));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(r.out, fmt::format("{}: 6 missions, no problems\n", path));
  r = staygo(dir, fmt::format("repair --db '{}'", path));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("nothing dropped, 6 missions left"), std::string::npos) << r.out;
}

// Empty file, empty SQLite database, another program's database (also in WAL mode), a text
// file: every read-only command refuses it (exit 2, one line) and leaves it byte-identical,
// with no SQLite side file created. A real store: read, and its file byte-identical.
TEST(StoreMeaning, ReadOnlyCommandsLeaveEveryFileByteIdentical) {
  TempDir dir;
  std::vector<std::string> refused;
  refused.push_back(dir.file("empty.db"));
  std::ofstream(refused.back()).close();
  refused.push_back(dir.file("empty_sqlite.db"));
  {
    SQLite::Database db(refused.back(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    db.exec("CREATE TABLE t (x); DROP TABLE t;");
  }
  refused.push_back(dir.file("foreign.db"));
  {
    SQLite::Database db(refused.back(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    db.exec("CREATE TABLE songs (title TEXT); INSERT INTO songs VALUES ('Should I Stay');");
  }
  refused.push_back(dir.file("foreign_wal.db"));
  {
    SQLite::Database db(refused.back(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    db.exec("PRAGMA journal_mode = WAL; CREATE TABLE t (x); INSERT INTO t VALUES (1);");
  }
  refused.push_back(dir.file("text.db"));
  std::ofstream(refused.back()) << "poi,hour,event\n1,8,0\n";
  const auto store = dir.file("store.db");
  fill(store, six_missions());
  const auto v2 = dir.file("v2.db");
  {
    SQLite::Database db(v2, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    db.exec(file_bytes(std::string(STAYGO_SOURCE_DIR) + "/tests/storage/data/store_v2.sql"));
  }

  const auto commands = [&](const std::string& db) {
    return std::vector<std::string>{
        fmt::format("history --db '{}'", db), fmt::format("history --check --db '{}'", db),
        fmt::format("history --json --db '{}'", db),
        fmt::format("export --db '{}' --out '{}'", db, dir.file("out.csv")),
        fmt::format("advise --db '{}' --start 08:00", db)};
  };
  for (const auto& path : refused) {
    const auto before = file_bytes(path);
    for (const auto& command : commands(path)) {
      const auto r = staygo(dir, command);
      EXPECT_EQ(r.status, 2) << command << ": " << r.out << r.err;
      EXPECT_EQ(lines(r.err), 1u) << command << ": " << r.err;
      EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
      EXPECT_EQ(file_bytes(path), before) << command;
      EXPECT_FALSE(std::filesystem::exists(path + "-wal")) << command;
      EXPECT_FALSE(std::filesystem::exists(path + "-shm")) << command;
    }
  }
  for (const auto& path : {store, v2}) {
    const auto before = file_bytes(path);
    for (const auto& command : commands(path)) {
      if (path == store && command.find("advise") == 0) continue;  // another plan's store
      const auto r = staygo(dir, command);
      EXPECT_EQ(r.status, 0) << command << ": " << r.err;
      EXPECT_EQ(file_bytes(path), before) << command;
    }
  }
  // The schema-2 store was read, not migrated.
  SQLite::Database raw(v2, SQLite::OPEN_READONLY);
  EXPECT_EQ(schema::user_version(raw), 2);
}

TEST(StoreMeaning, AStoreMadeBySchema2MigratesWithItsChecksums) {
  TempDir dir;
  const auto v2 = dir.file("v2.db");
  {
    SQLite::Database db(v2, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    db.exec(file_bytes(std::string(STAYGO_SOURCE_DIR) + "/tests/storage/data/store_v2.sql"));
    ASSERT_EQ(schema::user_version(db), 2);
  }
  OpenOptions read_only;
  read_only.mode = OpenMode::read_only;
  auto old_store = Store::open(v2, read_only);
  ASSERT_TRUE(old_store) << old_store.error().message;
  EXPECT_EQ(old_store->schema_version(), 2);
  EXPECT_TRUE(old_store->problems().empty());
  const auto old_missions = *old_store->missions();
  const auto old_experience = experience_of(v2);
  old_store = Error{ErrorCode::invalid_input, "closed"};

  // The same campaign flown afresh by this build (a store that was always schema 3).
  const auto fresh = dir.file("fresh.db");
  auto r = staygo(dir, fmt::format("run --policy learned --db '{}' --traces 4-4 --days 0-5 "
                                   "--memory 3 --csv '{}'",
                                   fresh, dir.file("fresh.csv")));
  ASSERT_EQ(r.status, 0) << r.err;

  auto migrated = Store::open(v2);  // read-write: migrates
  ASSERT_TRUE(migrated) << migrated.error().message;
  EXPECT_EQ(migrated->schema_version(), kSchemaVersion);
  EXPECT_TRUE(migrated->problems().empty());
  EXPECT_TRUE(migrated->integrity_check());
  const auto missions = *migrated->missions();
  const auto fresh_missions = *Store::open(fresh, read_only)->missions();
  ASSERT_EQ(missions.size(), 6u);
  ASSERT_EQ(fresh_missions.size(), 6u);
  for (std::size_t k = 0; k < missions.size(); ++k) {
    for (const auto* other : {&old_missions[k], &fresh_missions[k]}) {
      EXPECT_EQ(missions[k].day, other->day);
      EXPECT_EQ(missions[k].start_clock_s, other->start_clock_s);
      EXPECT_EQ(missions[k].end_clock_s, other->end_clock_s);
      EXPECT_EQ(missions[k].daily_penalty_s, other->daily_penalty_s);
      EXPECT_EQ(missions[k].reset, other->reset);
      EXPECT_EQ(missions[k].stream, other->stream);
      ASSERT_EQ(missions[k].visits.size(), other->visits.size());
      for (std::size_t i = 0; i < missions[k].visits.size(); ++i) {
        EXPECT_EQ(missions[k].visits[i].clock_s, other->visits[i].clock_s);
        EXPECT_EQ(missions[k].visits[i].decision, other->visits[i].decision);
        EXPECT_EQ(missions[k].visits[i].event, other->visits[i].event);
        EXPECT_EQ(missions[k].visits[i].penalty_s, other->visits[i].penalty_s);
      }
    }
  }
  migrated = Error{ErrorCode::invalid_input, "closed"};
  const auto experience = experience_of(v2);
  ASSERT_EQ(experience.size(), old_experience.size());
  for (std::size_t i = 0; i < experience.size(); ++i) {
    EXPECT_EQ(experience[i].poi, old_experience[i].poi);
    EXPECT_EQ(experience[i].hour, old_experience[i].hour);
    EXPECT_EQ(experience[i].event, old_experience[i].event);
  }
  // The migration's checksums guard the old missions like new ones.
  {
    SQLite::Database raw(v2, SQLite::OPEN_READWRITE);
    raw.exec("UPDATE visits SET event = 1 - event WHERE mission_id = 3 AND poi = 7");
  }
  r = staygo(dir, fmt::format("history --check --db '{}'", v2));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("mission 3 (day 2 starting 08:00:00): its row or visits do not match"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace staygo::storage
