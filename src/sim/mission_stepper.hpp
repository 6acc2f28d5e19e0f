#pragma once
// One mission flown a decision at a time, for a caller that decides from outside (the Python
// RL environment): fly_mission (simulator.hpp) is this loop, so both fly the same code.
#include "core/text.hpp"
#include "sim/simulator.hpp"

namespace staygo::sim {

namespace detail {

// Appends to the timeline only when asked; the branch is cheap next to the visit's work.
struct Recorder {
  std::vector<TimelineEvent>* out;
  void operator()(EventKind kind, int poi, double clock_s, std::string_view detail = {}) const {
    if (out) out->push_back({kind, poi, clock_s, detail});
  }
};

}  // namespace detail

//   MissionStepper m(setup, events, request, result);   // takeoff, up to the first decision
//   while (!m.done()) m.apply(decide(m.visit()));       // each apply flies to the next one
//
// `result` (visits, timeline, and at the end the times) is filled as the mission goes.
class MissionStepper {
 public:
  MissionStepper(const MissionSetup& setup, const EventSource& events,
                 const MissionRequest& request, MissionResult& result);
  bool done() const { return poi_ > poi_count_; }
  // The visit awaiting its decision (while !done()).
  const policies::VisitContext& visit() const { return visit_; }
  // The decision at visit(): the POI's outcome (valid until the next apply), having flown on
  // to the next decision, or landed after the last POI.
  const policies::VisitOutcome& apply(policies::Decision decision);

 private:
  void arrive();  // sensing at POI poi_, up to its decision
  void land();

  const MissionSetup* setup_;
  const EventSource* events_;
  MissionResult* result_;
  std::vector<TimelineEvent>* timeline_;  // null: no timeline
  int poi_count_;
  int poi_ = 1;
  double t_ = 0;         // the drone reaches POI poi_ (or home)
  double ready_at_ = 0;  // it may start sensing (waiting for the previous result)
  bool arrival_logged_ = false;
  double sense_end_ = 0;
  policies::VisitContext visit_;
};

// Defined inline (apply and arrive forced): fly_mission runs them in its own loop. Out of line,
// fly_mission took 19 % more instructions (callgrind, staygo run --policy go, 4 traces).
inline MissionStepper::MissionStepper(const MissionSetup& setup, const EventSource& events,
                                      const MissionRequest& request, MissionResult& result)
    : setup_(&setup),
      events_(&events),
      result_(&result),
      timeline_(request.with_timeline ? &result.timeline : nullptr),
      poi_count_(static_cast<int>(setup.plan().poi_count())) {
  result.visits.clear();
  result.timeline.clear();
  result.start_clock_s = request.start_clock_s;
  const detail::Recorder record{timeline_};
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

[[gnu::always_inline]] inline void MissionStepper::arrive() {
  const detail::Recorder record{timeline_};
  if (!arrival_logged_) record(EventKind::arrive, poi_, t_);
  const double sense_start = ready_at_ > t_ ? ready_at_ : t_;
  record(EventKind::sense_start, poi_, sense_start);
  sense_end_ = sense_start + setup_->tasks().sense_s;
  record(EventKind::sense_end, poi_, sense_end_);
  const LegCost& leg = setup_->leg_after(poi_);
  visit_ = {poi_, sense_start, hour_of(sense_start), leg.gain_s, leg.penalty_s};
}

[[gnu::always_inline]] inline const policies::VisitOutcome& MissionStepper::apply(
    policies::Decision decision) {
  const detail::Recorder record{timeline_};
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
  if (decision == policies::Decision::wait) {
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
  arrival_logged_ = decision == policies::Decision::go && leg.result_after_arrival && !event;
  ++poi_;
  if (done()) {
    land();
  } else {
    arrive();
  }
  return result_->visits.back();
}

inline void MissionStepper::land() {
  const detail::Recorder record{timeline_};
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

}  // namespace staygo::sim
