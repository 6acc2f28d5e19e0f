// The checks of meaning over a store's rows (every mission and abandoned mission as stored:
// its plan, visits, values, order and checksum), what repair drops, and integrity_check.
#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/text.hpp"
#include "storage/rows.hpp"
#include "storage/store.hpp"
#include "storage/store_internal.hpp"

namespace staygo::storage {

namespace {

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

}  // namespace

std::optional<std::string> internal::values_problem(const MissionRecord& m) {
  if (m.visits.empty()) return "it has no visits";
  if (m.fingerprint.empty()) return "it names no plan fingerprint";
  if (!std::isfinite(m.daily_penalty_s)) return "a time is not a number";
  return visits_problem(m.start_clock_s, m.end_clock_s, m.visits);
}

std::optional<std::string> internal::abandoned_problem(const AbandonedMission& m) {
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

namespace {

using internal::abandoned_problem;
using internal::corrupt_error;
using internal::values_problem;

std::string mission_where(std::int64_t id, std::int64_t day, double start_clock_s) {
  return fmt::format("mission {} (day {} starting {})", id, day, format_clock(start_clock_s, 0));
}

std::string abandoned_where(std::int64_t id, std::int64_t day, double start_clock_s) {
  return "abandoned " + mission_where(id, day, start_clock_s);
}

// The first raw value of the visits (as stored) outside its column's values: the decision, the
// event, the hour.
std::optional<std::string> raw_visits_problem(const std::vector<rows::VisitRow>& visits) {
  for (const auto& v : visits) {
    if (v.decision != "wait" && v.decision != "go")
      return fmt::format("POI {}: decision '{}' is not wait or go", v.poi, v.decision);
    if (v.event != 0 && v.event != 1)
      return fmt::format("POI {}: event = {} is not 0 or 1", v.poi, v.event);
    if (v.hour < 0 || v.hour > 23)
      return fmt::format("POI {}: hour {} is not 0..23", v.poi, v.hour);
  }
  return std::nullopt;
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
  std::optional<std::string> bad_value = raw_visits_problem(a.visits);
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

}  // namespace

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
      else
        bad_value = raw_visits_problem(m.visits);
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
