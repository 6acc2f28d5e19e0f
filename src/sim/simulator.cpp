#include "sim/simulator.hpp"

#include "core/text.hpp"
#include "sim/mission_stepper.hpp"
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

MissionStepper::MissionStepper(const MissionSetup& setup, const EventSource& events,
                               const MissionRequest& request, MissionResult& result)
    : setup_(&setup),
      events_(&events),
      result_(&result),
      timeline_(request.with_timeline ? &result.timeline : nullptr),
      poi_count_(static_cast<int>(setup.plan().poi_count())) {
  result.visits.clear();
  result.timeline.clear();
  result.start_clock_s = request.start_clock_s;
  const Recorder record{timeline_};
  double t = request.start_clock_s;
  record(EventKind::takeoff, 0, t);
  t += setup.takeoff_s();
  record(EventKind::at_altitude, 0, t);
  t += setup.first_leg_s();
  t_ = t;
  // When the drone may start sensing at the next POI: on arrival, or later if it hovers there
  // waiting for the previous result (procT >= flightT).
  ready_at_ = t;
  if (done()) {
    land();
  } else {
    arrive();
  }
}

void MissionStepper::arrive() {
  const Recorder record{timeline_};
  if (!arrival_logged_) record(EventKind::arrive, poi_, t_);
  const double sense_start = ready_at_ > t_ ? ready_at_ : t_;
  record(EventKind::sense_start, poi_, sense_start);
  sense_end_ = sense_start + setup_->tasks().sense_s;
  record(EventKind::sense_end, poi_, sense_end_);
  const LegCost& leg = setup_->leg_after(poi_);
  visit_ = {poi_, sense_start, hour_of(sense_start), leg.gain_s, leg.penalty_s};
}

const policies::VisitOutcome& MissionStepper::apply(Decision decision) {
  const Recorder record{timeline_};
  const auto& tasks = setup_->tasks();
  const int poi = poi_;
  const LegCost& leg = setup_->leg_after(poi);
  const bool event = events_->event(poi, visit_.hour);
  const double sense_end = sense_end_;
  record(EventKind::decision, poi, sense_end, policies::to_string(decision));
  result_->visits.push_back(
      {poi, visit_.hour, visit_.clock_s, decision, event, leg.gain_s, leg.penalty_s});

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
    t_ = depart_at + leg.flight_s;
    ready_at_ = t_;
  } else {
    record(EventKind::depart, poi, sense_end);
    const double arrive_next = sense_end + leg.flight_s;
    if (leg.result_after_arrival) {
      record(EventKind::arrive, poi < poi_count_ ? poi + 1 : 0, arrive_next);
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
      t_ = action_end + leg.flight_s;
      ready_at_ = t_;
    } else {
      t_ = arrive_next;
      ready_at_ = leg.result_after_arrival ? result_at : t_;
    }
  }
  arrival_logged_ = decision == Decision::go && leg.result_after_arrival && !event;
  ++poi_;
  if (done()) {
    land();
  } else {
    arrive();
  }
  return result_->visits.back();
}

void MissionStepper::land() {
  const Recorder record{timeline_};
  if (!arrival_logged_) record(EventKind::arrive, 0, t_);
  // The drone may still be waiting for the last result when it reaches home.
  const double land_start = ready_at_ > t_ ? ready_at_ : t_;
  record(EventKind::land_start, 0, land_start);
  const double landed = land_start + setup_->land_s();
  record(EventKind::landed, 0, landed);
  result_->end_clock_s = landed;
  result_->mission_time_s = landed - result_->start_clock_s;
  result_->daily_penalty_s = policies::daily_penalty_s(result_->visits);
}

void fly_mission(const MissionSetup& setup, policies::Policy& policy, const EventSource& events,
                 const MissionRequest& request, MissionResult& result) {
  policies::MissionContext context;
  context.plan = &setup.plan();
  context.day = request.day;
  context.stream = request.stream;
  context.start_clock_s = request.start_clock_s;
  context.proc_s = setup.tasks().proc_s;
  policy.begin_mission(context);
  MissionStepper mission(setup, events, request, result);
  while (!mission.done()) policy.observe(mission.apply(policy.decide(mission.visit())));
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
