// Abandoned missions (schema version 7): the missions `fly` ended without completing, kept with
// their code, reason and results so far. Round trip, the refusals that leave the store unchanged,
// a checksum that sees a byte changed behind the store's back, `history` (text and JSON),
// `history --check` and `repair`; a version-6 store read read-only and migrated keeping
// everything.
#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "storage/rows.hpp"
#include "storage/schema.hpp"
#include "storage/store.hpp"
#include "store_fixtures.hpp"

namespace staygo::storage {
namespace {

using testing::fixtures::file_bytes;
using testing::fixtures::make_mission;
using testing::fixtures::staygo;
using testing::fixtures::TempDir;

// A gain no other value in the store shares, so its 8 bytes can be found in the file.
constexpr double kAbandonedGainS = 23.987654321098765;

// The first `visits` visits of a 6-POI mission of day `day`, ended by the pilot.
AbandonedMission abandoned_of(int day, std::size_t visits, std::uint64_t seed) {
  const auto whole = make_mission(day, 9 * 3600.0, 6, seed);
  AbandonedMission a;
  a.plan_name = whole.plan_name;
  a.fingerprint = whole.fingerprint;
  a.day = day;
  a.stream = 0x8000000000000003ULL;
  a.start_clock_s = whole.start_clock_s;
  a.visits.assign(whole.visits.begin(), whole.visits.begin() + static_cast<long>(visits));
  a.end_clock_s = (a.visits.empty() ? a.start_clock_s : a.visits.back().clock_s) + 12.5;
  a.poi_count = 6;
  a.code = ErrorCode::pilot_override;
  a.reason =
      "the vehicle left GUIDED (now mode 5 LOITER, set by the pilot or another GCS) at vehicle "
      "time 41.3 s";
  return a;
}

void expect_same(const AbandonedMission& got, const AbandonedMission& want) {
  EXPECT_EQ(got.plan_name, want.plan_name);
  EXPECT_EQ(got.fingerprint, want.fingerprint);
  EXPECT_EQ(got.day, want.day);
  EXPECT_EQ(got.stream, want.stream);
  EXPECT_EQ(got.start_clock_s, want.start_clock_s);
  EXPECT_EQ(got.end_clock_s, want.end_clock_s);
  EXPECT_EQ(got.poi_count, want.poi_count);
  EXPECT_EQ(got.code, want.code);
  EXPECT_EQ(got.reason, want.reason);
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

TEST(AbandonedMissions, RoundTripApartFromTheMissions) {
  TempDir dir;
  const auto path = dir.file("a.db");
  auto store = Store::open(path);
  ASSERT_TRUE(store) << store.error().message;
  ASSERT_TRUE(store->insert_mission(make_mission(0, 8 * 3600.0, 6, 1)));
  const auto missions_before = store->missions();
  ASSERT_TRUE(missions_before);
  const auto a1 = abandoned_of(1, 2, 5);
  auto a2 = abandoned_of(1, 0, 6);  // the same day flown again, ended before POI 1
  a2.code = ErrorCode::link_lost;
  a2.reason = "link lost: no HEARTBEAT from the vehicle for 5.0 s";
  auto id1 = store->insert_abandoned(a1);
  ASSERT_TRUE(id1) << id1.error().message;
  auto id2 = store->insert_abandoned(a2);
  ASSERT_TRUE(id2) << id2.error().message;
  EXPECT_EQ(*id1, 1);
  EXPECT_EQ(*id2, 2);
  store = Error{ErrorCode::invalid_input, "closed"};

  OpenOptions read_only;
  read_only.mode = OpenMode::read_only;
  auto reopened = Store::open(path, read_only);
  ASSERT_TRUE(reopened) << reopened.error().message;
  EXPECT_TRUE(reopened->problems().empty()) << reopened->problem_summary();
  auto listed = reopened->abandoned_missions();
  ASSERT_TRUE(listed);
  ASSERT_EQ(listed->size(), 2u);
  expect_same((*listed)[0], a1);
  expect_same((*listed)[1], a2);
  EXPECT_EQ((*listed)[0].id, 1);
  // The missions the policy replays are exactly those before.
  auto missions = reopened->missions();
  ASSERT_TRUE(missions);
  ASSERT_EQ(missions->size(), missions_before->size());
  EXPECT_EQ(*reopened->mission_count(), 1);
  EXPECT_TRUE(reopened->integrity_check());
}

TEST(AbandonedMissions, BadOnesAreRefusedAndLeaveTheStoreUnchanged) {
  TempDir dir;
  const auto path = dir.file("a.db");
  auto store = Store::open(path);
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->insert_mission(make_mission(0, 8 * 3600.0, 6, 1)));
  const auto before = store->dump();
  ASSERT_TRUE(before);
  std::vector<std::pair<std::string, AbandonedMission>> bad;
  auto skipped = abandoned_of(1, 3, 2);
  skipped.visits[1].poi = 4;
  bad.emplace_back("visit 2 is at POI 4", skipped);
  auto too_many = abandoned_of(1, 3, 2);
  too_many.poi_count = 2;
  bad.emplace_back("it has 3 visits but its plan has 2 POIs", too_many);
  auto no_reason = abandoned_of(1, 1, 2);
  no_reason.reason.clear();
  bad.emplace_back("no reason", no_reason);
  auto two_lines = abandoned_of(1, 1, 2);
  two_lines.reason = "first\nsecond";
  bad.emplace_back("not one line", two_lines);
  auto early_end = abandoned_of(1, 2, 2);
  early_end.end_clock_s = early_end.visits.back().clock_s - 1;
  bad.emplace_back("before the last visit", early_end);
  auto other_plan = abandoned_of(1, 2, 2);
  other_plan.fingerprint = "another";
  bad.emplace_back("but the store holds plan", other_plan);
  auto other_size = abandoned_of(1, 2, 2);
  other_size.poi_count = 7;
  bad.emplace_back("its plan has 7 POIs but the store's has 6", other_size);
  for (const auto& [what, mission] : bad) {
    auto r = store->insert_abandoned(mission);
    ASSERT_FALSE(r) << what;
    EXPECT_NE(r.error().message.find(what), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("nothing recorded"), std::string::npos);
  }
  EXPECT_EQ(*store->dump(), *before);
  OpenOptions read_only;
  read_only.mode = OpenMode::read_only;
  auto reader = Store::open(path, read_only);
  ASSERT_TRUE(reader);
  auto r = reader->insert_abandoned(abandoned_of(1, 2, 2));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("opened read-only"), std::string::npos);
  EXPECT_TRUE(store->insert_abandoned(abandoned_of(1, 2, 2)));
  EXPECT_NE(*store->dump(), *before);
}

// Flips the last byte of the big-endian IEEE double `value` where it occurs in the file (once).
void flip_abandoned_double(const std::string& path, double value) {
  unsigned char be[8];
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, 8);
  for (int i = 0; i < 8; ++i) be[i] = static_cast<unsigned char>(bits >> (56 - 8 * i));
  std::string bytes = file_bytes(path);
  const std::string needle(reinterpret_cast<const char*>(be), 8);
  const auto at = bytes.find(needle);
  ASSERT_NE(at, std::string::npos) << "the value is not in the file";
  ASSERT_EQ(bytes.find(needle, at + 1), std::string::npos);
  bytes[at + 7] = static_cast<char>(bytes[at + 7] ^ 0x01);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// `history` lists them after the missions, with code and reason; the checksum covers them; a
// changed one is a problem `history --check` names and `repair` drops, leaving the rest.
TEST(AbandonedMissions, HistoryListsThemAndTheChecksumCoversThem) {
  TempDir dir;
  const auto path = dir.file("a.db");
  {
    auto store = Store::open(path);
    ASSERT_TRUE(store);
    ASSERT_TRUE(store->insert_mission(make_mission(0, 8 * 3600.0, 6, 1)));
    ASSERT_TRUE(store->insert_mission(make_mission(1, 8 * 3600.0, 6, 2)));
    ASSERT_TRUE(store->insert_abandoned(abandoned_of(2, 2, 3)));
    auto marked = abandoned_of(2, 3, 4);
    marked.code = ErrorCode::vehicle_refused;
    marked.reason = "the vehicle disarmed in flight";
    marked.visits[2].gain_s = kAbandonedGainS;
    ASSERT_TRUE(store->insert_abandoned(marked));
  }
  auto r = staygo(dir, fmt::format("history --db '{}'", path));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(fmt::format("{}: 2 abandoned missions", path)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2/6"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pilot_override"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the vehicle left GUIDED (now mode 5 LOITER"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vehicle_refused"), std::string::npos) << r.out;
  r = staygo(dir, fmt::format("history --json --db '{}'", path));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = nlohmann::json::parse(r.out);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0]["status"], "complete");
  EXPECT_EQ(rows[1]["status"], "complete");
  EXPECT_EQ(rows[2]["status"], "abandoned");
  EXPECT_EQ(rows[2]["code"], "pilot_override");
  EXPECT_EQ(rows[2]["visits"], 2);
  EXPECT_EQ(rows[2]["poi_count"], 6);
  EXPECT_EQ(rows[2]["day"], 2);
  EXPECT_EQ(rows[2]["start"], "09:00:00.000");
  EXPECT_EQ(rows[2]["start_hour"], 9);
  EXPECT_EQ(rows[3]["code"], "vehicle_refused");
  EXPECT_EQ(rows[3]["reason"], "the vehicle disarmed in flight");
  r = staygo(dir, fmt::format("history --check --db '{}'", path));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out, fmt::format("{}: 2 missions, 2 abandoned, no problems\n", path));

  flip_abandoned_double(path, kAbandonedGainS);
  {
    SQLite::Database raw(path, SQLite::OPEN_READONLY);
    ASSERT_EQ(raw.execAndGet("PRAGMA quick_check").getString(), "ok");  // SQLite sees nothing
  }
  r = staygo(dir, fmt::format("history --check --db '{}'", path));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_EQ(line_count(r.out), 1u) << r.out;
  EXPECT_NE(r.out.find(fmt::format("{}: abandoned mission 2 (day 2 starting 09:00:00): its row "
                                   "or visits do not match its checksum",
                                   path)),
            std::string::npos)
      << r.out;
  r = staygo(dir, fmt::format("history --check --json --db '{}'", path));
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["problems"].size(), 1u);
  EXPECT_EQ(j["problems"][0]["mission"], 2);
  EXPECT_EQ(j["problems"][0]["abandoned"], true);
  EXPECT_FALSE(Store::open(path));  // refused for writing
  r = staygo(dir, fmt::format("repair --db '{}'", path));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("dropped abandoned mission 2 (day 2"), std::string::npos) << r.out;
  auto repaired = Store::open(path);
  ASSERT_TRUE(repaired) << repaired.error().message;
  EXPECT_EQ(*repaired->mission_count(), 2);
  auto left = repaired->abandoned_missions();
  ASSERT_TRUE(left);
  ASSERT_EQ(left->size(), 1u);
  expect_same(left->front(), abandoned_of(2, 2, 3));
}

// A version-6 store (the build before abandoned missions) reads read-only as it is, byte for
// byte untouched, and migrates keeping every mission and its checksum; the new table is
// checksummed from the first abandoned mission on.
TEST(AbandonedMissions, AVersion6StoreReadsAndMigratesKeepingEverything) {
  TempDir dir;
  const auto path = dir.file("v6.db");
  Settings settings;
  settings.memory = 9;
  std::vector<MissionRecord> missions{make_mission(0, 8 * 3600.0, 6, 11),
                                      make_mission(1, 8 * 3600.0, 6, 12)};
  {
    // The version-6 code path: the schema as that build made it, rows as it wrote them.
    SQLite::Database db(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    schema::migrate(db, 6, settings);
    ASSERT_EQ(schema::user_version(db), 6);
    ASSERT_FALSE(
        db.execAndGet("SELECT count(*) FROM sqlite_master WHERE name = 'abandoned_missions'")
            .getInt());
    for (std::size_t k = 0; k < missions.size(); ++k) {
      const auto& m = missions[k];
      const auto id = static_cast<std::int64_t>(k + 1);
      const std::string recorded_at = "2026-01-0" + std::to_string(k + 1) + "T00:00:00Z";
      SQLite::Statement insert(db,
                               "INSERT INTO missions (id, plan_name, fingerprint, day, "
                               "start_clock_s, end_clock_s, daily_penalty_s, reset, recorded_at, "
                               "visit_count, stream, checksum) VALUES (?, ?, ?, ?, ?, ?, ?, 0, "
                               "?, ?, 0, ?)");
      insert.bind(1, id);
      insert.bind(2, m.plan_name);
      insert.bind(3, m.fingerprint);
      insert.bind(4, m.day);
      insert.bind(5, m.start_clock_s);
      insert.bind(6, m.end_clock_s);
      insert.bind(7, m.daily_penalty_s);
      insert.bind(8, recorded_at);
      insert.bind(9, static_cast<std::int64_t>(m.visits.size()));
      insert.bind(10, static_cast<std::int64_t>(rows::checksum(rows::row_of(m, id, recorded_at))));
      insert.exec();
      for (const auto& v : m.visits)
        db.exec(fmt::format("INSERT INTO visits VALUES ({}, {}, {}, {}, '{}', {}, {}, {})", id,
                            v.poi, v.clock_s, v.hour,
                            v.decision == policies::Decision::go ? "go" : "wait", v.event ? 1 : 0,
                            v.gain_s, v.penalty_s));
    }
  }
  const auto bytes = file_bytes(path);
  OpenOptions read_only;
  read_only.mode = OpenMode::read_only;
  std::vector<MissionRecord> read_v6;
  {
    auto old = Store::open(path, read_only);
    ASSERT_TRUE(old) << old.error().message;
    EXPECT_EQ(old->schema_version(), 6);
    EXPECT_TRUE(old->problems().empty()) << old->problem_summary();
    auto abandoned = old->abandoned_missions();
    ASSERT_TRUE(abandoned) << abandoned.error().message;
    EXPECT_TRUE(abandoned->empty());
    read_v6 = *old->missions();
    ASSERT_EQ(read_v6.size(), 2u);
    auto refused = old->insert_abandoned(abandoned_of(2, 1, 1));
    ASSERT_FALSE(refused);
  }
  EXPECT_EQ(file_bytes(path), bytes);
  auto r = staygo(dir, fmt::format("history --db '{}'", path));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find("abandoned"), std::string::npos) << r.out;
  EXPECT_EQ(file_bytes(path), bytes);

  std::string checksums_v6;
  {
    SQLite::Database raw(path, SQLite::OPEN_READONLY);
    SQLite::Statement q(raw, "SELECT id, checksum FROM missions ORDER BY id");
    while (q.executeStep())
      checksums_v6 += fmt::format("{}:{};", q.getColumn(0).getInt64(), q.getColumn(1).getInt64());
  }
  {
    auto store = Store::open(path);
    ASSERT_TRUE(store) << store.error().message;
    EXPECT_EQ(store->schema_version(), kSchemaVersion);
    EXPECT_TRUE(store->problems().empty()) << store->problem_summary();
    EXPECT_EQ(store->settings().memory, std::optional<int>(9));
    const auto migrated = *store->missions();
    ASSERT_EQ(migrated.size(), read_v6.size());
    for (std::size_t k = 0; k < migrated.size(); ++k) {
      EXPECT_EQ(migrated[k].id, read_v6[k].id);
      EXPECT_EQ(migrated[k].recorded_at, read_v6[k].recorded_at);
      EXPECT_EQ(migrated[k].end_clock_s, read_v6[k].end_clock_s);
      ASSERT_EQ(migrated[k].visits.size(), read_v6[k].visits.size());
      for (std::size_t i = 0; i < migrated[k].visits.size(); ++i) {
        EXPECT_EQ(migrated[k].visits[i].clock_s, read_v6[k].visits[i].clock_s);
        EXPECT_EQ(migrated[k].visits[i].event, read_v6[k].visits[i].event);
        EXPECT_EQ(migrated[k].visits[i].decision, read_v6[k].visits[i].decision);
      }
    }
    ASSERT_TRUE(store->insert_abandoned(abandoned_of(2, 1, 1)));
  }
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    std::string checksums_v7;
    SQLite::Statement q(raw, "SELECT id, checksum FROM missions ORDER BY id");
    while (q.executeStep())
      checksums_v7 += fmt::format("{}:{};", q.getColumn(0).getInt64(), q.getColumn(1).getInt64());
    EXPECT_EQ(checksums_v7, checksums_v6);
    EXPECT_FALSE(raw.execAndGet("SELECT checksum FROM abandoned_missions").isNull());
    raw.exec("UPDATE abandoned_missions SET code = 'link_lost'");  // behind the store's back
  }
  auto edited = Store::open(path, read_only);
  ASSERT_TRUE(edited) << edited.error().message;
  ASSERT_EQ(edited->problems().size(), 1u);
  EXPECT_TRUE(edited->problems()[0].abandoned);
  EXPECT_NE(edited->problems()[0].what.find("checksum"), std::string::npos);
}

}  // namespace
}  // namespace staygo::storage
