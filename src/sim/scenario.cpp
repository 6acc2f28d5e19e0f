#include "sim/scenario.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "core/text.hpp"
#include "policies/policy.hpp"
#include "world/world.hpp"

namespace staygo::sim {

Expected<Scenario> find_scenario(const std::vector<Scenario>& scenarios, const std::string& name) {
  std::string known;
  for (const auto& s : scenarios) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  return Error{ErrorCode::invalid_input, fmt::format("unknown scenario '{}' ({})", name, known)};
}

double expected_oracle_time_s(const MissionSetup& setup, const world::World& world, int day,
                              double start_clock_s) {
  const auto& tasks = setup.tasks();
  double t = start_clock_s + setup.takeoff_s() + setup.first_leg_s();
  for (int poi = 1; poi <= static_cast<int>(setup.plan().poi_count()); ++poi) {
    // A NaN or infinite time (a task time that escaped its declaration) has no hour: hour_of()
    // would turn it into a negative index into the world's table. No finite answer exists.
    if (!std::isfinite(t)) return std::numeric_limits<double>::quiet_NaN();
    const LegCost& leg = setup.leg_after(poi);
    const double p = world.p(day, poi, hour_of(t));
    const double d = policies::go_pays(p, leg.gain_s, leg.penalty_s) ? 1.0 : 0.0;
    t += tasks.sense_s + tasks.proc_s + leg.flight_s +
         d * (p * leg.penalty_s - (1 - p) * leg.gain_s) + p * tasks.action_s;
  }
  t += setup.land_s();
  return t - start_clock_s;
}

Expected<double> scenario_start_clock_s(const Scenario& scenario, const MissionSetup& setup,
                                        const world::World& world) {
  if (scenario.kind == Scenario::Kind::fixed_start) return scenario.clock_s;
  if (!std::isfinite(expected_oracle_time_s(setup, world, 0, scenario.clock_s)))
    return Error{
        ErrorCode::invalid_input,
        fmt::format(
            "scenario '{}': the oracle's expected mission time is not a finite number (a task or "
            "flight time is not finite)",
            scenario.name)};
  const double boundary = std::floor(scenario.clock_s);
  // Scan down second by second: T* jumps where a visit crosses an hour, so t + T*(t)/2 is not
  // monotone and bisection could miss the latest solution. A day bounds the scan.
  for (double t = boundary; t > boundary - 86400.0; t -= 1.0) {
    if (t + expected_oracle_time_s(setup, world, 0, t) / 2.0 <= scenario.clock_s) return t;
  }
  return Error{ErrorCode::invalid_input,
               fmt::format("scenario '{}': no start time within a day of {} puts half of the "
                           "mission before the boundary",
                           scenario.name, format_clock(scenario.clock_s, 0))};
}

}  // namespace staygo::sim
