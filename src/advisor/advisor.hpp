#pragma once
// The onboard advisor (issue "The onboard advisor"): the learned policy of the simulator, with
// its experience kept in a store (storage/store.hpp) across missions and power cycles.
//
// The advisor wraps the simulator's policies::LearnedPolicy: opening a store replays every
// stored mission through it (begin_mission, end_mission), so the memory, the estimator and the
// reset detector are the simulator's code, not a second implementation.
//
//   auto advisor = advisor::Advisor::open("exp.db");          // or storage::OpenOptions{...}
//   auto estimates = advisor->begin_mission(setup, start_clock_s);
//   for each POI:  auto advice = advisor->decide(poi, clock_s);   // stay or go
//                  advisor->record_visit(poi, clock_s, decision, event);
//   auto summary = advisor->end_mission(end_clock_s);          // one transaction
//
// Results are values (Expected / Status); nothing throws across this API.
// decide() does no I/O and allocates nothing (except to describe an error).
// Thread safety: one Advisor per thread (it is one SQLite connection and one policy). Other
// processes and other Advisors may open the same store at the same time: readers see whole
// missions only; writers wait for each other (busy timeout) and each checks, inside its write
// transaction, that its mission comes after the last stored one.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "policies/policy.hpp"
#include "storage/store.hpp"

namespace staygo::mission {
struct Plan;
}
namespace staygo::sim {
class MissionSetup;
struct MissionLog;
}  // namespace staygo::sim
namespace staygo::learning {
struct Entry;
}

namespace staygo::advisor {

// p̂ and the decision for one POI at one hour of the mission's context.
struct Estimate {
  int poi = 0;
  int hour = 0;
  double p = 0;  // NaN without experience
  policies::Decision decision = policies::Decision::wait;
};

struct MissionEstimates {
  int day = 0;                      // the campaign day of the mission begun
  std::int64_t missions = 0;        // stored missions the experience comes from
  bool has_experience = false;      // false: no relevant entries, the drone waits everywhere
  std::vector<int> hours;           // the context's hours, in visiting order
  std::vector<Estimate> estimates;  // POI-major, hours in context order
};

struct Advice {
  policies::Decision decision = policies::Decision::wait;
  int hour = 0;
  double p = 0;          // p̂ at that hour; NaN without experience
  double gain_s = 0;     // saved by going when no event follows
  double penalty_s = 0;  // lost by going when an event follows
  // (1 - p̂) gain - p̂ penalty: the expected time saved by going (NaN without experience).
  double expected_gain_s = 0;
};

struct MissionSummary {
  std::int64_t id = 0;  // in the store
  int day = 0;
  std::size_t visits = 0;
  double daily_penalty_s = 0;
  bool reset = false;  // the detector fired: the memory now holds this mission only
};

struct AbandonedSummary {
  std::int64_t id = 0;  // in the store's abandoned missions
  int day = 0;
  std::size_t visits = 0;  // the results it had when it ended
  ErrorCode code = ErrorCode::internal;
};

class Advisor {
 public:
  // Opens (or creates) the store and replays its missions. Errors name the file.
  static Expected<Advisor> open(const std::string& path, const storage::OpenOptions& options = {});

  Advisor(Advisor&&) noexcept;
  Advisor& operator=(Advisor&&) noexcept;
  ~Advisor();

  const storage::Settings& settings() const;
  const std::string& path() const;
  std::int64_t mission_count() const;
  // Replay notes, e.g. a stored reset flag the detector no longer agrees with.
  const std::vector<std::string>& warnings() const;
  // The experience memory as it stands, oldest first.
  std::vector<learning::Entry> experience() const;
  Expected<std::vector<storage::MissionRecord>> missions() const;

  // Fits the estimator for the mission (the setup's plan, start clock) and returns p̂ and the
  // decision for every POI and context hour. day: default the day after the last stored
  // mission (0 for the first). stream: the campaign's random stream (seeds reset2). The setup
  // is copied. A plan other than the store's is refused.
  Expected<MissionEstimates> begin_mission(const sim::MissionSetup& setup, double start_clock_s,
                                           std::optional<int> day = std::nullopt,
                                           std::uint64_t stream = 0);
  // Stay or go at `poi` (1-based), sensing having started at clock_s. Needs a begun mission.
  Expected<Advice> decide(int poi, double clock_s) const;
  // What happened at the POI: in visiting order, clock times never going backwards.
  Status record_visit(int poi, double clock_s, policies::Decision decision, bool event);
  // Closes the mission: daily penalty, detector, memory, and the store in one transaction.
  // Every POI must have been recorded. On failure the store and the memory are unchanged and
  // the mission stays open (record_visit / end_mission may be retried, or abandon_mission()).
  Expected<MissionSummary> end_mission(double end_clock_s);
  // Closes the open mission recording nothing (advise's look-ahead, a mission never flown).
  void abandon_mission();
  // Closes the open mission as abandoned (fly ended it without completing it: `why` is the
  // executor's error, its code and one-line message): recorded in the store with its start, the
  // clock it ended at (`end_clock_s`, at least the last recorded visit's), and the results
  // recorded so far, in one transaction. It is not learned from: the policy is rebuilt from the
  // stored complete missions, so the next mission is decided exactly as if this one had never
  // begun (the adaptive policy has already seen its results in flight). A failed write is the
  // error; the mission is closed either way.
  Expected<AbandonedSummary> abandon_mission(const Error& why, double end_clock_s);
  Expected<std::vector<storage::AbandonedMission>> abandoned_missions() const;

  // A whole mission log (staygo record): checked against the plan and the store, then closed
  // as end_mission does. `source` names the log in errors.
  Expected<MissionSummary> record_log(const sim::MissionLog& log, const mission::Plan& plan,
                                      const std::string& source);

  // The advisor as a simulator policy (staygo run --db): begin_mission/decide/end_mission as
  // the simulator calls them; each closed mission is stored. A store failure cannot travel
  // through policies::Policy, so it is kept: check policy_status() after the campaign (after a
  // failure the policy keeps learning in memory but stores nothing more).
  policies::Policy& policy();
  Status policy_status() const;

  struct Impl;

 private:
  explicit Advisor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;  // stable address: policy() refers to it across moves
};

}  // namespace staygo::advisor
