#include "sim/campaign.hpp"

#include <algorithm>

#include "policies/static_policies.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::sim {

std::vector<DayRow> run_campaign(const MissionSetup& setup, const world::World& world,
                                 const world::Trace& trace, policies::Policy& policy,
                                 const CampaignRequest& request) {
  std::vector<DayRow> rows;
  rows.reserve(static_cast<std::size_t>(std::max(0, request.last_day - request.first_day + 1)));
  policies::OraclePolicy oracle(world);
  MissionResult flown;
  MissionResult best;
  for (int day = request.first_day; day <= request.last_day; ++day) {
    const TraceDay events(trace, day);
    MissionRequest mission{request.start_clock_s, day,
                           static_cast<std::uint64_t>(request.trace_index), false};
    fly_mission(setup, policy, events, mission, flown);
    policies::MissionOutcome outcome{day, flown.start_clock_s, flown.mission_time_s,
                                     flown.daily_penalty_s, flown.visits};
    const policies::MissionReport report = policy.end_mission(outcome);
    fly_mission(setup, oracle, events, mission, best);

    DayRow row;
    row.trace = request.trace_index;
    row.day = day;
    row.start_clock_s = request.start_clock_s;
    row.mission_time_s = flown.mission_time_s;
    row.oracle_time_s = best.mission_time_s;
    row.ri_percent = relative_increase_percent(flown.mission_time_s, best.mission_time_s);
    row.daily_penalty_s = flown.daily_penalty_s;
    row.reset = report.memory_reset;
    for (const auto& v : flown.visits) {
      row.go_count += v.decision == policies::Decision::go;
      row.event_count += v.event;
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace staygo::sim
