#pragma once
// One mission flown a decision at a time, for a caller that decides from outside (the Python
// RL environment): fly_mission (simulator.hpp) is this loop, so both fly the same code.
#include "sim/simulator.hpp"

namespace staygo::sim {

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

}  // namespace staygo::sim
