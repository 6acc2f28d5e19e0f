#include "sim/simulator.hpp"

#include "core/text.hpp"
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

namespace {

// Appends to the timeline only when asked; the branch is cheap next to the visit's work.
struct Recorder {
  std::vector<TimelineEvent>* out;
  void operator()(EventKind kind, int poi, double clock_s, std::string_view detail = {}) const {
    if (out) out->push_back({kind, poi, clock_s, detail});
  }
};

}  // namespace

void fly_mission(const MissionSetup& setup, policies::Policy& policy, const EventSource& events,
                 const MissionRequest& request, MissionResult& result) {
  const auto& tasks = setup.tasks();
  const int poi_count = static_cast<int>(setup.plan().poi_count());
  result.visits.clear();
  result.timeline.clear();
  const Recorder record{request.with_timeline ? &result.timeline : nullptr};

  policies::MissionContext context;
  context.plan = &setup.plan();
  context.day = request.day;
  context.stream = request.stream;
  context.start_clock_s = request.start_clock_s;
  context.proc_s = tasks.proc_s;
  policy.begin_mission(context);

  double t = request.start_clock_s;
  record(EventKind::takeoff, 0, t);
  t += setup.takeoff_s();
  record(EventKind::at_altitude, 0, t);
  t += setup.first_leg_s();
  // When the drone may start sensing at the next POI: on arrival, or later if it hovers there
  // waiting for the previous result (procT >= flightT).
  double ready_at = t;
  bool arrival_logged = false;  // already logged while the previous result was pending
  for (int poi = 1; poi <= poi_count; ++poi) {
    const LegCost& leg = setup.leg_after(poi);
    if (!arrival_logged) record(EventKind::arrive, poi, t);
    const double sense_start = ready_at > t ? ready_at : t;
    record(EventKind::sense_start, poi, sense_start);
    const double sense_end = sense_start + tasks.sense_s;
    record(EventKind::sense_end, poi, sense_end);

    policies::VisitContext visit{poi, sense_start, hour_of(sense_start), leg.gain_s, leg.penalty_s};
    const Decision decision = policy.decide(visit);
    const bool event = events.event(poi, visit.hour);
    record(EventKind::decision, poi, sense_end, policies::to_string(decision));
    result.visits.push_back(
        {poi, visit.hour, sense_start, decision, event, leg.gain_s, leg.penalty_s});
    policy.observe(result.visits.back());

    const double result_at = sense_end + tasks.proc_s;
    const std::string_view result_text = event ? "event" : "none";
    if (decision == Decision::wait) {
      record(EventKind::result, poi, result_at, result_text);
      double depart_at = result_at;
      if (event) {
        record(EventKind::action_start, poi, result_at);
        depart_at += tasks.action_s;
        record(EventKind::action_end, poi, depart_at);
      }
      record(EventKind::depart, poi, depart_at);
      t = depart_at + leg.flight_s;
      ready_at = t;
    } else {
      record(EventKind::depart, poi, sense_end);
      const double arrive_next = sense_end + leg.flight_s;
      if (leg.result_after_arrival) {
        record(EventKind::arrive, poi < poi_count ? poi + 1 : 0, arrive_next);
      }
      record(EventKind::result, poi, result_at, result_text);
      if (event) {
        record(EventKind::abort, poi, result_at);
        const double back_at = result_at + leg.penalty_s;
        record(EventKind::back, poi, back_at);
        record(EventKind::action_start, poi, back_at);
        const double action_end = back_at + tasks.action_s;
        record(EventKind::action_end, poi, action_end);
        record(EventKind::depart, poi, action_end);
        t = action_end + leg.flight_s;
        ready_at = t;
      } else {
        t = arrive_next;
        ready_at = leg.result_after_arrival ? result_at : t;
      }
    }
    arrival_logged = decision == Decision::go && leg.result_after_arrival && !event;
  }
  if (!arrival_logged) record(EventKind::arrive, 0, t);
  // The drone may still be waiting for the last result when it reaches home.
  const double land_start = ready_at > t ? ready_at : t;
  record(EventKind::land_start, 0, land_start);
  const double landed = land_start + setup.land_s();
  record(EventKind::landed, 0, landed);

  result.start_clock_s = request.start_clock_s;
  result.end_clock_s = landed;
  result.mission_time_s = landed - request.start_clock_s;
  result.daily_penalty_s = policies::daily_penalty_s(result.visits);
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
