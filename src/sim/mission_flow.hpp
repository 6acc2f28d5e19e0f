#pragma once
// The wait/go state machine of one mission, written once (paper §III; simulator.hpp says what
// happens at a POI). MissionFlow decides what the drone does next and hands each step to a
// Vehicle that performs it and answers with the times it took:
//  - sim::ModelledFlight (below): the flight model's times, at once (fly_mission, the Python
//    environment through MissionStepper);
//  - the MAVLink executor's vehicle (executor/mission_executor.cpp): each step flown and timed
//    on the vehicle's clock.
// All times are mission clock seconds. A Vehicle provides:
//   double take_off(double command_s);              // -> at altitude; first leg not yet sent
//   double fly_to(int to, double depart_s, double model_s);   // leg to waypoint `to` (0 =
//                                                   //    home) sent; -> departure time
//   double fly_back(int poi, double depart_s, double model_s);  // a wrong go: back to `poi`
//   double arrival();                               // -> arrival at the last leg's target
//   void hold_until(double t_s);                    // hover (sensing, an action) until t_s
//   void start_processing(int poi, int hour, double clock_s, double start_s);
//   ResultSeen await_result(const LegCost* flying); // -> the result; flying: the leg it
//                                                   //    flies meanwhile (null: hovering)
//   std::pair<double, double> land(double not_before_s);  // -> (land start, landed)
//   bool ok() const;                                // false once a step failed
// model_s is the flight model's time for the leg (the simulator's answer, the executor's
// timeout). After a failed step the flow stops (done()); the caller asks the vehicle why.
#include <limits>
#include <utility>

#include "core/text.hpp"
#include "sim/simulator.hpp"

namespace staygo::sim {

// A processing result as the vehicle saw it.
struct ResultSeen {
  bool event = false;
  double at_s = 0;
  bool arrived_first = false;  // flying on, it reached the next waypoint before the result
};

namespace detail {

// Appends to the timeline only when asked; the branch is cheap next to the visit's work.
struct Recorder {
  std::vector<TimelineEvent>* out;
  void operator()(EventKind kind, int poi, double clock_s, std::string_view detail = {}) const {
    if (out) out->push_back({kind, poi, clock_s, detail});
  }
};

struct IgnoreOutcome {
  void operator()(const policies::VisitOutcome&) const {}
};

}  // namespace detail

// What the mission's policy is told at begin_mission, for any front end.
inline policies::MissionContext mission_context(const MissionSetup& setup,
                                                const MissionRequest& request) {
  return {&setup.plan(), request.day, request.stream, request.start_clock_s, setup.tasks().proc_s};
}

//   MissionFlow<V> m(setup, vehicle, request, result);  // takeoff, up to the first decision
//   while (!m.done()) m.apply(decide(m.visit()), on_result);  // each flies to the next one
//
// `result` (visits, timeline, and at the end the times) is filled as the mission goes. The
// vehicle is held as given: by value (the modelled one: its state beside the flow's, which a
// sweep of millions of visits notices) or by reference (MissionFlow<LinkedVehicle&>).
template <class Vehicle>
class MissionFlow {
 public:
  MissionFlow(const MissionSetup& setup, Vehicle vehicle, const MissionRequest& request,
              MissionResult& result);
  bool done() const { return poi_ > poi_count_; }
  // The visit awaiting its decision (while !done()).
  const policies::VisitContext& visit() const { return visit_; }
  // The decision at visit(): on_result(outcome) as soon as the result is in (the policy learns
  // then, before any action or return), then on to the next decision, or landed after the
  // last POI. Returns the POI's outcome (valid until the next apply).
  template <class OnResult = detail::IgnoreOutcome>
  const policies::VisitOutcome& apply(policies::Decision decision, OnResult&& on_result = {});

 private:
  static constexpr double kNotWaiting = -std::numeric_limits<double>::infinity();
  void arrive();  // sensing at POI poi_, up to its decision
  void land();
  void halt() { poi_ = poi_count_ + 1; }  // a step failed: nothing more to fly

  const MissionSetup* setup_;
  Vehicle vehicle_;
  MissionResult* result_;
  std::vector<TimelineEvent>* timeline_;  // null: no timeline
  int poi_count_;
  int poi_ = 1;
  // It may start sensing only then: waiting at this POI for the previous result, which came
  // after the arrival (procT >= flightT, paper-setup §8).
  double ready_at_ = kNotWaiting;
  bool arrival_logged_ = false;  // the arrival at poi_ is already in the timeline
  double sense_end_ = 0;
  policies::VisitContext visit_;
  policies::VisitOutcome unfinished_;  // what apply returns when a step failed before the result
};

template <class Vehicle>
MissionFlow<Vehicle>::MissionFlow(const MissionSetup& setup, Vehicle vehicle,
                                  const MissionRequest& request, MissionResult& result)
    : setup_(&setup),
      vehicle_(static_cast<Vehicle&&>(vehicle)),
      result_(&result),
      timeline_(request.with_timeline ? &result.timeline : nullptr),
      poi_count_(static_cast<int>(setup.plan().poi_count())) {
  result.visits.clear();
  result.timeline.clear();
  result.start_clock_s = request.start_clock_s;
  const detail::Recorder record{timeline_};
  record(EventKind::takeoff, 0, request.start_clock_s);
  const double at_altitude = vehicle_.take_off(request.start_clock_s);
  if (vehicle_.ok()) {
    record(EventKind::at_altitude, 0, at_altitude);
    vehicle_.fly_to(done() ? 0 : 1, at_altitude, setup.first_leg_s());
  }
  if (!vehicle_.ok()) {
    halt();
  } else if (done()) {
    land();
  } else {
    arrive();
  }
}

// In the header, apply and arrive forced inline: fly_mission runs them in its own loop (out of
// line, the stepper took 19 % more instructions: callgrind, staygo run --policy go, 4 traces).
template <class Vehicle>
[[gnu::always_inline]] inline void MissionFlow<Vehicle>::arrive() {
  const detail::Recorder record{timeline_};
  const double arrived = vehicle_.arrival();
  if (!vehicle_.ok()) return halt();
  if (!arrival_logged_) record(EventKind::arrive, poi_, arrived);
  const double sense_start = ready_at_ > arrived ? ready_at_ : arrived;
  record(EventKind::sense_start, poi_, sense_start);
  sense_end_ = sense_start + setup_->tasks().sense_s;
  vehicle_.hold_until(sense_end_);
  if (!vehicle_.ok()) return halt();
  record(EventKind::sense_end, poi_, sense_end_);
  const LegCost& leg = setup_->leg_after(poi_);
  visit_ = {poi_, sense_start, hour_of(sense_start), leg.gain_s, leg.penalty_s};
}

template <class Vehicle>
template <class OnResult>
[[gnu::always_inline]] inline const policies::VisitOutcome& MissionFlow<Vehicle>::apply(
    policies::Decision decision, OnResult&& on_result) {
  const detail::Recorder record{timeline_};
  auto& vehicle = vehicle_;
  const auto& tasks = setup_->tasks();
  const int poi = poi_;
  const int next = poi < poi_count_ ? poi + 1 : 0;
  const LegCost& leg = setup_->leg_after(poi);
  const double sense_end = sense_end_;
  record(EventKind::decision, poi, sense_end, policies::to_string(decision));
  auto& visits = result_->visits;
  // The visit is recorded once its result is in; a step failing before leaves it out.
  bool result_seen = false;
  const auto failed = [&]() -> const policies::VisitOutcome& {
    halt();
    if (result_seen) return visits.back();
    unfinished_ = {poi, visit_.hour, visit_.clock_s, decision, false, leg.gain_s, leg.penalty_s};
    return unfinished_;
  };
  vehicle.start_processing(poi, visit_.hour, visit_.clock_s, sense_end);
  if (!vehicle.ok()) return failed();

  const bool go = decision == policies::Decision::go;
  if (go) {
    record(EventKind::depart, poi, vehicle.fly_to(next, sense_end, leg.flight_s));
    if (!vehicle.ok()) return failed();
  }
  const ResultSeen seen = vehicle.await_result(go ? &leg : nullptr);
  if (!vehicle.ok()) return failed();
  if (seen.arrived_first) record(EventKind::arrive, next, vehicle.arrival());
  record(EventKind::result, poi, seen.at_s, seen.event ? "event" : "none");
  result_seen = true;
  visits.push_back(
      {poi, visit_.hour, visit_.clock_s, decision, seen.event, leg.gain_s, leg.penalty_s});
  on_result(visits.back());

  arrival_logged_ = false;
  ready_at_ = kNotWaiting;
  if (go && !seen.event) {
    // Flying on, or already hovering at the next waypoint waiting for this result.
    arrival_logged_ = seen.arrived_first;
    if (seen.arrived_first) ready_at_ = seen.at_s;
  } else {
    double action_from = seen.at_s;
    if (go) {  // a wrong go: back to the POI for the action
      record(EventKind::abort, poi, seen.at_s);
      vehicle.fly_back(poi, seen.at_s, leg.penalty_s);
      if (!vehicle.ok()) return failed();
      action_from = vehicle.arrival();
      if (!vehicle.ok()) return failed();
      record(EventKind::back, poi, action_from);
    }
    double depart_at = action_from;
    if (seen.event) {
      record(EventKind::action_start, poi, action_from);
      depart_at += tasks.action_s;
      vehicle.hold_until(depart_at);
      if (!vehicle.ok()) return failed();
      record(EventKind::action_end, poi, depart_at);
    }
    record(EventKind::depart, poi, vehicle.fly_to(next, depart_at, leg.flight_s));
    if (!vehicle.ok()) return failed();
  }
  ++poi_;
  if (done()) {
    land();
  } else {
    arrive();
  }
  return visits.back();
}

template <class Vehicle>
inline void MissionFlow<Vehicle>::land() {
  const detail::Recorder record{timeline_};
  const double arrived = vehicle_.arrival();
  if (!vehicle_.ok()) return halt();
  if (!arrival_logged_) record(EventKind::arrive, 0, arrived);
  // The drone may still be waiting for the last result when it reaches home.
  const auto [land_start, landed] = vehicle_.land(ready_at_ > arrived ? ready_at_ : arrived);
  if (!vehicle_.ok()) return halt();
  record(EventKind::land_start, 0, land_start);
  record(EventKind::landed, 0, landed);
  result_->end_clock_s = landed;
  result_->mission_time_s = landed - result_->start_clock_s;
  result_->daily_penalty_s = policies::daily_penalty_s(result_->visits);
}

// The flight model's vehicle: every step takes the MissionSetup's time, at once.
class ModelledFlight {
 public:
  ModelledFlight(const MissionSetup& setup, const EventSource& events)
      : setup_(&setup), events_(&events) {}
  static constexpr bool ok() { return true; }
  double take_off(double command_s) const { return command_s + setup_->takeoff_s(); }
  double fly_to(int, double depart_s, double model_s) {
    arrival_s_ = depart_s + model_s;
    return depart_s;
  }
  double fly_back(int poi, double depart_s, double model_s) {
    return fly_to(poi, depart_s, model_s);
  }
  double arrival() const { return arrival_s_; }
  static void hold_until(double) {}
  void start_processing(int poi, int hour, double, double start_s) {
    event_ = events_->event(poi, hour);
    result_at_s_ = start_s + setup_->tasks().proc_s;
  }
  // Flying on, the model's leg says whether it gets there first (procT >= flightT).
  ResultSeen await_result(const LegCost* flying) const {
    return {event_, result_at_s_, flying && flying->result_after_arrival};
  }
  std::pair<double, double> land(double not_before_s) const {
    return {not_before_s, not_before_s + setup_->land_s()};
  }

 private:
  const MissionSetup* setup_;
  const EventSource* events_;
  double arrival_s_ = 0;
  double result_at_s_ = 0;
  bool event_ = false;
};

}  // namespace staygo::sim
