#include "storage/store.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/core.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <utility>

#include "core/text.hpp"
#include "storage/schema.hpp"

namespace staygo::storage {

const settings::Schema<Settings>& store_settings() {
  static const settings::Schema<Settings> schema = [] {
    using policies::PolicyKind;
    std::vector<settings::Field<Settings>> fields{settings::choice(
        settings::Info{.name = "policy",
                       .description = "The policy the store's missions are replayed through"},
        &Settings::policy, {{"learned", PolicyKind::learned}, {"adaptive", PolicyKind::adaptive}})};
    // The learner's own declarations, reached through the base.
    for (const auto& f : policies::learner_settings().fields()) {
      fields.push_back({f.info,
                        [set = f.set](Settings& s, const settings::Value& v) {
                          return set(static_cast<policies::LearnerSettings&>(s), v);
                        },
                        [get = f.get](const Settings& s) {
                          return get(static_cast<const policies::LearnerSettings&>(s));
                        }});
    }
    return settings::Schema<Settings>{"store", std::move(fields)};
  }();
  return schema;
}

std::string describe(const Settings& settings) {
  if (settings.policy == policies::PolicyKind::adaptive) return "adaptive";
  return policies::describe(settings);
}

namespace {

// SQLite's failure in words and as a code (not a database and corrupt are both "corrupt":
// the file is not a store this build can trust).
std::pair<ErrorCode, std::string> sqlite_failure(const std::exception& e) {
  if (const auto* s = dynamic_cast<const SQLite::Exception*>(&e)) {
    switch (s->getErrorCode()) {
      case SQLITE_NOTADB:
        return {ErrorCode::store_corrupt, "not a SQLite database"};
      case SQLITE_CORRUPT:
        return {ErrorCode::store_corrupt, fmt::format("the database is corrupt ({})", e.what())};
      case SQLITE_CANTOPEN:
        return {ErrorCode::io_error, fmt::format("cannot open ({})", e.what())};
      case SQLITE_READONLY:
        return {ErrorCode::io_error, fmt::format("the file is read-only ({})", e.what())};
      case SQLITE_IOERR:
      case SQLITE_FULL:
        return {ErrorCode::io_error, e.what()};
      default:
        break;
    }
  }
  return {ErrorCode::internal, e.what()};
}

bool is_busy(const std::exception& e) {
  const auto* s = dynamic_cast<const SQLite::Exception*>(&e);
  return s && (s->getErrorCode() == SQLITE_BUSY || s->getErrorCode() == SQLITE_LOCKED);
}

std::string where(const MissionRecord& m) {
  return fmt::format("mission of day {} starting {}", m.day, format_clock(m.start_clock_s, 0));
}

policies::Decision decision_from(const std::string& text) {
  return text == "go" ? policies::Decision::go : policies::Decision::wait;
}

}  // namespace

Error Store::failure(const std::exception& e, const std::string& doing) const {
  if (is_busy(e))
    return Error{
        ErrorCode::store_locked,
        fmt::format("{}: the store is locked by another process (waited {:.1f} s while {})", path_,
                    busy_timeout_ms_ / 1000.0, doing)};
  const auto [code, what] = sqlite_failure(e);
  return Error{code, fmt::format("{}: {} while {}", path_, what, doing)};
}

Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

Expected<Store> Store::open(const std::string& path, const OpenOptions& options) {
  Store store;
  store.path_ = path;
  store.busy_timeout_ms_ = options.busy_timeout_ms;
  const bool in_memory = path == ":memory:";
  std::error_code ec;
  const bool exists = !in_memory && std::filesystem::exists(path, ec);
  if (!in_memory && !exists && options.mode == OpenMode::must_exist)
    return Error{ErrorCode::not_found, fmt::format("{}: no such store", path)};
  if (!exists) {
    if (auto valid = store_settings().validate(options.settings_for_new); !valid)
      return valid.error().prefixed(path + ": settings");
  }
  try {
    store.db_ = std::make_unique<SQLite::Database>(
        path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE, options.busy_timeout_ms);
  } catch (const std::exception& e) {
    return store.failure(e, "opening");
  }
  auto& db = *store.db_;
  try {
    // Look before writing anything: reading the header fails on a file that is not SQLite.
    const int version = schema::user_version(db);
    const int app_id = db.execAndGet("PRAGMA application_id").getInt();
    const int tables = db.execAndGet("SELECT count(*) FROM sqlite_master").getInt();
    if ((app_id != 0 && app_id != schema::kApplicationId) ||
        (app_id == 0 && (version != 0 || tables != 0)))
      return Error{
          ErrorCode::store_foreign,
          fmt::format("{}: a SQLite database but not a staygo store; left untouched", path)};
    if (version > kSchemaVersion)
      return Error{
          ErrorCode::store_newer,
          fmt::format(
              "{}: schema version {} is newer than this staygo supports ({}); upgrade staygo", path,
              version, kSchemaVersion)};
    if (version > 0) {
      const std::string check = db.execAndGet("PRAGMA quick_check").getString();
      if (check != "ok")
        return Error{ErrorCode::store_corrupt,
                     fmt::format("{}: the database is corrupt (quick_check: {}); left untouched",
                                 path, check)};
    }
    db.exec("PRAGMA journal_mode = WAL");
    // FULL: fsync the WAL at every commit; a mission a day makes the cost irrelevant and a
    // recorded mission then survives a power cut, not only a crash.
    db.exec("PRAGMA synchronous = FULL");
    db.exec("PRAGMA foreign_keys = ON");
    if (version < kSchemaVersion) schema::migrate(db, kSchemaVersion, options.settings_for_new);

    auto settings = schema::read_settings(db);
    if (!settings) return settings.error().prefixed(path + ": stored settings");
    store.settings_ = *settings;
  } catch (const std::exception& e) {
    return store.failure(e, "opening");
  }
  return store;
}

int Store::schema_version() const { return schema::user_version(*db_); }

Expected<std::vector<MissionRecord>> Store::missions() const {
  try {
    // One read transaction, so a concurrent writer cannot slip a mission in between the two
    // queries (WAL readers see one snapshot).
    SQLite::Transaction snapshot(*db_, SQLite::TransactionBehavior::DEFERRED);
    std::vector<MissionRecord> result;
    SQLite::Statement m(*db_,
                        "SELECT id, plan_name, fingerprint, day, start_clock_s, end_clock_s, "
                        "daily_penalty_s, reset, recorded_at, stream FROM missions ORDER BY id");
    while (m.executeStep()) {
      MissionRecord r;
      r.id = m.getColumn(0).getInt64();
      r.plan_name = m.getColumn(1).getString();
      r.fingerprint = m.getColumn(2).getString();
      r.day = m.getColumn(3).getInt();
      r.start_clock_s = m.getColumn(4).getDouble();
      r.end_clock_s = m.getColumn(5).getDouble();
      r.daily_penalty_s = m.getColumn(6).getDouble();
      r.reset = m.getColumn(7).getInt() != 0;
      r.recorded_at = m.getColumn(8).getString();
      r.stream = static_cast<std::uint64_t>(m.getColumn(9).getInt64());
      result.push_back(std::move(r));
    }
    SQLite::Statement v(*db_,
                        "SELECT mission_id, poi, clock_s, hour, decision, event, gain_s, "
                        "penalty_s FROM visits ORDER BY mission_id, poi");
    std::size_t at = 0;
    while (v.executeStep()) {
      const auto id = v.getColumn(0).getInt64();
      while (at < result.size() && result[at].id < id) ++at;
      if (at == result.size() || result[at].id != id) continue;  // foreign keys forbid this
      policies::VisitOutcome visit;
      visit.poi = v.getColumn(1).getInt();
      visit.clock_s = v.getColumn(2).getDouble();
      visit.hour = v.getColumn(3).getInt();
      visit.decision = decision_from(v.getColumn(4).getString());
      visit.event = v.getColumn(5).getInt() != 0;
      visit.gain_s = v.getColumn(6).getDouble();
      visit.penalty_s = v.getColumn(7).getDouble();
      result[at].visits.push_back(visit);
    }
    snapshot.commit();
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
    return Error{fmt::format("{}: {}: {}; nothing recorded", path_, where(m), what)};
  };
  if (m.visits.empty()) return bad("it has no visits");
  if (m.fingerprint.empty()) return bad("it names no plan fingerprint");
  if (!std::isfinite(m.start_clock_s) || !std::isfinite(m.end_clock_s) ||
      !std::isfinite(m.daily_penalty_s))
    return bad("a time is not a number");
  double clock_s = m.start_clock_s;
  for (std::size_t i = 0; i < m.visits.size(); ++i) {
    const auto& v = m.visits[i];
    if (v.poi != static_cast<int>(i) + 1)
      return bad(fmt::format("visit {} is at POI {}, expected POI {}", i + 1, v.poi, i + 1));
    if (!std::isfinite(v.clock_s) || v.clock_s < clock_s)
      return bad(fmt::format("POI {}: clock time {} goes backwards (before {})", v.poi,
                             format_clock(v.clock_s), format_clock(clock_s)));
    if (v.hour != hour_of(v.clock_s))
      return bad(fmt::format("POI {}: hour {} is not the hour of {}", v.poi, v.hour,
                             format_clock(v.clock_s)));
    if (!std::isfinite(v.gain_s) || !std::isfinite(v.penalty_s) || v.gain_s < 0 || v.penalty_s < 0)
      return bad(fmt::format("POI {}: gain and penalty must be times >= 0", v.poi));
    clock_s = v.clock_s;
  }
  if (m.end_clock_s < clock_s)
    return bad(fmt::format("end clock {} is before the last visit ({})",
                           format_clock(m.end_clock_s), format_clock(clock_s)));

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
    SQLite::Statement visit(*db_,
                            "INSERT INTO visits (mission_id, poi, clock_s, hour, decision, event, "
                            "gain_s, penalty_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    for (const auto& v : m.visits) {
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
    transaction.commit();
    return id;
  } catch (const std::exception& e) {
    return failure(e, "recording the mission");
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

Status Store::integrity_check() const {
  try {
    SQLite::Statement q(*db_, "PRAGMA integrity_check");
    std::string problems;
    while (q.executeStep()) {
      const std::string line = q.getColumn(0).getString();
      if (line != "ok") problems += (problems.empty() ? "" : "; ") + line;
    }
    if (!problems.empty())
      return Error{ErrorCode::store_corrupt,
                   fmt::format("{}: integrity_check: {}", path_, problems)};
    SQLite::Statement half(*db_,
                           "SELECT id, visit_count, (SELECT count(*) FROM visits WHERE "
                           "mission_id = missions.id) AS n FROM missions WHERE n != visit_count");
    if (half.executeStep())
      return Error{
          ErrorCode::store_corrupt,
          fmt::format("{}: mission {} has {} of its {} visits", path_, half.getColumn(0).getInt64(),
                      half.getColumn(2).getInt64(), half.getColumn(1).getInt64())};
    return Ok{};
  } catch (const std::exception& e) {
    return failure(e, "checking integrity");
  }
}

}  // namespace staygo::storage
