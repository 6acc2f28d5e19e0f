#include "executor/mission_executor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/text.hpp"
#include "executor/linked_vehicle.hpp"
#include "executor/operator_report.hpp"
#include "mission/plan.hpp"
#include "sim/mission_flow.hpp"

namespace staygo::executor {

namespace ml = staygo::mavlink;

MissionExecutor::MissionExecutor(VehicleLink& link, const sim::MissionSetup& setup,
                                 ExecutorOptions options, Logger log)
    : link_(link), setup_(setup), options_(options), log_(std::move(log)) {}

Expected<sim::MissionResult> MissionExecutor::fly(policies::Policy& policy, Processing& processing,
                                                  const FlightRequest& request) {
  stopped_clock_s_ = request.start_clock_s;
  if (auto valid = validate(options_); !valid) return valid.error();
  const sim::MissionRequest mission{request.start_clock_s, request.day, request.stream, true};
  policy.begin_mission(sim::mission_context(setup_, mission));
  OperatorReport report(link_);
  if (vehicle_mission_ && options_.mode != FlightMode::auto_mission)
    return Error{ErrorCode::invalid_input, "the vehicle's own mission is flown in AUTO only"};
  LinkedVehicle vehicle(link_, setup_, options_, log_, processing, report, request.start_clock_s,
                        vehicle_mission_);
  sim::MissionResult result;
  // The simulator's own state machine (sim::fly_mission flies the same loop).
  sim::MissionFlow<LinkedVehicle&> flow(setup_, vehicle, mission, result);
  const auto observe = [&](const policies::VisitOutcome& visit) {
    report.result(visit.poi, visit.event);
    policy.observe(visit);
  };
  while (!flow.done()) {
    const policies::VisitContext& visit = flow.visit();
    const policies::Decision decision = policy.decide(visit);
    report.decision(visit.poi, decision, estimator_ ? estimator_(visit) : std::nullopt);
    flow.apply(decision, observe);
  }
  stopped_clock_s_ = vehicle.clock_now();
  if (const Status& s = vehicle.status(); !s) {
    report.stopped(s.error());
    processing.cancel();
    if (s.error().code == ErrorCode::pilot_override) {
      // The pilot's choice stands: no BRAKE, no RTL over it; the mission is abandoned.
      log_(fmt::format("mission abandoned: {}; staygo stopped commanding the vehicle",
                       s.error().message));
      return s.error();
    }
    log_(fmt::format("mission aborted: {}", s.error().message));
    // A lost link may still carry commands one way; the autopilot's failsafe does the rest.
    safe_action(link_, vehicle.airborne() || !link_.on_ground(), log_);
    return s.error();
  }
  report.done(result.mission_time_s);
  return result;
}

}  // namespace staygo::executor
