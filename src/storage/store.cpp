#include "storage/store.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/core.h>
#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>

#include "core/text.hpp"
#include "storage/rows.hpp"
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
    for (auto& f : settings::nest(policies::adaptive_settings(), &Settings::adaptive))
      fields.push_back(std::move(f));
    return settings::Schema<Settings>{"store", std::move(fields)};
  }();
  return schema;
}

bool is_adaptive_setting(const std::string& name) {
  return policies::adaptive_settings().find(name) != nullptr;
}

int column_since(const std::string& name) {
  if (name == "policy") return 3;
  if (name == "change_prior_count") return 6;
  if (name == "local_change_hazard" || name == "local_change_persistence") return 8;
  return is_adaptive_setting(name) ? 5 : 1;
}

const policies::AdaptiveConfig& adaptive_as_flown_before() {
  static const policies::AdaptiveConfig flown = [] {
    policies::AdaptiveConfig c;
    c.cell_switch = 0.01;
    c.change_hazard_mission = 0.002;
    c.change_prior_count = 1e15;
    c.local_change_hazard = 0;  // no local changes before schema version 8
    return c;
  }();
  return flown;
}

std::string describe(const Settings& settings) {
  if (settings.policy != policies::PolicyKind::adaptive) return policies::describe(settings);
  const auto& schema = policies::adaptive_settings();
  const policies::AdaptiveConfig defaults;
  std::string differing;
  for (const auto& f : schema.fields()) {
    const auto text = settings::to_text(f.get(settings.adaptive));
    if (text != settings::to_text(f.get(defaults)))
      differing += fmt::format("{}{} {}", differing.empty() ? "" : ", ", f.info.name, text);
  }
  return differing.empty() ? std::string("adaptive") : fmt::format("adaptive ({})", differing);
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

}  // namespace

// Called from a catch handler only: a std::logic_error (a broken invariant) is thrown on as it
// was; everything else becomes an Error.
Error Store::failure(const std::exception& e, const std::string& doing) const {
  rethrow_if_broken(e);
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

namespace {

// Error kinds, so a caller can tell a locked store from a corrupt or foreign one.
Error corrupt_error(std::string message) {
  return Error{ErrorCode::store_corrupt, std::move(message)};
}
Error foreign_error(std::string message) {
  return Error{ErrorCode::store_foreign, std::move(message)};
}

// Looks at the file's header before SQLite opens it (read-only opens): an empty file, a file
// that is not SQLite or a SQLite database of another program is refused without SQLite ever
// touching it. Skipped while a -wal file exists (the header may then be in the WAL).
Status check_header(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path + "-wal", ec)) return Ok{};
  if (std::filesystem::is_directory(path, ec))
    return foreign_error(fmt::format("{}: a directory, not a staygo store", path));
  const auto size = std::filesystem::file_size(path, ec);
  if (ec)
    return Error{ErrorCode::io_error, fmt::format("{}: cannot read ({})", path, ec.message())};
  if (size == 0)
    return foreign_error(
        fmt::format("{}: an empty file, not a staygo store; left untouched", path));
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 100> header{};
  if (!in.read(reinterpret_cast<char*>(header.data()), header.size()) ||
      std::memcmp(header.data(), "SQLite format 3", 16) != 0)
    return corrupt_error(fmt::format("{}: not a SQLite database; left untouched", path));
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t{header[at]} << 24) | (std::uint32_t{header[at + 1]} << 16) |
           (std::uint32_t{header[at + 2]} << 8) | std::uint32_t{header[at + 3]};
  };
  if (be32(68) != static_cast<std::uint32_t>(schema::kApplicationId))
    return foreign_error(
        fmt::format("{}: {} SQLite database, not a staygo store; left untouched", path,
                    be32(68) == 0 && be32(60) == 0 ? "an empty or foreign" : "another program's"));
  return Ok{};
}

std::string mission_where(std::int64_t id, std::int64_t day, double start_clock_s) {
  return fmt::format("mission {} (day {} starting {})", id, day, format_clock(start_clock_s, 0));
}

std::string abandoned_where(std::int64_t id, std::int64_t day, double start_clock_s) {
  return "abandoned " + mission_where(id, day, start_clock_s);
}

// The visits of a mission, complete or abandoned: POIs 1..k in order, clock times from the start
// never going backwards, each hour the hour of its clock, the end after the last visit.
std::optional<std::string> visits_problem(double start_clock_s, double end_clock_s,
                                          const std::vector<policies::VisitOutcome>& visits) {
  if (!std::isfinite(start_clock_s) || !std::isfinite(end_clock_s)) return "a time is not a number";
  double clock_s = start_clock_s;
  for (std::size_t i = 0; i < visits.size(); ++i) {
    const auto& v = visits[i];
    if (v.poi != static_cast<int>(i) + 1)
      return fmt::format("visit {} is at POI {}, expected POI {}", i + 1, v.poi, i + 1);
    if (!std::isfinite(v.clock_s) || v.clock_s < clock_s)
      return fmt::format("POI {}: clock time {} goes backwards (before {})", v.poi,
                         format_clock(v.clock_s), format_clock(clock_s));
    if (v.hour != hour_of(v.clock_s))
      return fmt::format("POI {}: hour {} is not the hour of {}", v.poi, v.hour,
                         format_clock(v.clock_s));
    if (!std::isfinite(v.gain_s) || !std::isfinite(v.penalty_s) || v.gain_s < 0 || v.penalty_s < 0)
      return fmt::format("POI {}: gain and penalty must be times >= 0", v.poi);
    clock_s = v.clock_s;
  }
  if (end_clock_s < clock_s)
    return fmt::format("end clock {} is before the last visit ({})", format_clock(end_clock_s),
                       format_clock(clock_s));
  return std::nullopt;
}

// The checks of one mission's values that need no store (shared by check_new_mission and the
// checks on open, so a mission the store would refuse is a problem when found stored).
std::optional<std::string> values_problem(const MissionRecord& m) {
  if (m.visits.empty()) return "it has no visits";
  if (m.fingerprint.empty()) return "it names no plan fingerprint";
  if (!std::isfinite(m.daily_penalty_s)) return "a time is not a number";
  return visits_problem(m.start_clock_s, m.end_clock_s, m.visits);
}

// The same for an abandoned mission, which may hold any number of its plan's visits (none: it
// ended before the first POI), and says why in one line.
std::optional<std::string> abandoned_problem(const AbandonedMission& m) {
  if (m.fingerprint.empty()) return "it names no plan fingerprint";
  if (m.poi_count < 1) return fmt::format("its plan has {} POIs", m.poi_count);
  if (static_cast<std::int64_t>(m.visits.size()) > m.poi_count)
    return fmt::format("it has {} visits but its plan has {} POIs", m.visits.size(), m.poi_count);
  if (m.reason.empty()) return "it gives no reason";
  if (std::any_of(m.reason.begin(), m.reason.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
    return "its reason is not one line of text";
  return visits_problem(m.start_clock_s, m.end_clock_s, m.visits);
}

// What is wrong with an abandoned mission as stored: its visits against its counts, the raw
// values, the values as read, its code, its checksum.
std::vector<std::string> abandoned_row_problems(const rows::AbandonedRow& a) {
  std::vector<std::string> found;
  const auto n = static_cast<std::int64_t>(a.visits.size());
  if (n != a.visit_count) found.push_back(fmt::format("has {} of its {} visits", n, a.visit_count));
  bool shape_ok = found.empty();
  for (std::size_t i = 0; i < a.visits.size() && shape_ok; ++i)
    if (a.visits[i].poi != static_cast<std::int64_t>(i) + 1) {
      found.push_back(
          fmt::format("visit {} is at POI {}, expected POI {}", i + 1, a.visits[i].poi, i + 1));
      shape_ok = false;
    }
  std::optional<std::string> bad_value;
  for (const auto& v : a.visits) {
    if (bad_value) break;
    if (v.decision != "wait" && v.decision != "go")
      bad_value = fmt::format("POI {}: decision '{}' is not wait or go", v.poi, v.decision);
    else if (v.event != 0 && v.event != 1)
      bad_value = fmt::format("POI {}: event = {} is not 0 or 1", v.poi, v.event);
    else if (v.hour < 0 || v.hour > 23)
      bad_value = fmt::format("POI {}: hour {} is not 0..23", v.poi, v.hour);
  }
  if (!bad_value && shape_ok) bad_value = abandoned_problem(rows::record_of(a));
  if (bad_value) found.push_back(*bad_value);
  if (!error_code_named(a.code))
    found.push_back(fmt::format("its code '{}' is not an error code", a.code));
  if (!a.checksum)
    found.push_back("has no checksum");
  else if (*a.checksum < 0 || *a.checksum > 0xFFFFFFFFLL ||
           static_cast<std::uint32_t>(*a.checksum) != rows::checksum(a))
    found.push_back("its row or visits do not match its checksum (changed outside staygo)");
  return found;
}

// The value most rows have (the first one seen on a tie).
template <typename T, typename Of>
std::optional<T> most_common(const std::vector<rows::MissionRow>& missions, Of of) {
  std::vector<std::pair<T, int>> counts;
  for (const auto& m : missions) {
    const T value = of(m);
    auto at =
        std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == value; });
    if (at == counts.end())
      counts.emplace_back(value, 1);
    else
      ++at->second;
  }
  if (counts.empty()) return std::nullopt;
  return std::max_element(counts.begin(), counts.end(),
                          [](const auto& a, const auto& b) { return a.second < b.second; })
      ->first;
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

Expected<Store> Store::open(const std::string& path, const OpenOptions& options) {
  return open_internal(path, options, /*refuse_problems=*/true);
}

Expected<Store> Store::open_internal(const std::string& path, const OpenOptions& options,
                                     bool refuse_problems) {
  Store store;
  store.path_ = path;
  store.busy_timeout_ms_ = options.busy_timeout_ms;
  store.read_only_ = options.mode == OpenMode::read_only;
  const bool in_memory = path == ":memory:";
  std::error_code ec;
  const bool exists = !in_memory && std::filesystem::exists(path, ec);
  if (!in_memory && !exists && options.mode != OpenMode::create_if_missing)
    return Error{ErrorCode::not_found, fmt::format("{}: no such store", path)};
  if (!exists && !store.read_only_) {
    if (auto valid = store_settings().validate(options.settings_for_new); !valid)
      return valid.error().prefixed(path + ": settings");
    if (auto valid = policies::check(options.settings_for_new.adaptive); !valid)
      return valid.error().prefixed(path + ": settings");
  }
  if (store.read_only_ && !in_memory)
    if (auto header = check_header(path); !header) return header.error();
  try {
    store.db_ = std::make_unique<SQLite::Database>(
        path,
        store.read_only_ ? SQLite::OPEN_READONLY : SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE,
        options.busy_timeout_ms);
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
      return foreign_error(
          fmt::format("{}: a SQLite database but not a staygo store; left untouched", path));
    if (version > kSchemaVersion)
      return Error{
          ErrorCode::store_newer,
          fmt::format(
              "{}: schema version {} is newer than this staygo supports ({}); upgrade staygo", path,
              version, kSchemaVersion)};
    if (version == 0 && store.read_only_)
      return foreign_error(
          fmt::format("{}: an empty SQLite database, not a staygo store; left untouched", path));
    if (version > 0) {
      const std::string check = db.execAndGet("PRAGMA quick_check").getString();
      if (check != "ok")
        return corrupt_error(fmt::format(
            "{}: the database is corrupt (quick_check: {}); left untouched", path, check));
    }
    if (!store.read_only_) {
      db.exec("PRAGMA journal_mode = WAL");
      // FULL: fsync the WAL at every commit; a mission a day makes the cost irrelevant and a
      // recorded mission then survives a power cut, not only a crash.
      db.exec("PRAGMA synchronous = FULL");
      db.exec("PRAGMA foreign_keys = ON");
      if (version < kSchemaVersion) schema::migrate(db, kSchemaVersion, options.settings_for_new);
    }
    store.version_ = schema::user_version(db);
    const auto row = rows::read_settings(db, store.version_);
    if (!row) return corrupt_error(fmt::format("{}: the store has no settings row", path));
    // Through the declarations: a value outside them is a problem of meaning (audit()).
    std::tie(store.settings_, store.settings_problems_) = rows::settings_of(*row);
    store.settings_checksum_ = row->checksum;
    store.settings_row_checksum_ = rows::checksum(*row);
  } catch (const std::exception& e) {
    return store.failure(e, "opening");
  }
  auto problems = store.audit();
  if (!problems) return problems.error();
  store.problems_ = std::move(*problems);
  if (refuse_problems && !store.read_only_ && !store.problems_.empty())
    return corrupt_error(store.problem_summary() + "; refused for writing");
  return store;
}

std::string Store::problem_summary() const {
  if (problems_.empty()) return fmt::format("{}: no problems", path_);
  return fmt::format(
      "{}: {} problem{} ({}{}); `staygo history --check --db {}` lists them, `staygo repair --db "
      "{}` drops the bad missions",
      path_, problems_.size(), problems_.size() == 1 ? "" : "s", problems_.front().message(),
      problems_.size() > 1 ? "; ..." : "", path_, path_);
}

// The checks of meaning, over the rows as stored.
Expected<std::vector<Problem>> Store::audit() const {
  try {
    std::vector<Problem> out;
    for (const auto& what : settings_problems_)
      out.push_back({std::nullopt, false, "settings", what});
    if (version_ >= 4 && (!settings_checksum_ || *settings_checksum_ != settings_row_checksum_))
      out.push_back({std::nullopt, false, "settings",
                     "they do not match their checksum (changed outside staygo)"});
    const auto stored = rows::read_rows(*db_, version_);
    // The store's plan: the fingerprint and POI count most missions have.
    const auto plan_fp = most_common<std::string>(
        stored.missions, [](const rows::MissionRow& m) { return m.fingerprint; });
    const auto plan_pois = most_common<std::int64_t>(
        stored.missions, [](const rows::MissionRow& m) { return m.visit_count; });
    const rows::MissionRow* previous = nullptr;  // the last mission without problems
    for (const auto& m : stored.missions) {
      std::vector<std::string> found;
      if (m.fingerprint != *plan_fp)
        found.push_back(fmt::format("flown on plan '{}' (fingerprint {}), not the store's ({})",
                                    m.plan_name, m.fingerprint, *plan_fp));
      const auto n = static_cast<std::int64_t>(m.visits.size());
      if (n != m.visit_count)
        found.push_back(fmt::format("has {} of its {} visits", n, m.visit_count));
      if (m.visit_count != *plan_pois)
        found.push_back(fmt::format("says it has {} visits but the store's plan has {} POIs",
                                    m.visit_count, *plan_pois));
      bool shape_ok = found.empty();
      for (std::size_t i = 0; i < m.visits.size(); ++i) {
        const auto poi = m.visits[i].poi;
        if (poi == static_cast<std::int64_t>(i) + 1) continue;
        if (poi < 1 || poi > *plan_pois)
          found.push_back(
              fmt::format("a visit at POI {} is outside the plan (POIs 1..{})", poi, *plan_pois));
        else
          found.push_back(fmt::format("POI {} has no visit", i + 1));
        shape_ok = false;
        break;
      }
      std::optional<std::string> bad_value;
      if (m.reset != 0 && m.reset != 1)
        bad_value = fmt::format("reset = {} is not 0 or 1", m.reset);
      for (const auto& v : m.visits) {
        if (bad_value) break;
        if (v.decision != "wait" && v.decision != "go")
          bad_value = fmt::format("POI {}: decision '{}' is not wait or go", v.poi, v.decision);
        else if (v.event != 0 && v.event != 1)
          bad_value = fmt::format("POI {}: event = {} is not 0 or 1", v.poi, v.event);
        else if (v.hour < 0 || v.hour > 23)
          bad_value = fmt::format("POI {}: hour {} is not 0..23", v.poi, v.hour);
      }
      if (!bad_value && shape_ok) bad_value = values_problem(rows::record_of(m));
      if (bad_value) found.push_back(*bad_value);
      if (previous && (m.day < previous->day ||
                       (m.day == previous->day && m.start_clock_s <= previous->start_clock_s)))
        found.push_back(fmt::format("is not after mission {} (day {} starting {})", previous->id,
                                    previous->day, format_clock(previous->start_clock_s, 0)));
      if (version_ >= 4) {
        if (!m.checksum)
          found.push_back("has no checksum");
        else if (static_cast<std::uint32_t>(*m.checksum) != rows::checksum(m) || *m.checksum < 0 ||
                 *m.checksum > 0xFFFFFFFFLL)
          found.push_back("its row or visits do not match its checksum (changed outside staygo)");
      }
      const std::string where = mission_where(m.id, m.day, m.start_clock_s);
      for (auto& what : found) out.push_back({m.id, false, where, std::move(what)});
      if (found.empty()) previous = &m;
    }
    for (const auto& [id, count] : stored.orphans)
      out.push_back({id, false, fmt::format("mission {}", id),
                     fmt::format("{} visits of a mission that does not exist", count)});
    for (const auto& a : stored.abandoned) {
      for (auto& what : abandoned_row_problems(a))
        out.push_back({a.id, true, abandoned_where(a.id, a.day, a.start_clock_s), std::move(what)});
    }
    for (const auto& [id, count] : stored.abandoned_orphans)
      out.push_back({id, true, fmt::format("abandoned mission {}", id),
                     fmt::format("{} visits of an abandoned mission that does not exist", count)});
    return out;
  } catch (const std::exception& e) {
    return failure(e, "checking the missions");
  }
}

Expected<RepairReport> Store::repair(const std::string& path, int busy_timeout_ms) {
  OpenOptions options;
  options.mode = OpenMode::must_exist;
  options.busy_timeout_ms = busy_timeout_ms;
  auto store = open_internal(path, options, /*refuse_problems=*/false);
  if (!store) return store.error();
  auto& db = *store->db_;
  try {
    SQLite::Transaction transaction(db, SQLite::TransactionBehavior::IMMEDIATE);
    RepairReport report;
    // Checked again under the write lock; dropping a mission can change what the store's
    // plan is, so check until nothing is left to drop.
    for (int round = 0; round < 100; ++round) {
      auto problems = store->audit();
      if (!problems) return problems.error();
      if (problems->empty()) break;
      for (const auto& p : *problems)
        if (!p.mission)
          return Error{ErrorCode::invalid_input,
                       fmt::format("{}: cannot repair: {}; nothing changed", path, p.message())};
      struct Bad {
        std::int64_t id;
        bool abandoned;
        std::string what;
      };
      std::vector<Bad> bad;  // the mission (or abandoned mission) and what was wrong
      for (const auto& p : *problems) {
        if (!bad.empty() && bad.back().id == *p.mission && bad.back().abandoned == p.abandoned) {
          bad.back().what += "; " + p.what;
        } else {
          bad.push_back({*p.mission, p.abandoned, p.where + ": " + p.what});
        }
      }
      SQLite::Statement visits(db, "DELETE FROM visits WHERE mission_id = ?");
      SQLite::Statement mission(db, "DELETE FROM missions WHERE id = ?");
      std::optional<SQLite::Statement> abandoned_visits;
      std::optional<SQLite::Statement> abandoned;
      if (store->version_ >= 7) {
        abandoned_visits.emplace(db, "DELETE FROM abandoned_visits WHERE abandoned_id = ?");
        abandoned.emplace(db, "DELETE FROM abandoned_missions WHERE id = ?");
      }
      for (const auto& b : bad) {
        if (b.abandoned && !abandoned) throw std::logic_error("an abandoned mission before v7");
        SQLite::Statement& v = b.abandoned ? *abandoned_visits : visits;
        SQLite::Statement& m = b.abandoned ? *abandoned : mission;
        v.bind(1, b.id);
        v.exec();
        v.reset();
        m.bind(1, b.id);
        m.exec();
        m.reset();
        report.dropped.push_back("dropped " + b.what);
      }
    }
    report.missions_left = db.execAndGet("SELECT count(*) FROM missions").getInt64();
    transaction.commit();
    return report;
  } catch (const std::exception& e) {
    return store->failure(e, "repairing");
  }
}

int Store::schema_version() const { return version_; }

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

Status Store::integrity_check() const {
  try {
    SQLite::Statement q(*db_, "PRAGMA integrity_check");
    std::string problems;
    while (q.executeStep()) {
      const std::string line = q.getColumn(0).getString();
      if (line != "ok") problems += (problems.empty() ? "" : "; ") + line;
    }
    if (!problems.empty())
      return corrupt_error(fmt::format("{}: integrity_check: {}", path_, problems));
    auto meaning = audit();
    if (!meaning) return meaning.error();
    if (!meaning->empty())
      return corrupt_error(fmt::format("{}: {}", path_, meaning->front().message()));
    return Ok{};
  } catch (const std::exception& e) {
    return failure(e, "checking integrity");
  }
}

}  // namespace staygo::storage
