#include "sim/campaign.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/text.hpp"
#include "policies/static_policies.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::sim {

void append_csv_fields(std::string& out, const DayRow& row) {
  // Without a format string per row: append_fixed writes fmt's {:.6f} bytes, faster.
  append_int(out, row.trace);
  out += ',';
  append_int(out, row.day);
  for (double v : {row.start_clock_s, row.mission_time_s, row.oracle_time_s, row.ri_percent}) {
    out += ',';
    append_fixed(out, v, 6);
  }
  out += row.reset ? ",1," : ",0,";
  append_fixed(out, row.daily_penalty_s, 6);
  out += ',';
  append_int(out, row.go_count);
  out += ',';
  append_int(out, row.event_count);
  out += '\n';
}

namespace {
std::size_t day_count(const CampaignRequest& request) {
  return static_cast<std::size_t>(std::max(0, request.last_day - request.first_day + 1));
}
}  // namespace

std::vector<double> oracle_campaign(const MissionSetup& setup, const world::World& world,
                                    const world::Trace& trace, const CampaignRequest& request) {
  std::vector<double> times_s;
  times_s.reserve(day_count(request));
  policies::OraclePolicy oracle(world);
  MissionResult best;
  for (int day = request.first_day; day <= request.last_day; ++day) {
    const TraceDay events(trace, day);
    const MissionRequest mission{request.start_clock_s, day,
                                 static_cast<std::uint64_t>(request.trace_index), false};
    fly_mission(setup, oracle, events, mission, best);
    times_s.push_back(best.mission_time_s);
  }
  return times_s;
}

std::vector<DayRow> run_campaign(const MissionSetup& setup, const world::World& world,
                                 const world::Trace& trace, policies::Policy& policy,
                                 const CampaignRequest& request) {
  return run_campaign(setup, trace, policy, request, oracle_campaign(setup, world, trace, request));
}

std::vector<DayRow> run_campaign(const MissionSetup& setup, const world::Trace& trace,
                                 policies::Policy& policy, const CampaignRequest& request,
                                 std::span<const double> oracle_time_s) {
  if (oracle_time_s.size() != day_count(request))
    throw std::logic_error("run_campaign: one oracle time per day expected");
  std::vector<DayRow> rows;
  rows.reserve(day_count(request));
  MissionResult flown;
  for (int day = request.first_day; day <= request.last_day; ++day) {
    const TraceDay events(trace, day);
    MissionRequest mission{request.start_clock_s, day,
                           static_cast<std::uint64_t>(request.trace_index), false};
    fly_mission(setup, policy, events, mission, flown);
    policies::MissionOutcome outcome{day, flown.start_clock_s, flown.mission_time_s,
                                     flown.daily_penalty_s, flown.visits};
    const policies::MissionReport report = policy.end_mission(outcome);
    const double best_s = oracle_time_s[static_cast<std::size_t>(day - request.first_day)];

    DayRow row;
    row.trace = request.trace_index;
    row.day = day;
    row.start_clock_s = request.start_clock_s;
    row.mission_time_s = flown.mission_time_s;
    row.oracle_time_s = best_s;
    row.ri_percent = relative_increase_percent(flown.mission_time_s, best_s);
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
