#pragma once
// The experience store (issue "The onboard advisor"): every flown mission, its visits and the
// advisor's settings, in one SQLite file.
//
// Durability: WAL journal with synchronous=FULL (a mission is a few hundred bytes a day, so the
// extra fsync costs nothing and a power cut after "recorded" never loses the mission). A mission
// is written in ONE transaction: a crash at any moment leaves all of it or none of it.
// Safety: a file that is not SQLite, not a staygo store, fails quick_check or comes from a newer
// schema is refused with a message and never written to. A store locked by another writer is
// waited for (busy timeout), then reported (ErrorCode::store_locked, told apart from a corrupt
// store, ErrorCode::store_corrupt).
// Meaning: every open also checks what the rows say (see Problem) and each mission's checksum;
// a store with problems is refused for writing until `repair` drops the bad missions.
// Thread safety: a Store is one connection; use it from one thread at a time. Other processes
// (and other Store objects) may read the same file concurrently; writers are serialised by
// SQLite's lock.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "policies/policy.hpp"
#include "policies/policy_settings.hpp"

namespace SQLite {
class Database;
}

namespace staygo::storage {

// The settings a store is created with and keeps (the stored missions are replayed through
// them, so changing them later would rewrite the past): which learning policy, the learned
// policy's settings and the adaptive policy's (policies/policy_settings.hpp). Written and read back
// through their declarations (store_settings()): a stored value outside its range is refused with
// the words the setup TOML and the command line use.
struct Settings : policies::LearnerSettings {
  // learned | adaptive: the policies that learn from a store (schema version 3 on).
  policies::PolicyKind policy = policies::PolicyKind::learned;
  // The adaptive policy's settings (schema version 5 on, change_prior_count 6 on; a setting an
  // older store has no column for: adaptive_as_flown_before()).
  policies::AdaptiveConfig adaptive;

  bool operator==(const Settings&) const = default;
};
// policy (learned or adaptive), then the learner's settings, then the adaptive policy's.
const settings::Schema<Settings>& store_settings();
// Whether a store setting is one of the adaptive policy's (a column since schema version 5).
bool is_adaptive_setting(const std::string& name);
// The schema version whose settings table first has the column of a setting (1 for the
// learner's, 3 for policy, 5 or 6 for the adaptive policy's).
int column_since(const std::string& name);
// The adaptive settings an older store was flown with where it has no column for them: the
// defaults of the builds before schema version 6 (cell_switch 0.01, change_hazard_mission
// 0.002) and change_prior_count 1e15, i.e. a hazard that is never learnt, as those builds did.
const policies::AdaptiveConfig& adaptive_as_flown_before();
// "tree, H = 12, reset1, opT = 1800 s", or "adaptive" with the settings that differ from the
// declared defaults ("adaptive (cell_switch 0.05)").
std::string describe(const Settings& settings);

struct MissionRecord {
  std::int64_t id = 0;  // assigned by the store
  std::string plan_name;
  std::string fingerprint;  // mission::Plan::fingerprint()
  int day = 0;
  std::uint64_t stream = 0;  // the campaign's random stream (policies::MissionContext::stream)
  double start_clock_s = 0;
  double end_clock_s = 0;
  double daily_penalty_s = 0;
  bool reset = false;       // the anomaly detector reset the memory after this mission
  std::string recorded_at;  // UTC, ISO 8601, assigned by the store
  std::vector<policies::VisitOutcome> visits;  // POIs 1..n in visiting order
};

// A mission `fly` ended without completing it (schema version 7): the pilot took over
// (pilot_override), or it was aborted (link lost, a disarm in flight, a refused command, a phase
// timing out, processing failing), or it flew but could not be stored whole. Kept so an operator
// sees it (`staygo history`); never replayed into the policy: the learned policy learns from
// complete missions (paper-setup §5), and a partial one would weigh the per-hour memory toward
// the POIs flown first (README, "Abandoned missions").
struct AbandonedMission {
  std::int64_t id = 0;  // assigned by the store (its own numbering, apart from the missions')
  std::string plan_name;
  std::string fingerprint;
  int day = 0;               // the campaign day it was flown as (the next mission may fly it again)
  std::uint64_t stream = 0;  // the campaign's random stream
  double start_clock_s = 0;
  double end_clock_s = 0;      // when it ended (mission clock)
  std::int64_t poi_count = 0;  // the plan's POIs; visits holds the first visits.size() of them
  ErrorCode code = ErrorCode::internal;  // why, as the executor returned it (pilot_override, ...)
  std::string reason;                    // the one-line message
  std::string recorded_at;               // UTC, ISO 8601, assigned by the store
  std::vector<policies::VisitOutcome> visits;  // the results known when it ended, POIs 1..k
};

// Schema versions this build knows: 1 (missions, visits, settings), 2 (adds
// missions.visit_count, so a half-written mission is detectable, missions.stream, and a unique
// index on (fingerprint, day, start_clock_s), so a mission cannot be stored twice), 3 (adds
// settings.policy: learned for every older store), 4 (adds a checksum to every mission and
// to the settings; storage/rows.hpp), 5 (adds the adaptive policy's settings: for every older
// store the values it flew the adaptive policy with, adaptive_as_flown_before()) and 6 (adds
// change_prior_count: 1e15 for every older store, whose hazard was never learnt) and 7 (adds
// the abandoned missions, AbandonedMission, with their visits and checksums; empty for an
// older store).
inline constexpr int kSchemaVersion = 7;

enum class OpenMode {
  create_if_missing,  // read-write: creates a new store, migrates an older one
  must_exist,         // read-write: the file must already be a store
  // SQLITE_OPEN_READONLY: never creates, migrates or writes the file. An empty file, a file
  // that is not SQLite, an empty or foreign SQLite database are refused before SQLite opens
  // them. Reads every schema version this build knows. (SQLite itself may leave its -wal and
  // -shm side files beside a store in WAL mode: a reader needs them while a writer may be
  // active; the store's own file is never written.)
  read_only,
};

struct OpenOptions {
  OpenMode mode = OpenMode::create_if_missing;
  int busy_timeout_ms = 5000;
  Settings settings_for_new;  // used only when the store is created
};

// A problem of meaning the store's checks found on open: a mission whose visit count
// disagrees with its visits (a half mission), a visit outside the plan, a value outside its
// range, a checksum that does not match (a change SQLite cannot see), visits without their
// mission, settings outside their ranges.
struct Problem {
  // The mission at fault (dropping it repairs the store); nullopt for the settings, which no
  // repair can fix.
  std::optional<std::int64_t> mission;
  bool abandoned = false;  // `mission` is an abandoned mission's id (AbandonedMission::id)
  std::string
      where;  // "mission 4 (day 3 starting 08:00:00)", "abandoned mission 2 (...)", "settings"
  std::string what;  // "has 25 of its 50 visits"
  std::string message() const { return where + ": " + what; }
};

struct RepairReport {
  std::vector<std::string> dropped;  // one line per dropped mission, with its problems
  std::int64_t missions_left = 0;
};

class Store {
 public:
  // Opens (creating or migrating as needed). ":memory:" gives a private in-memory store.
  static Expected<Store> open(const std::string& path, const OpenOptions& options = {});

  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store();

  const std::string& path() const { return path_; }
  const Settings& settings() const { return settings_; }
  int schema_version() const;

  // Every mission with its visits, oldest first.
  Expected<std::vector<MissionRecord>> missions() const;
  Expected<std::int64_t> mission_count() const;
  // The fingerprint of the plan the store's missions were flown on, if any.
  Expected<std::optional<std::string>> plan_fingerprint() const;

  // Refuses what would corrupt the experience: no visits, POIs not 1..n, clock times going
  // backwards, a mission already stored, a mission not after the last one, another plan.
  Status check_new_mission(const MissionRecord& mission) const;
  // check_new_mission, then the mission and its visits in one transaction. Returns its id.
  Expected<std::int64_t> insert_mission(const MissionRecord& mission);

  // The abandoned missions with their visits, oldest first (none before schema version 7).
  Expected<std::vector<AbandonedMission>> abandoned_missions() const;
  // Refuses what would not mean anything: visits not POIs 1..k of the plan's poi_count, clock
  // times going backwards or past the end, a reason that is empty or not one line, a plan other
  // than the store's. Then the mission and its visits in one transaction. Returns its id.
  Expected<std::int64_t> insert_abandoned(const AbandonedMission& mission);

  // The problems of meaning found when the store was opened (empty: the store is sound). A
  // store with problems opens read-only only; a read-write open is refused.
  const std::vector<Problem>& problems() const { return problems_; }
  bool read_only() const { return read_only_; }
  // "F: 2 problems (the first); `staygo history --check --db F` lists them, ...": one line.
  std::string problem_summary() const;

  // Drops every mission with a problem (and visits without a mission) in one transaction, and
  // says what it dropped. Settings outside their ranges cannot be repaired: refused, nothing
  // changed. The missions that remain are untouched, so they replay as before.
  static Expected<RepairReport> repair(const std::string& path, int busy_timeout_ms = 5000);

  // Every row of every table and the schema version, as text: equal dumps, equal stores.
  Expected<std::string> dump() const;
  // PRAGMA integrity_check, plus the checks of meaning (problems()) run again now.
  Status integrity_check() const;

 private:
  Store() = default;
  static Expected<Store> open_internal(const std::string& path, const OpenOptions& options,
                                       bool refuse_problems);
  Expected<std::vector<Problem>> audit() const;
  Status check_locked(const MissionRecord& mission) const;
  Status check_abandoned_locked(const AbandonedMission& mission) const;
  Error failure(const std::exception& e, const std::string& doing) const;

  std::string path_;
  Settings settings_;
  int busy_timeout_ms_ = 0;
  int version_ = 0;
  bool read_only_ = false;
  std::optional<std::int64_t> settings_checksum_;  // as stored
  std::uint32_t settings_row_checksum_ = 0;        // of the settings row as read
  std::vector<std::string> settings_problems_;     // stored values outside their declarations
  std::vector<Problem> problems_;
  std::unique_ptr<SQLite::Database> db_;
};

}  // namespace staygo::storage
