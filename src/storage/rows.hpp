#pragma once
// The store's rows as SQLite holds them (internal to the storage module and its tests): the
// raw values, before any interpretation, so a value edited or flipped outside staygo (a
// decision 'gx', an event 7, a POI beyond the plan) is seen as it is, and checksums are
// computed over exactly what is stored.
//
// Checksums (schema version 4): each mission row carries the CRC-32 (zlib) of a canonical text
// of its columns and of all its visits' columns; the settings row carries the CRC-32 of the
// settings. They are written in the same transaction as the rows and checked on every open,
// so a byte changed inside a page (which SQLite's quick_check does not read) is found.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/settings.hpp"

namespace SQLite {
class Database;
}

namespace staygo::storage {
struct Settings;
struct MissionRecord;
struct AbandonedMission;
}  // namespace staygo::storage

namespace staygo::storage::rows {

struct VisitRow {
  std::int64_t poi = 0;
  double clock_s = 0;
  std::int64_t hour = 0;
  std::string decision;  // 'wait' | 'go'
  std::int64_t event = 0;
  double gain_s = 0;
  double penalty_s = 0;
};

struct MissionRow {
  std::int64_t id = 0;
  std::string plan_name;
  std::string fingerprint;
  std::int64_t day = 0;
  double start_clock_s = 0;
  double end_clock_s = 0;
  double daily_penalty_s = 0;
  std::int64_t reset = 0;
  std::string recorded_at;
  std::int64_t visit_count = 0;          // schema >= 2; before: the visits found
  std::int64_t stream = 0;               // schema >= 2; before: 0
  std::optional<std::int64_t> checksum;  // schema >= 3; NULL before the migration filled it
  std::vector<VisitRow> visits;          // ordered by POI
};

// An abandoned mission as stored (schema version 7).
struct AbandonedRow {
  std::int64_t id = 0;
  std::string plan_name;
  std::string fingerprint;
  std::int64_t day = 0;
  std::int64_t stream = 0;
  double start_clock_s = 0;
  double end_clock_s = 0;
  std::int64_t poi_count = 0;
  std::int64_t visit_count = 0;
  std::string code;  // ErrorCode's name
  std::string reason;
  std::string recorded_at;
  std::optional<std::int64_t> checksum;
  std::vector<VisitRow> visits;  // ordered by POI
};

struct StoredRows {
  std::vector<MissionRow> missions;  // ordered by id
  // Visits whose mission row does not exist (mission id -> count).
  std::vector<std::pair<std::int64_t, std::int64_t>> orphans;
  std::vector<AbandonedRow> abandoned;  // ordered by id; empty before schema version 7
  std::vector<std::pair<std::int64_t, std::int64_t>> abandoned_orphans;
};

// The settings row (id = 1) as stored: every declared setting (store_settings()) under its
// name, with the column's value as it is (NULL memory_h: "inf"; before schema 3 the policy is
// learned), and its checksum (schema >= 4, NULL before).
struct SettingsRow {
  std::vector<std::pair<std::string, settings::Value>> values;  // in store_settings() order
  std::optional<std::int64_t> checksum;
};
std::optional<SettingsRow> read_settings(SQLite::Database& db, int version);
// The settings as the store writes them.
SettingsRow row_of(const Settings& settings);
// The stored values read through their declarations, and what is wrong with those that are
// not within them ("memory: 0 is outside 1..1000000 or inf entries"; such a setting keeps its
// default).
std::pair<Settings, std::vector<std::string>> settings_of(const SettingsRow& row);

// Reads every mission and visit (and, from version 7, every abandoned mission and its visits)
// of a store of schema `version` (1..7) as stored. Throws
// SQLite::Exception.
StoredRows read_rows(SQLite::Database& db, int version);

// The mission as the store writes it (decision text, 0/1 flags).
MissionRow row_of(const MissionRecord& mission, std::int64_t id, const std::string& recorded_at);
// The mission as the advisor reads it.
MissionRecord record_of(const MissionRow& row);

// The abandoned mission as the store writes it, and as the store's API reads it (a code that is
// not an ErrorCode's name reads as internal; the checks on open report it).
AbandonedRow row_of(const AbandonedMission& mission, std::int64_t id,
                    const std::string& recorded_at);
AbandonedMission record_of(const AbandonedRow& row);

std::uint32_t checksum(const MissionRow& mission);
std::uint32_t checksum(const AbandonedRow& mission);
std::uint32_t checksum(const SettingsRow& settings);

}  // namespace staygo::storage::rows
