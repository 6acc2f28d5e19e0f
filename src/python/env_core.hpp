#pragma once
// The reinforcement-learning environment's core (staygo.env.StayGoEnv wraps it): one mission of
// a campaign day per episode, flown by sim::MissionStepper (the simulator's own loop), one
// decision per step. What the agent observes is what a drone knows at a POI: where it is, the
// clock, procT, penaltyT, and the outcomes it saw before at this POI and its neighbours.
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "cli/setup_options.hpp"
#include "policies/static_policies.hpp"
#include "sim/mission_stepper.hpp"
#include "world/trace.hpp"

namespace staygo::python {

struct EnvConfig {
  int history = 5;                // K: outcomes remembered per (POI, hour), the latest days
  double neighbourhood_m = 75.0;  // POIs within this distance are neighbours (8 on the grid)
};

// The observation, in this order (kObservationSize values).
enum Observation : int {
  obs_poi,          // POI index, 1-based
  obs_x_m,          // POI position, metres east of home
  obs_y_m,          // metres north of home
  obs_hour,         // hour of day sensing started
  obs_clock_s,      // seconds since midnight
  obs_proc_s,       // procT
  obs_penalty_s,    // penaltyT of this POI's leg
  obs_gain_s,       // time going saves when no event follows
  obs_rate,         // events / visits remembered at this POI and hour (0 when none)
  obs_visits,       // visits remembered at this POI and hour (0..K)
  obs_near_rate,    // the same pooled over the neighbours at this hour
  obs_near_visits,  // visits remembered there
  obs_today_rate,   // events / visits at the neighbours earlier in this mission
  obs_day,          // campaign day
  kObservationSize
};

class EnvCore {
 public:
  EnvCore(cli::ResolvedSetup setup, int trace, int first_day, EnvConfig config);
  // The oracle and the stepper point into the members: an EnvCore stays where it was made.
  EnvCore(const EnvCore&) = delete;
  EnvCore& operator=(const EnvCore&) = delete;

  // Starts the mission of `day` (default: the day after the last one; after the world's last
  // day, day 0 of the next trace with an empty memory). A new trace also empties the memory.
  void reset(std::optional<int> trace, std::optional<int> day);
  // 0 stay (wait), 1 go. The reward is minus the time until the next decision (or landing).
  double step(int action);

  bool done() const { return !stepper_ || stepper_->done(); }
  const std::array<double, kObservationSize>& observation() const { return obs_; }
  // For the POI of the observation: the world's true p and the oracle's action.
  double p() const { return p_; }
  int oracle_action() const { return oracle_action_; }
  bool last_event() const { return last_event_; }
  int day() const { return day_; }
  int trace() const { return trace_; }
  int poi_count() const { return static_cast<int>(setup_.plan.poi_count()); }
  int day_count() const { return setup_.world->day_count(); }
  double start_clock_s() const { return setup_.start_clock_s; }
  // After the episode: the mission's time, the oracle's on the same events, RI in % as
  // `staygo run` computes them.
  double mission_time_s() const { return result_.mission_time_s; }
  double oracle_time_s() const { return oracle_time_s_; }
  const sim::MissionResult& result() const { return result_; }
  const world::World& world() const { return *setup_.world; }

 private:
  void observe();
  void remember(int poi, int hour, bool event);

  cli::ResolvedSetup setup_;
  EnvConfig config_;
  int trace_;
  int day_;
  bool started_ = false;
  world::Trace events_;
  std::unique_ptr<sim::TraceDay> today_;
  sim::MissionResult result_;
  std::optional<sim::MissionStepper> stepper_;
  policies::OraclePolicy oracle_;
  double clock_s_ = 0;  // of the last decision (or takeoff)
  std::array<double, kObservationSize> obs_{};
  double p_ = 0;
  int oracle_action_ = 0;
  bool last_event_ = false;
  double oracle_time_s_ = 0;
  // Memory of outcomes: per (poi, hour) a ring of the last K (event) and how many there are.
  std::vector<std::uint8_t> ring_;
  std::vector<int> count_;
  std::vector<int> next_;
  std::vector<std::vector<int>> neighbours_;      // per POI (0-based): neighbours, 0-based
  std::vector<int> today_visits_, today_events_;  // per POI this mission (0/1)
};

}  // namespace staygo::python
