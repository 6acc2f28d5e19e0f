#include "sim/simulator.hpp"

#include "core/text.hpp"
#include "sim/mission_flow.hpp"
#include "world/trace.hpp"

namespace staygo::sim {

using policies::Decision;

bool TraceDay::event(int poi, int hour) const { return trace_->event(day_, poi, hour); }

std::string_view to_string(EventKind kind) {
  switch (kind) {
    case EventKind::takeoff:
      return "takeoff";
    case EventKind::at_altitude:
      return "at_altitude";
    case EventKind::arrive:
      return "arrive";
    case EventKind::sense_start:
      return "sense_start";
    case EventKind::sense_end:
      return "sense_end";
    case EventKind::decision:
      return "decision";
    case EventKind::depart:
      return "depart";
    case EventKind::result:
      return "result";
    case EventKind::abort:
      return "abort";
    case EventKind::back:
      return "back";
    case EventKind::action_start:
      return "action_start";
    case EventKind::action_end:
      return "action_end";
    case EventKind::land_start:
      return "land_start";
    case EventKind::landed:
      return "landed";
  }
  return "?";
}

void fly_mission(const MissionSetup& setup, policies::Policy& policy, const EventSource& events,
                 const MissionRequest& request, MissionResult& result) {
  policy.begin_mission(mission_context(setup, request));
  MissionFlow<ModelledFlight> mission(setup, ModelledFlight(setup, events), request, result);
  const auto observe = [&policy](const policies::VisitOutcome& visit) { policy.observe(visit); };
  while (!mission.done()) mission.apply(policy.decide(mission.visit()), observe);
}

double mission_time_from_equations(const MissionSetup& setup,
                                   std::span<const policies::VisitOutcome> visits) {
  const auto& tasks = setup.tasks();
  double total_s = setup.takeoff_s() + setup.first_leg_s() + setup.land_s();
  for (const auto& v : visits) {
    const LegCost& leg = setup.leg_after(v.poi);
    const double e = v.event ? 1.0 : 0.0;
    const double d = v.decision == Decision::go ? 1.0 : 0.0;
    total_s += tasks.sense_s + tasks.proc_s + leg.flight_s + e * d * leg.penalty_s -
               (1.0 - e) * d * leg.gain_s + e * tasks.action_s;
  }
  return total_s;
}

}  // namespace staygo::sim
