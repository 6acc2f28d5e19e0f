#pragma once
// The mission scenarios of paper-setup §4: when the daily mission starts.
//  - a fixed start (the "out" scenario: 08:00), or
//  - a boundary B (out-in: 12:00, in-out: 16:00): t_start is the latest whole second t <= B with
//    t + T*(t)/2 <= B, where T*(t) is the oracle's expected mission time starting at t.
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "sim/mission_setup.hpp"

namespace staygo::world {
class World;
}

namespace staygo::sim {

struct Scenario {
  enum class Kind { fixed_start, half_at_boundary };
  std::string name;
  Kind kind = Kind::fixed_start;
  double clock_s = 0;  // the fixed start, or the boundary
};

// The scenario of that name in a list (the paper's three come from the setup configuration,
// config/paper.toml: out starts 08:00, out-in and in-out have boundaries 12:00 and 16:00).
Expected<Scenario> find_scenario(const std::vector<Scenario>& scenarios, const std::string& name);

// T*(t): each visit contributes its expected time given the oracle's decision and p at the
// visit's hour (on `day` of the world), visits following one another at their expected times.
double expected_oracle_time_s(const MissionSetup& setup, const world::World& world, int day,
                              double start_clock_s);

// The start clock of a scenario, computed from day 0 of the world (its first phase).
Expected<double> scenario_start_clock_s(const Scenario& scenario, const MissionSetup& setup,
                                        const world::World& world);

}  // namespace staygo::sim
