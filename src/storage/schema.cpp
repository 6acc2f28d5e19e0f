#include "storage/schema.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/core.h>

#include <stdexcept>
#include <variant>

#include "storage/rows.hpp"
#include "storage/store.hpp"

namespace staygo::storage::schema {

int user_version(SQLite::Database& db) { return db.execAndGet("PRAGMA user_version").getInt(); }

void migrate_to_v1(SQLite::Database& db) {
  db.exec(R"sql(
    CREATE TABLE settings (
      id        INTEGER PRIMARY KEY CHECK (id = 1),
      regressor TEXT NOT NULL,
      memory_h  INTEGER,               -- NULL: keep every entry (H = infinity)
      reset     TEXT NOT NULL,
      op_time_s REAL NOT NULL,
      seed      INTEGER NOT NULL
    );
    CREATE TABLE missions (
      id              INTEGER PRIMARY KEY,
      plan_name       TEXT NOT NULL,
      fingerprint     TEXT NOT NULL,
      day             INTEGER NOT NULL,
      start_clock_s   REAL NOT NULL,
      end_clock_s     REAL NOT NULL,
      daily_penalty_s REAL NOT NULL,
      reset           INTEGER NOT NULL CHECK (reset IN (0, 1)),
      recorded_at     TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
    );
    CREATE TABLE visits (
      mission_id INTEGER NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
      poi        INTEGER NOT NULL CHECK (poi >= 1),
      clock_s    REAL NOT NULL,
      hour       INTEGER NOT NULL CHECK (hour BETWEEN 0 AND 23),
      decision   TEXT NOT NULL CHECK (decision IN ('wait', 'go')),
      event      INTEGER NOT NULL CHECK (event IN (0, 1)),
      gain_s     REAL NOT NULL,
      penalty_s  REAL NOT NULL,
      PRIMARY KEY (mission_id, poi)
    ) WITHOUT ROWID;
  )sql");
  db.exec(fmt::format("PRAGMA application_id = {}", kApplicationId));
  db.exec("PRAGMA user_version = 1");
}

void migrate_to_v2(SQLite::Database& db) {
  // visit_count makes "the mission holds all its visits" checkable from the mission row alone;
  // stream is the campaign's random stream (it seeds reset2), so a replay matches the flight.
  db.exec(R"sql(
    ALTER TABLE missions ADD COLUMN visit_count INTEGER NOT NULL DEFAULT 0;
    ALTER TABLE missions ADD COLUMN stream INTEGER NOT NULL DEFAULT 0;
    UPDATE missions SET visit_count = (SELECT count(*) FROM visits WHERE mission_id = missions.id);
    CREATE UNIQUE INDEX missions_once ON missions(fingerprint, day, start_clock_s);
  )sql");
  db.exec("PRAGMA user_version = 2");
}

void migrate_to_v3(SQLite::Database& db) {
  // Which policy the store's missions are replayed through: the paper's learned policy (every
  // store before version 3) or the adaptive one (src/policies/README.md).
  db.exec(R"sql(
    ALTER TABLE settings ADD COLUMN policy TEXT NOT NULL DEFAULT 'learned'
      CHECK (policy IN ('learned', 'adaptive'));
  )sql");
  db.exec("PRAGMA user_version = 3");
}

void migrate_to_v4(SQLite::Database& db) {
  // Checksums: of each mission's row and visits, and of the settings (storage/rows.hpp), so a
  // change SQLite cannot see (a byte flipped inside a page) is found on open. Existing rows get
  // theirs now: the migration vouches for what the store holds at that moment.
  db.exec(R"sql(
    ALTER TABLE missions ADD COLUMN checksum INTEGER;
    ALTER TABLE settings ADD COLUMN checksum INTEGER;
  )sql");
  const auto stored = rows::read_rows(db, 3);
  SQLite::Statement update(db, "UPDATE missions SET checksum = ? WHERE id = ?");
  for (const auto& m : stored.missions) {
    update.bind(1, static_cast<std::int64_t>(rows::checksum(m)));
    update.bind(2, m.id);
    update.exec();
    update.reset();
  }
  if (const auto settings = rows::read_settings(db, 3)) {
    SQLite::Statement set(db, "UPDATE settings SET checksum = ? WHERE id = 1");
    set.bind(1, static_cast<std::int64_t>(rows::checksum(*settings)));
    set.exec();
  }
  db.exec("PRAGMA user_version = 4");
}

namespace {

// Adds the adaptive settings whose columns come with `version` (store.hpp column_since): each
// older store gets the value it was flown with, a new one its own; then the settings checksum,
// now over these columns too.
void add_adaptive_columns(SQLite::Database& db, int version, const Settings* created) {
  const policies::AdaptiveConfig& flown = adaptive_as_flown_before();
  for (const auto& f : policies::adaptive_settings().fields()) {
    if (column_since(f.info.name) != version) continue;
    db.exec(fmt::format("ALTER TABLE settings ADD COLUMN {} REAL NOT NULL DEFAULT {}", f.info.name,
                        settings::to_text(f.get(flown))));
    if (created == nullptr) continue;
    SQLite::Statement set(db, fmt::format("UPDATE settings SET {} = ? WHERE id = 1", f.info.name));
    const settings::Value v = f.get(created->adaptive);
    const auto* d = std::get_if<double>(&v.data);
    if (d == nullptr) throw std::logic_error("an adaptive setting that is not a number");
    set.bind(1, *d);
    set.exec();
  }
  if (const auto row = rows::read_settings(db, version)) {
    SQLite::Statement set(db, "UPDATE settings SET checksum = ? WHERE id = 1");
    set.bind(1, static_cast<std::int64_t>(rows::checksum(*row)));
    set.exec();
  }
  db.exec(fmt::format("PRAGMA user_version = {}", version));
}

}  // namespace

// The adaptive policy's settings (policies/policy_settings.hpp adaptive_settings()), one
// column each, but change_prior_count.
void migrate_to_v5(SQLite::Database& db, const Settings* created) {
  add_adaptive_columns(db, 5, created);
}

// change_prior_count, the strength of the learned mission hazard's prior.
void migrate_to_v6(SQLite::Database& db, const Settings* created) {
  add_adaptive_columns(db, 6, created);
}

// The missions `fly` ended without completing, apart from the missions the policy replays (so
// no query of the experience can take one in by mistake), with the visits known when each
// ended and a checksum each (rows.hpp). An older store has none: nothing to vouch for.
void migrate_to_v7(SQLite::Database& db) {
  db.exec(R"sql(
    CREATE TABLE abandoned_missions (
      id            INTEGER PRIMARY KEY,
      plan_name     TEXT NOT NULL,
      fingerprint   TEXT NOT NULL,
      day           INTEGER NOT NULL,
      stream        INTEGER NOT NULL,
      start_clock_s REAL NOT NULL,
      end_clock_s   REAL NOT NULL,   -- when it ended
      poi_count     INTEGER NOT NULL, -- the plan's POIs
      visit_count   INTEGER NOT NULL, -- the visits known when it ended (0..poi_count)
      code          TEXT NOT NULL,    -- the ErrorCode: pilot_override, link_lost, ...
      reason        TEXT NOT NULL,    -- the one-line message
      recorded_at   TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
      checksum      INTEGER
    );
    CREATE TABLE abandoned_visits (
      abandoned_id INTEGER NOT NULL REFERENCES abandoned_missions(id) ON DELETE CASCADE,
      poi        INTEGER NOT NULL CHECK (poi >= 1),
      clock_s    REAL NOT NULL,
      hour       INTEGER NOT NULL CHECK (hour BETWEEN 0 AND 23),
      decision   TEXT NOT NULL CHECK (decision IN ('wait', 'go')),
      event      INTEGER NOT NULL CHECK (event IN (0, 1)),
      gain_s     REAL NOT NULL,
      penalty_s  REAL NOT NULL,
      PRIMARY KEY (abandoned_id, poi)
    ) WITHOUT ROWID;
  )sql");
  db.exec("PRAGMA user_version = 7");
}

void migrate(SQLite::Database& db, int target, const Settings& settings) {
  if (target < 1 || target > kSchemaVersion)
    throw std::logic_error(fmt::format("no schema version {}", target));
  // IMMEDIATE: take the write lock first, then look at the version, so two processes opening
  // a new store at once do not both create it.
  SQLite::Transaction transaction(db, SQLite::TransactionBehavior::IMMEDIATE);
  int version = user_version(db);
  const bool created = version == 0;
  if (version == 0) {
    migrate_to_v1(db);
    write_settings(db, settings);
    version = 1;
  }
  // One function per version, applied in order.
  if (version < 2 && target >= 2) migrate_to_v2(db);
  if (version < 3 && target >= 3) migrate_to_v3(db);
  // A new store's policy, before the checksums of version 4 are computed over the settings.
  if (created && target >= 3) {
    SQLite::Statement policy(db, "UPDATE settings SET policy = ? WHERE id = 1");
    policy.bind(1, *store_settings().text(settings, "policy"));
    policy.exec();
  }
  if (version < 4 && target >= 4) migrate_to_v4(db);
  if (version < 5 && target >= 5) migrate_to_v5(db, created ? &settings : nullptr);
  if (version < 6 && target >= 6) migrate_to_v6(db, created ? &settings : nullptr);
  if (version < 7 && target >= 7) migrate_to_v7(db);
  transaction.commit();
}

namespace {

// Setting name -> column of the settings table.
std::string column_of(const std::string& setting) {
  return setting == "memory" ? "memory_h" : setting;
}

}  // namespace

void write_settings(SQLite::Database& db, const Settings& settings) {
  // The version-1 columns: the policy column comes with version 3, the adaptive policy's with
  // version 5 (migrate() sets them).
  std::vector<settings::Field<Settings>> fields;
  for (const auto& f : store_settings().fields())
    if (f.info.name != "policy" && !is_adaptive_setting(f.info.name)) fields.push_back(f);
  std::string columns = "id";
  std::string marks = "1";
  for (const auto& f : fields) {
    columns += ", " + column_of(f.info.name);
    marks += ", ?";
  }
  SQLite::Statement insert(db,
                           fmt::format("INSERT INTO settings ({}) VALUES ({})", columns, marks));
  int at = 1;
  for (const auto& f : fields) {
    const settings::Value v = f.get(settings);
    if (const auto* i = std::get_if<std::int64_t>(&v.data))
      insert.bind(at, *i);
    else if (const auto* d = std::get_if<double>(&v.data))
      insert.bind(at, *d);
    else if (f.info.infinite && settings::to_text(v) == "inf")
      insert.bind(at);  // NULL: H = inf
    else
      insert.bind(at, settings::to_text(v));
    ++at;
  }
  insert.exec();
}

}  // namespace staygo::storage::schema
