#pragma once
// One mission flown a decision at a time with the flight model, for a caller that decides from
// outside (the Python RL environment): sim::MissionFlow (mission_flow.hpp) with the modelled
// vehicle, as fly_mission and the MAVLink executor fly it.
#include "sim/mission_flow.hpp"

namespace staygo::sim {

//   MissionStepper m(setup, events, request, result);   // takeoff, up to the first decision
//   while (!m.done()) m.apply(decide(m.visit()));       // each apply flies to the next one
//
// `result` (visits, timeline, and at the end the times) is filled as the mission goes.
class MissionStepper {
 public:
  MissionStepper(const MissionSetup& setup, const EventSource& events,
                 const MissionRequest& request, MissionResult& result)
      : flow_(setup, ModelledFlight(setup, events), request, result) {}

  bool done() const { return flow_.done(); }
  // The visit awaiting its decision (while !done()).
  const policies::VisitContext& visit() const { return flow_.visit(); }
  // The decision at visit(): the POI's outcome (valid until the next apply), having flown on
  // to the next decision, or landed after the last POI.
  const policies::VisitOutcome& apply(policies::Decision decision) { return flow_.apply(decision); }

 private:
  MissionFlow<ModelledFlight> flow_;
};

}  // namespace staygo::sim
