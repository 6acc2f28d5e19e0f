#include "storage/rows.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/format.h>
#include <sqlite3.h>
#include <zlib.h>

#include <map>

#include "storage/store.hpp"

namespace staygo::storage::rows {

namespace {

// Setting name -> column of the settings table (schema version 1 named the memory memory_h).
std::string column_of(const std::string& setting) {
  return setting == "memory" ? "memory_h" : setting;
}

}  // namespace

std::optional<SettingsRow> read_settings(SQLite::Database& db, int version) {
  // The settings this version has columns for (the adaptive policy's: version 5 on); the
  // others keep the values they were flown with (settings_of), and stay out of the checksum.
  std::vector<const settings::Field<Settings>*> fields;
  for (const auto& f : store_settings().fields())
    if (f.info.name == "policy" || column_since(f.info.name) <= version) fields.push_back(&f);
  std::string columns;
  for (const auto* field : fields) {
    const auto& f = *field;
    if (!columns.empty()) columns += ", ";
    columns += f.info.name == "policy" && version < 3 ? "'learned'" : column_of(f.info.name);
  }
  SQLite::Statement q(db, fmt::format("SELECT {}, {} FROM settings WHERE id = 1", columns,
                                      version >= 4 ? "checksum" : "NULL"));
  if (!q.executeStep()) return std::nullopt;
  SettingsRow row;
  int at = 0;
  for (const auto* f : fields) {
    const auto column = q.getColumn(at++);
    // The column as the value a TOML file or an option would give.
    row.values.emplace_back(f->info.name, column.isNull()      ? settings::Value("inf")
                                          : column.isInteger() ? settings::Value(column.getInt64())
                                          : column.isFloat()   ? settings::Value(column.getDouble())
                                                             : settings::Value(column.getString()));
  }
  if (!q.getColumn(at).isNull()) row.checksum = q.getColumn(at).getInt64();
  return row;
}

SettingsRow row_of(const Settings& settings) {
  SettingsRow row;
  for (const auto& f : store_settings().fields())
    row.values.emplace_back(f.info.name, f.get(settings));
  return row;
}

std::pair<Settings, std::vector<std::string>> settings_of(const SettingsRow& row) {
  std::pair<Settings, std::vector<std::string>> out;
  // An adaptive setting without a column (an older store) is the value it was flown with.
  out.first.adaptive = adaptive_as_flown_before();
  for (const auto& [name, value] : row.values)
    if (auto ok = store_settings().set(out.first, name, value); !ok)
      out.second.push_back(name + ": " + ok.error().message);
  // The one rule across two settings (each alone is within its declaration).
  if (out.second.empty())
    if (auto ok = policies::check(out.first.adaptive); !ok)
      out.second.push_back(ok.error().message);
  return out;
}

namespace {

VisitRow visit_row(SQLite::Statement& v) {
  VisitRow visit;
  visit.poi = v.getColumn(1).getInt64();
  visit.clock_s = v.getColumn(2).getDouble();
  visit.hour = v.getColumn(3).getInt64();
  visit.decision = v.getColumn(4).getString();
  visit.event = v.getColumn(5).getInt64();
  visit.gain_s = v.getColumn(6).getDouble();
  visit.penalty_s = v.getColumn(7).getDouble();
  return visit;
}

// The visits of `table` (visits or abandoned_visits, keyed by `id_column`) into their rows;
// a visit whose mission is missing counts as an orphan of that id.
template <typename Row>
void read_visits(SQLite::Database& db, const char* table, const char* id_column,
                 const std::map<std::int64_t, std::size_t>& index, std::vector<Row>& rows,
                 std::vector<std::pair<std::int64_t, std::int64_t>>& orphans) {
  SQLite::Statement v(db, fmt::format("SELECT {0}, poi, clock_s, hour, decision, event, gain_s, "
                                      "penalty_s FROM {1} ORDER BY {0}, poi",
                                      id_column, table));
  while (v.executeStep()) {
    const auto id = v.getColumn(0).getInt64();
    const auto at = index.find(id);
    if (at == index.end()) {
      if (orphans.empty() || orphans.back().first != id) orphans.emplace_back(id, 0);
      ++orphans.back().second;
      continue;
    }
    rows[at->second].visits.push_back(visit_row(v));
  }
}

void read_abandoned(SQLite::Database& db, StoredRows& out) {
  SQLite::Statement m(db,
                      "SELECT id, plan_name, fingerprint, day, stream, start_clock_s, end_clock_s, "
                      "poi_count, visit_count, code, reason, recorded_at, checksum FROM "
                      "abandoned_missions ORDER BY id");
  std::map<std::int64_t, std::size_t> index;
  while (m.executeStep()) {
    AbandonedRow r;
    r.id = m.getColumn(0).getInt64();
    r.plan_name = m.getColumn(1).getString();
    r.fingerprint = m.getColumn(2).getString();
    r.day = m.getColumn(3).getInt64();
    r.stream = m.getColumn(4).getInt64();
    r.start_clock_s = m.getColumn(5).getDouble();
    r.end_clock_s = m.getColumn(6).getDouble();
    r.poi_count = m.getColumn(7).getInt64();
    r.visit_count = m.getColumn(8).getInt64();
    r.code = m.getColumn(9).getString();
    r.reason = m.getColumn(10).getString();
    r.recorded_at = m.getColumn(11).getString();
    if (!m.getColumn(12).isNull()) r.checksum = m.getColumn(12).getInt64();
    index[r.id] = out.abandoned.size();
    out.abandoned.push_back(std::move(r));
  }
  read_visits(db, "abandoned_visits", "abandoned_id", index, out.abandoned, out.abandoned_orphans);
}

}  // namespace

StoredRows read_rows(SQLite::Database& db, int version) {
  StoredRows out;
  // One read transaction, so a concurrent writer cannot slip a mission in between the two
  // queries (WAL readers see one snapshot); inside the caller's, when it has one (migration,
  // repair).
  std::optional<SQLite::Transaction> snapshot;
  if (sqlite3_get_autocommit(db.getHandle()) != 0)
    snapshot.emplace(db, SQLite::TransactionBehavior::DEFERRED);
  const std::string visit_count =
      version >= 2 ? "visit_count"
                   : "(SELECT count(*) FROM visits WHERE visits.mission_id = missions.id)";
  const std::string stream = version >= 2 ? "stream" : "0";
  const std::string checksum = version >= 4 ? "checksum" : "NULL";
  SQLite::Statement m(db, fmt::format("SELECT id, plan_name, fingerprint, day, start_clock_s, "
                                      "end_clock_s, daily_penalty_s, reset, recorded_at, {}, {}, "
                                      "{} FROM missions ORDER BY id",
                                      visit_count, stream, checksum));
  std::map<std::int64_t, std::size_t> index;
  while (m.executeStep()) {
    MissionRow r;
    r.id = m.getColumn(0).getInt64();
    r.plan_name = m.getColumn(1).getString();
    r.fingerprint = m.getColumn(2).getString();
    r.day = m.getColumn(3).getInt64();
    r.start_clock_s = m.getColumn(4).getDouble();
    r.end_clock_s = m.getColumn(5).getDouble();
    r.daily_penalty_s = m.getColumn(6).getDouble();
    r.reset = m.getColumn(7).getInt64();
    r.recorded_at = m.getColumn(8).getString();
    r.visit_count = m.getColumn(9).getInt64();
    r.stream = m.getColumn(10).getInt64();
    if (!m.getColumn(11).isNull()) r.checksum = m.getColumn(11).getInt64();
    index[r.id] = out.missions.size();
    out.missions.push_back(std::move(r));
  }
  read_visits(db, "visits", "mission_id", index, out.missions, out.orphans);
  if (version >= 7) read_abandoned(db, out);
  if (snapshot) snapshot->commit();
  return out;
}

namespace {

VisitRow visit_row_of(const policies::VisitOutcome& v) {
  return {
      v.poi,           v.clock_s, v.hour,     v.decision == policies::Decision::go ? "go" : "wait",
      v.event ? 1 : 0, v.gain_s,  v.penalty_s};
}

policies::VisitOutcome visit_of(const VisitRow& v) {
  policies::VisitOutcome visit;
  visit.poi = static_cast<int>(v.poi);
  visit.clock_s = v.clock_s;
  visit.hour = static_cast<int>(v.hour);
  visit.decision = v.decision == "go" ? policies::Decision::go : policies::Decision::wait;
  visit.event = v.event != 0;
  visit.gain_s = v.gain_s;
  visit.penalty_s = v.penalty_s;
  return visit;
}

}  // namespace

MissionRow row_of(const MissionRecord& m, std::int64_t id, const std::string& recorded_at) {
  MissionRow r;
  r.id = id;
  r.plan_name = m.plan_name;
  r.fingerprint = m.fingerprint;
  r.day = m.day;
  r.start_clock_s = m.start_clock_s;
  r.end_clock_s = m.end_clock_s;
  r.daily_penalty_s = m.daily_penalty_s;
  r.reset = m.reset ? 1 : 0;
  r.recorded_at = recorded_at;
  r.visit_count = static_cast<std::int64_t>(m.visits.size());
  r.stream = static_cast<std::int64_t>(m.stream);
  for (const auto& v : m.visits) r.visits.push_back(visit_row_of(v));
  return r;
}

AbandonedRow row_of(const AbandonedMission& m, std::int64_t id, const std::string& recorded_at) {
  AbandonedRow r;
  r.id = id;
  r.plan_name = m.plan_name;
  r.fingerprint = m.fingerprint;
  r.day = m.day;
  r.stream = static_cast<std::int64_t>(m.stream);
  r.start_clock_s = m.start_clock_s;
  r.end_clock_s = m.end_clock_s;
  r.poi_count = m.poi_count;
  r.visit_count = static_cast<std::int64_t>(m.visits.size());
  r.code = std::string(to_string(m.code));
  r.reason = m.reason;
  r.recorded_at = recorded_at;
  for (const auto& v : m.visits) r.visits.push_back(visit_row_of(v));
  return r;
}

AbandonedMission record_of(const AbandonedRow& r) {
  AbandonedMission m;
  m.id = r.id;
  m.plan_name = r.plan_name;
  m.fingerprint = r.fingerprint;
  m.day = static_cast<int>(r.day);
  m.stream = static_cast<std::uint64_t>(r.stream);
  m.start_clock_s = r.start_clock_s;
  m.end_clock_s = r.end_clock_s;
  m.poi_count = r.poi_count;
  m.code = error_code_named(r.code).value_or(ErrorCode::internal);
  m.reason = r.reason;
  m.recorded_at = r.recorded_at;
  for (const auto& v : r.visits) m.visits.push_back(visit_of(v));
  return m;
}

MissionRecord record_of(const MissionRow& r) {
  MissionRecord m;
  m.id = r.id;
  m.plan_name = r.plan_name;
  m.fingerprint = r.fingerprint;
  m.day = static_cast<int>(r.day);
  m.stream = static_cast<std::uint64_t>(r.stream);
  m.start_clock_s = r.start_clock_s;
  m.end_clock_s = r.end_clock_s;
  m.daily_penalty_s = r.daily_penalty_s;
  m.reset = r.reset != 0;
  m.recorded_at = r.recorded_at;
  for (const auto& v : r.visits) m.visits.push_back(visit_of(v));
  return m;
}

namespace {

std::uint32_t crc32_of(const std::string& text) {
  return static_cast<std::uint32_t>(
      ::crc32(0L, reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size())));
}

void append_visits(fmt::memory_buffer& text, const std::vector<VisitRow>& visits) {
  for (const auto& v : visits)
    fmt::format_to(std::back_inserter(text), "{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1e", v.poi,
                   v.clock_s, v.hour, v.decision, v.event, v.gain_s, v.penalty_s);
}

}  // namespace

// The canonical text: every column in a fixed order, doubles in their shortest exact form (fmt
// "{}" round-trips), fields separated by a byte that never occurs in them unescaped.
std::uint32_t checksum(const MissionRow& r) {
  fmt::memory_buffer text;
  fmt::format_to(std::back_inserter(text),
                 "mission\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1e",
                 r.id, r.plan_name, r.fingerprint, r.day, r.start_clock_s, r.end_clock_s,
                 r.daily_penalty_s, r.reset, r.recorded_at, r.visit_count, r.stream);
  append_visits(text, r.visits);
  return crc32_of(fmt::to_string(text));
}

// The same canonical text, behind its own tag, so an abandoned row never checks as a mission's.
std::uint32_t checksum(const AbandonedRow& r) {
  fmt::memory_buffer text;
  fmt::format_to(
      std::back_inserter(text),
      "abandoned\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1e", r.id,
      r.plan_name, r.fingerprint, r.day, r.stream, r.start_clock_s, r.end_clock_s, r.poi_count,
      r.visit_count, r.code, r.reason, r.recorded_at);
  append_visits(text, r.visits);
  return crc32_of(fmt::to_string(text));
}

// Each value as schema version 4 first wrote it: text, whole numbers, doubles in fmt's shortest
// exact form, H = inf as "inf".
std::uint32_t checksum(const SettingsRow& row) {
  std::string text = "settings";
  for (const auto& [name, value] : row.values) {
    text += '\x1f';
    if (const auto* d = std::get_if<double>(&value.data))
      text += fmt::format("{}", *d);
    else
      text += settings::to_text(value);
  }
  return crc32_of(text);
}

}  // namespace staygo::storage::rows
