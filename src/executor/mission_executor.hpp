#pragma once
// The mission executor (paper §V-C): flies one mission over MAVLink with the simulator's
// policies and produces the simulator's MissionResult (timeline, visits, mission time).
//
//   VehicleLink link(connection, {}, log);     link.wait_heartbeat();
//   MissionExecutor ex(link, setup, options, log);
//   auto result = ex.fly(policy, processing, {start_clock_s, day, stream});
//
// Sequence: GUIDED (MAV_CMD_DO_SET_MODE, custom mode 4), arm, MAV_CMD_NAV_TAKEOFF (param7 =
// mission altitude), then per POI a position target, arrival by the flight model's rule
// (within arrival_radius_m and slower than arrival_speed_mps, interpolated between telemetry
// samples), sense, decide, wait or go, home, LAND (mode 9), landed (EXTENDED_SYS_STATE
// ON_GROUND or disarmed). Every step is decided by sim::MissionFlow, the state machine
// sim::fly_mission runs too; the executor performs the steps and measures their times.
//
// Coordinates: the plan is x east, y north in metres around its home; the vehicle's
// LOCAL_NED frame is x north, y east, z down around the EKF origin. The executor reads the
// vehicle's local position on the ground before takeoff and targets
//   north = ground_north + (poi.y − home.y), east = ground_east + (poi.x − home.x),
//   down  = ground_down − mission_alt_m,
// so an EKF origin away from the takeoff point does not move the mission.
//
// Failures (link lost, a command refused twice, a phase timing out, the vehicle leaving
// GUIDED or disarming in flight, processing failing) abort: in the air BRAKE, then RTL; on
// the ground armed: disarm. A mode set by someone else (pilot_override) is respected: no BRAKE,
// no RTL. fly() then returns the error; fly_and_record (recorded_flight.hpp) records the mission
// as abandoned.
//
// The operator's ground station sees each decision, result and return, the landing, and a
// WARNING when staygo stops (executor/operator_report.hpp).
#include <functional>
#include <optional>
#include <string>

#include "core/expected.hpp"
#include "executor/executor_options.hpp"
#include "executor/flight_phases.hpp"
#include "executor/mission_items.hpp"
#include "executor/mission_transfer.hpp"
#include "executor/operator_mission.hpp"
#include "executor/processing.hpp"
#include "executor/vehicle_link.hpp"
#include "flight/params.hpp"
#include "mission/plan.hpp"
#include "policies/policy.hpp"
#include "sim/mission_setup.hpp"
#include "sim/simulator.hpp"

namespace staygo::executor {

struct FlightRequest {
  double start_clock_s = 0;
  int day = 0;
  std::uint64_t stream = 0;
};

class MissionExecutor {
 public:
  MissionExecutor(VehicleLink& link, const sim::MissionSetup& setup, ExecutorOptions options,
                  Logger log);
  // Flies the mission. policy.begin_mission, decide and observe (as each result comes in) are
  // called, not end_mission.
  Expected<sim::MissionResult> fly(policies::Policy& policy, Processing& processing,
                                   const FlightRequest& request);
  // The mission clock when the last fly() returned: the start clock plus the vehicle time since
  // the accepted NAV_TAKEOFF (the start clock if the takeoff did not complete). The moment an
  // abandoned mission ended.
  double stopped_clock_s() const { return stopped_clock_s_; }
  // p̂ of the visit just decided, for the operator's ground station (operator_report.hpp);
  // without one the decisions are shown without p̂.
  using Estimator = std::function<std::optional<double>(const policies::VisitContext&)>;
  void set_estimator(Estimator estimator) { estimator_ = std::move(estimator); }
  // AUTO: fly the mission already on the vehicle (the operator's, read by
  // read_operator_mission; the setup made from its plan) instead of uploading one; it must
  // outlive fly(). Null: upload the setup's plan.
  void fly_vehicle_mission(const OperatorMission* mission) { vehicle_mission_ = mission; }

 private:
  VehicleLink& link_;
  const sim::MissionSetup& setup_;
  ExecutorOptions options_;
  Logger log_;
  Estimator estimator_;
  const OperatorMission* vehicle_mission_ = nullptr;
  double stopped_clock_s_ = 0;
};

}  // namespace staygo::executor
