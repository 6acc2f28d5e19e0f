#pragma once
// The discrete-event mission simulator (paper §III, eqs. 1-2): one mission, one policy, the
// detection events of one day. Yields the mission time and, on request, the full timeline.
//
// At each POI: sense (senseT), decide. Wait: hover until the result (procT), act if an event
// (actionT), fly on. Go: leave at once; the result arrives procT later. No event: fly on. An
// event: abort, fly back (penaltyT), act, fly the whole leg again. If procT >= the leg's
// flight time (paper-setup §8), the drone reaches the next POI first and hovers there until the
// result (it processes one image at a time); an event then costs a whole leg back.
#include <cstdint>
#include <string_view>
#include <vector>

#include "policies/policy.hpp"
#include "sim/mission_setup.hpp"

namespace staygo::world {
class Trace;
}

namespace staygo::sim {

// Whether processing at a POI (at the hour sensing started) yields a detection event.
class EventSource {
 public:
  virtual ~EventSource() = default;
  virtual bool event(int poi, int hour) const = 0;
};

// The events of one day of a trace.
class TraceDay final : public EventSource {
 public:
  TraceDay(const world::Trace& trace, int day) : trace_(&trace), day_(day) {}
  bool event(int poi, int hour) const override;

 private:
  const world::Trace* trace_;
  int day_;
};

// Events given per POI, whatever the hour (validation scenarios, tests).
class FixedEvents final : public EventSource {
 public:
  explicit FixedEvents(std::vector<bool> by_poi) : by_poi_(std::move(by_poi)) {}
  bool event(int poi, int) const override { return by_poi_.at(static_cast<std::size_t>(poi - 1)); }

 private:
  std::vector<bool> by_poi_;
};

enum class EventKind : std::uint8_t {
  takeoff,      // takeoff command on the ground
  at_altitude,  // takeoff done
  arrive,       // arrived at a POI (or, with poi 0, at home)
  sense_start,
  sense_end,
  decision,  // detail: wait | go
  depart,    // leaves a POI towards the next waypoint
  result,    // processing done; detail: event | none
  abort,     // told to return after a wrong go
  back,      // back at the POI after a wrong go
  action_start,
  action_end,
  land_start,
  landed,
};
std::string_view to_string(EventKind kind);

struct TimelineEvent {
  EventKind kind;
  int poi;  // 0 = home
  double clock_s;
  std::string_view detail;  // static text
};

struct MissionResult {
  double start_clock_s = 0;
  double end_clock_s = 0;
  double mission_time_s = 0;
  double daily_penalty_s = 0;
  std::vector<policies::VisitOutcome> visits;
  std::vector<TimelineEvent> timeline;  // filled only when asked for
};

struct MissionRequest {
  double start_clock_s = 0;
  int day = 0;
  std::uint64_t stream = 0;
  bool with_timeline = false;
};

// Flies one mission. `result` is reused across calls to avoid allocation in sweeps.
// Calls policy.begin_mission, decide and observe (when each result comes in), but not
// end_mission (the caller decides when the mission is closed, e.g. after recording it).
// The steps are sim::MissionFlow's (mission_flow.hpp), which the MAVLink executor flies too.
void fly_mission(const MissionSetup& setup, policies::Policy& policy, const EventSource& events,
                 const MissionRequest& request, MissionResult& result);

// Eqs. (1)-(2) evaluated from the visits alone: an independent check of fly_mission.
double mission_time_from_equations(const MissionSetup& setup,
                                   std::span<const policies::VisitOutcome> visits);

}  // namespace staygo::sim
