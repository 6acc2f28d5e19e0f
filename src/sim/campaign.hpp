#pragma once
// A campaign: the same mission flown every day of a trace by one policy, with the Oracle
// flown on the same events for the relative increase (RI, paper-setup §6).
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "sim/simulator.hpp"

namespace staygo::world {
class World;
class Trace;
}  // namespace staygo::world

namespace staygo::sim {

struct DayRow {
  int trace = 0;
  int day = 0;
  double start_clock_s = 0;
  double mission_time_s = 0;
  double oracle_time_s = 0;
  double ri_percent = 0;  // (T - T_oracle) / T_oracle, in %
  double daily_penalty_s = 0;
  bool reset = false;
  int go_count = 0;
  int event_count = 0;
};

// Appends the row as CSV fields and a newline: trace,day,start_clock_s,mission_time_s,
// oracle_time_s,ri_percent,reset,daily_penalty_s,go_count,event_count (times %.6f), as the
// reproduction's and the benchmark's CSVs write it.
void append_csv_fields(std::string& out, const DayRow& row);

// RI (paper-setup §5): how much longer a mission took than the oracle's on the same events, in %.
inline double relative_increase_percent(double mission_time_s, double oracle_time_s) {
  return 100.0 * (mission_time_s - oracle_time_s) / oracle_time_s;
}

struct CampaignRequest {
  double start_clock_s = 0;
  int trace_index = 0;  // also the policy's random stream
  int last_day = 0;     // days first_day..last_day are flown (a learner needs them all)
  int first_day = 0;    // > 0 only to continue a campaign whose earlier days the policy saw
};

// Flies the oracle beside the policy, on the same events.
std::vector<DayRow> run_campaign(const MissionSetup& setup, const world::World& world,
                                 const world::Trace& trace, policies::Policy& policy,
                                 const CampaignRequest& request);
// The same campaign with the oracle's mission times already flown (oracle_campaign on the same
// setup, world, trace and request): one value per day first_day..last_day.
std::vector<DayRow> run_campaign(const MissionSetup& setup, const world::Trace& trace,
                                 policies::Policy& policy, const CampaignRequest& request,
                                 std::span<const double> oracle_time_s);

// The oracle's mission time on each day first_day..last_day. It depends on the setup, world,
// trace, start clock and days only (not on the policy, nor on the random stream).
std::vector<double> oracle_campaign(const MissionSetup& setup, const world::World& world,
                                    const world::Trace& trace, const CampaignRequest& request);

// Oracle campaigns flown once each and shared by every policy flown on the same setup, world,
// trace and days (a sweep flies many policies against one oracle). Thread-safe: the first
// caller of a key flies it, others wait for it.
class SharedOracle {
 public:
  explicit SharedOracle(std::size_t keys)
      : once_(std::make_unique<std::once_flag[]>(keys)), times_(keys) {}
  // The key names (setup, world, trace, request); the caller keeps that mapping one-to-one.
  std::span<const double> times(std::size_t key, const MissionSetup& setup,
                                const world::World& world, const world::Trace& trace,
                                const CampaignRequest& request) {
    std::call_once(once_[key],
                   [&] { times_[key] = oracle_campaign(setup, world, trace, request); });
    return times_[key];
  }
  // The same for times the caller forms (from another key's, say: never from this key's).
  template <class Compute>
  std::span<const double> times(std::size_t key, Compute&& compute) {
    std::call_once(once_[key], [&] { times_[key] = compute(); });
    return times_[key];
  }

 private:
  std::unique_ptr<std::once_flag[]> once_;
  std::vector<std::vector<double>> times_;
};

}  // namespace staygo::sim
