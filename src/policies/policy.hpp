#pragma once
// The decision interface (paper §IV, paper-setup §5). A policy sees only what the drone knows when
// it decides: the plan, the day, the clock, and the flight model's costs. Never the trace.
//
// How a mission drives a policy:
//  1. begin_mission(context) once before takeoff (the learned policy fits its regressor here);
//  2. decide(visit) at every POI, after sensing, in visiting order;
//     observe(outcome) as soon as that POI's result is known: always before the next decide(),
//     since the drone runs one computation at a time (paper-setup §8), so a policy can learn
//     during the mission;
//  3. end_mission(outcome) once after landing, with every visit's decision and event (the
//     learned policy records its experience and runs its anomaly detector here).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/expected.hpp"

namespace staygo::mission {
struct Plan;
}

namespace staygo::policies {

enum class Decision : std::uint8_t { wait = 0, go = 1 };
std::string_view to_string(Decision decision);

struct MissionContext {
  const mission::Plan* plan = nullptr;
  int day = 0;               // campaign day, 0-based
  std::uint64_t stream = 0;  // names the random stream of this campaign (the trace index)
  double start_clock_s = 0;  // seconds since midnight at takeoff
  double proc_s = 0;         // procT of this mission
};

struct VisitContext {
  int poi = 0;         // 1-based, in visiting order
  double clock_s = 0;  // when sensing started, seconds since midnight
  int hour = 0;        // hour of day of clock_s
  double gain_s = 0;   // time saved by going when no event follows (procT; the leg time if shorter)
  double penalty_s = 0;  // time lost by going when an event follows (penaltyT)
};

struct VisitOutcome {
  int poi = 0;
  int hour = 0;
  double clock_s = 0;
  Decision decision = Decision::wait;
  bool event = false;
  double gain_s = 0;
  double penalty_s = 0;
};

struct MissionOutcome {
  int day = 0;
  double start_clock_s = 0;
  double mission_time_s = 0;
  double daily_penalty_s = 0;  // hindsight regret, see daily_penalty_s()
  std::span<const VisitOutcome> visits;
};

struct MissionReport {
  bool memory_reset = false;  // the anomaly detector fired and the memory was reset
};

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  virtual void begin_mission(const MissionContext& /*context*/) {}
  virtual Decision decide(const VisitContext& visit) = 0;
  virtual void observe(const VisitOutcome& /*visit*/) {}
  virtual MissionReport end_mission(const MissionOutcome& /*outcome*/) { return {}; }
  // Between two missions: a copy that goes on exactly as this policy would, in any world
  // (reproduce forks a run into the changing world with it). nullptr, the default, when no copy
  // can: the policy reads something outside itself (the oracle its world) or forks its own way
  // (LearnedPolicy::fork).
  virtual std::unique_ptr<Policy> clone() const { return nullptr; }
};

// The optimal decision with probability p (eqs. 3-5): go iff the expected gain of going
// exceeds its expected penalty by more than 1e-9 s, so a tie waits whatever the last bit.
inline bool go_pays(double p, double gain_s, double penalty_s) {
  return (1.0 - p) * gain_s - p * penalty_s > 1e-9;
}

// The mission's hindsight regret (paper-setup §5, choice): penaltyT where it went and an event
// happened, plus the gain where it waited and no event happened.
double daily_penalty_s(std::span<const VisitOutcome> visits);

}  // namespace staygo::policies
