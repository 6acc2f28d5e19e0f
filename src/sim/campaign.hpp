#pragma once
// A campaign: the same mission flown every day of a trace by one policy, with the Oracle
// flown on the same events for the relative increase (RI, paper-setup §6).
#include <cstdint>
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

std::vector<DayRow> run_campaign(const MissionSetup& setup, const world::World& world,
                                 const world::Trace& trace, policies::Policy& policy,
                                 const CampaignRequest& request);

}  // namespace staygo::sim
