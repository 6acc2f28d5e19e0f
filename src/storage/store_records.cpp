// Reading and writing a store's missions and abandoned missions: each write one IMMEDIATE
// transaction that checks the mission against the store first, then its row, its visits and its
// checksum; the reads through rows.hpp; dump() for the tests.
#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/core.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/text.hpp"
#include "storage/rows.hpp"
#include "storage/schema.hpp"
#include "storage/store.hpp"
#include "storage/store_internal.hpp"

namespace staygo::storage {

namespace {

using internal::abandoned_problem;
using internal::values_problem;

std::string where(const MissionRecord& m) {
  return fmt::format("mission of day {} starting {}", m.day, format_clock(m.start_clock_s, 0));
}

// A mission's visits into `table` (visits or abandoned_visits), keyed by `id_column`.
void insert_visits(SQLite::Database& db, const char* table, const char* id_column, std::int64_t id,
                   const std::vector<policies::VisitOutcome>& visits) {
  SQLite::Statement visit(db, fmt::format("INSERT INTO {} ({}, poi, clock_s, hour, decision, "
                                          "event, gain_s, penalty_s) VALUES (?, ?, ?, ?, ?, ?, "
                                          "?, ?)",
                                          table, id_column));
  for (const auto& v : visits) {
    visit.bind(1, id);
    visit.bind(2, v.poi);
    visit.bind(3, v.clock_s);
    visit.bind(4, v.hour);
    visit.bind(5, v.decision == policies::Decision::go ? "go" : "wait");
    visit.bind(6, v.event ? 1 : 0);
    visit.bind(7, v.gain_s);
    visit.bind(8, v.penalty_s);
    visit.exec();
    visit.reset();
  }
}

// The recorded_at the store's clock gave the row just inserted into `table`.
std::string recorded_at(SQLite::Database& db, const char* table, std::int64_t id) {
  SQLite::Statement recorded(db, fmt::format("SELECT recorded_at FROM {} WHERE id = ?", table));
  recorded.bind(1, id);
  if (!recorded.executeStep()) throw std::logic_error("the mission just inserted is missing");
  return recorded.getColumn(0).getString();
}

void set_checksum(SQLite::Database& db, const char* table, std::int64_t id, std::uint32_t sum) {
  SQLite::Statement update(db, fmt::format("UPDATE {} SET checksum = ? WHERE id = ?", table));
  update.bind(1, static_cast<std::int64_t>(sum));
  update.bind(2, id);
  update.exec();
}

}  // namespace

Expected<std::vector<MissionRecord>> Store::missions() const {
  try {
    std::vector<MissionRecord> result;
    for (const auto& row : rows::read_rows(*db_, version_).missions)
      result.push_back(rows::record_of(row));
    return result;
  } catch (const std::exception& e) {
    return failure(e, "reading the missions");
  }
}

Expected<std::int64_t> Store::mission_count() const {
  try {
    return db_->execAndGet("SELECT count(*) FROM missions").getInt64();
  } catch (const std::exception& e) {
    return failure(e, "counting the missions");
  }
}

Expected<std::optional<std::string>> Store::plan_fingerprint() const {
  try {
    SQLite::Statement q(*db_, "SELECT fingerprint FROM missions ORDER BY id LIMIT 1");
    if (!q.executeStep()) return std::optional<std::string>{};
    return std::optional<std::string>{q.getColumn(0).getString()};
  } catch (const std::exception& e) {
    return failure(e, "reading the plan");
  }
}

Status Store::check_new_mission(const MissionRecord& mission) const {
  try {
    return check_locked(mission);
  } catch (const std::exception& e) {
    return failure(e, "checking the mission");
  }
}

// The checks that need the store; called inside the writing transaction by insert_mission.
Status Store::check_locked(const MissionRecord& m) const {
  const auto bad = [&](const std::string& what) {
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: {}: {}; nothing recorded", path_, where(m), what)};
  };
  if (read_only_) return bad("the store was opened read-only");
  if (auto problem = values_problem(m)) return bad(*problem);
  SQLite::Statement first(*db_,
                          "SELECT fingerprint, plan_name, (SELECT count(*) FROM visits WHERE "
                          "mission_id = missions.id) FROM missions ORDER BY id LIMIT 1");
  if (first.executeStep()) {
    if (first.getColumn(0).getString() != m.fingerprint)
      return bad(
          fmt::format("it was flown on plan '{}' (fingerprint {}) but the store holds plan '{}' "
                      "(fingerprint {})",
                      m.plan_name, m.fingerprint, first.getColumn(1).getString(),
                      first.getColumn(0).getString()));
    if (first.getColumn(2).getInt64() != static_cast<std::int64_t>(m.visits.size()))
      return bad(fmt::format("it has {} visits but the plan has {} POIs", m.visits.size(),
                             first.getColumn(2).getInt64()));
  }
  SQLite::Statement same(*db_,
                         "SELECT id FROM missions WHERE fingerprint = ? AND day = ? AND "
                         "start_clock_s = ?");
  same.bind(1, m.fingerprint);
  same.bind(2, m.day);
  same.bind(3, m.start_clock_s);
  if (same.executeStep())
    return bad(fmt::format("already recorded (mission {})", same.getColumn(0).getInt64()));
  SQLite::Statement last(*db_, "SELECT day, start_clock_s FROM missions ORDER BY id DESC LIMIT 1");
  if (last.executeStep()) {
    const int day = last.getColumn(0).getInt();
    const double start = last.getColumn(1).getDouble();
    // The memory keeps the most recent entries, so missions must arrive in time order.
    if (m.day < day || (m.day == day && m.start_clock_s <= start))
      return bad(fmt::format("it is not after the last recorded mission (day {} starting {})", day,
                             format_clock(start, 0)));
  }
  return Ok{};
}

Expected<std::int64_t> Store::insert_mission(const MissionRecord& m) {
  try {
    SQLite::Transaction transaction(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    if (auto ok = check_locked(m); !ok) return ok.error();
    SQLite::Statement insert(*db_,
                             "INSERT INTO missions (plan_name, fingerprint, day, start_clock_s, "
                             "end_clock_s, daily_penalty_s, reset, visit_count, stream) VALUES "
                             "(?, ?, ?, ?, ?, ?, ?, ?, ?)");
    insert.bind(1, m.plan_name);
    insert.bind(2, m.fingerprint);
    insert.bind(3, m.day);
    insert.bind(4, m.start_clock_s);
    insert.bind(5, m.end_clock_s);
    insert.bind(6, m.daily_penalty_s);
    insert.bind(7, m.reset ? 1 : 0);
    insert.bind(8, static_cast<std::int64_t>(m.visits.size()));
    insert.bind(9, static_cast<std::int64_t>(m.stream));
    insert.exec();
    const auto id = db_->getLastInsertRowid();
    insert_visits(*db_, "visits", "mission_id", id, m.visits);
    // The checksum over the row as stored (recorded_at is the store's clock).
    set_checksum(*db_, "missions", id,
                 rows::checksum(rows::row_of(m, id, recorded_at(*db_, "missions", id))));
    transaction.commit();
    return id;
  } catch (const std::exception& e) {
    return failure(e, "recording the mission");
  }
}

Expected<std::vector<AbandonedMission>> Store::abandoned_missions() const {
  try {
    std::vector<AbandonedMission> result;
    for (const auto& row : rows::read_rows(*db_, version_).abandoned)
      result.push_back(rows::record_of(row));
    return result;
  } catch (const std::exception& e) {
    return failure(e, "reading the abandoned missions");
  }
}

// Inside the writing transaction of insert_abandoned.
Status Store::check_abandoned_locked(const AbandonedMission& m) const {
  const auto bad = [&](const std::string& what) {
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: abandoned mission of day {} starting {}: {}; nothing recorded",
                             path_, m.day, format_clock(m.start_clock_s, 0), what)};
  };
  if (read_only_) return bad("the store was opened read-only");
  if (version_ < 7)
    return bad(fmt::format("schema version {} keeps no abandoned missions", version_));
  if (auto problem = abandoned_problem(m)) return bad(*problem);
  SQLite::Statement first(*db_,
                          "SELECT fingerprint, plan_name, visit_count FROM missions ORDER BY id "
                          "LIMIT 1");
  if (first.executeStep()) {
    if (first.getColumn(0).getString() != m.fingerprint)
      return bad(
          fmt::format("it was flown on plan '{}' (fingerprint {}) but the store holds plan '{}' "
                      "(fingerprint {})",
                      m.plan_name, m.fingerprint, first.getColumn(1).getString(),
                      first.getColumn(0).getString()));
    if (first.getColumn(2).getInt64() != m.poi_count)
      return bad(fmt::format("its plan has {} POIs but the store's has {}", m.poi_count,
                             first.getColumn(2).getInt64()));
  }
  return Ok{};
}

Expected<std::int64_t> Store::insert_abandoned(const AbandonedMission& m) {
  try {
    SQLite::Transaction transaction(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    if (auto ok = check_abandoned_locked(m); !ok) return ok.error();
    SQLite::Statement insert(*db_,
                             "INSERT INTO abandoned_missions (plan_name, fingerprint, day, stream, "
                             "start_clock_s, end_clock_s, poi_count, visit_count, code, reason) "
                             "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    insert.bind(1, m.plan_name);
    insert.bind(2, m.fingerprint);
    insert.bind(3, m.day);
    insert.bind(4, static_cast<std::int64_t>(m.stream));
    insert.bind(5, m.start_clock_s);
    insert.bind(6, m.end_clock_s);
    insert.bind(7, m.poi_count);
    insert.bind(8, static_cast<std::int64_t>(m.visits.size()));
    insert.bind(9, std::string(to_string(m.code)));
    insert.bind(10, m.reason);
    insert.exec();
    const auto id = db_->getLastInsertRowid();
    insert_visits(*db_, "abandoned_visits", "abandoned_id", id, m.visits);
    set_checksum(*db_, "abandoned_missions", id,
                 rows::checksum(rows::row_of(m, id, recorded_at(*db_, "abandoned_missions", id))));
    transaction.commit();
    return id;
  } catch (const std::exception& e) {
    return failure(e, "recording the abandoned mission");
  }
}

Expected<std::string> Store::dump() const {
  try {
    SQLite::Transaction snapshot(*db_, SQLite::TransactionBehavior::DEFERRED);
    std::string out = fmt::format("user_version {}\n", schema::user_version(*db_));
    SQLite::Statement tables(*db_,
                             "SELECT name, sql FROM sqlite_master WHERE sql IS NOT NULL "
                             "ORDER BY type, name");
    std::vector<std::string> names;
    while (tables.executeStep()) {
      const std::string type_sql = tables.getColumn(1).getString();
      out += fmt::format("{}\n", type_sql);
      if (type_sql.rfind("CREATE TABLE", 0) == 0) names.push_back(tables.getColumn(0).getString());
    }
    for (const auto& name : names) {
      SQLite::Statement rows(*db_, fmt::format("SELECT * FROM \"{}\" ORDER BY 1, 2", name));
      while (rows.executeStep()) {
        out += name + ":";
        for (int c = 0; c < rows.getColumnCount(); ++c) {
          const auto col = rows.getColumn(c);
          if (col.isNull())
            out += " NULL";
          else if (col.isFloat())
            out += fmt::format(" {}", col.getDouble());
          else
            out += fmt::format(" {}", col.getString());
        }
        out += "\n";
      }
    }
    snapshot.commit();
    return out;
  } catch (const std::exception& e) {
    return failure(e, "dumping");
  }
}

}  // namespace staygo::storage
