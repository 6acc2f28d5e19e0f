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
#include <string_view>
#include <vector>

#include "core/expected.hpp"
#include "executor/mission_transfer.hpp"
#include "executor/processing.hpp"
#include "executor/vehicle_link.hpp"
#include "flight/params.hpp"
#include "mission/plan.hpp"
#include "policies/policy.hpp"
#include "sim/mission_setup.hpp"
#include "sim/simulator.hpp"

namespace staygo::executor {

// How the legs are flown: GUIDED position targets, or an uploaded AUTO mission (README).
enum class FlightMode { guided, auto_mission };
std::string_view to_string(FlightMode mode);
Expected<FlightMode> parse_flight_mode(std::string_view text);  // "guided" | "auto"

struct ExecutorOptions {
  FlightMode mode = FlightMode::guided;
  // AUTO: each POI's NAV_WAYPOINT hold (param1, s): longer than any stay, so the vehicle waits
  // at a POI until staygo moves the mission on (DO_SET_MISSION_CURRENT), and continues its
  // mission on its own after it if staygo falls silent.
  double auto_hold_s = 3600.0;
  MissionTransferOptions transfer;
  double mission_alt_m = 10.0;
  double arrival_radius_m = 1.0;
  double arrival_speed_mps = 0.2;
  double takeoff_tolerance_m = 0.3;  // takeoff done within this of the altitude ...
  double takeoff_speed_mps = 0.2;    // ... and slower than this vertically
  double telemetry_hz = 50.0;        // LOCAL_POSITION_NED / EXTENDED_SYS_STATE rate asked for
  // A phase (takeoff, leg, landing) that takes longer than factor × expected + margin vehicle
  // seconds has failed.
  double phase_timeout_factor = 3.0;
  double phase_timeout_margin_s = 60.0;
  double process_timeout_s = 600.0;  // vehicle seconds for one --process result
  static ExecutorOptions from(const flight::FlightParams& params);
};
// Every rate and timeout finite and positive (a NaN or infinite one would make a wait endless);
// errors name the field.
Status validate(const ExecutorOptions& options);

struct FlightRequest {
  double start_clock_s = 0;
  int day = 0;
  std::uint64_t stream = 0;
};

// Detects the first moment a pair of quantities (a distance, a speed) are both below their
// thresholds, from samples; the moment is interpolated linearly between the last sample
// where the rule failed and the first where it held. Samples before `not_before_s` are
// ignored.
class ThresholdDetector {
 public:
  ThresholdDetector(double distance_max, double speed_max, double not_before_s)
      : distance_max_(distance_max), speed_max_(speed_max), not_before_s_(not_before_s) {}
  // Returns the crossing time once the rule holds.
  std::optional<double> feed(double t_s, double distance, double speed);

 private:
  double distance_max_, speed_max_, not_before_s_;
  bool have_prev_ = false;
  double prev_t_ = 0, prev_d_ = 0, prev_v_ = 0;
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

 private:
  VehicleLink& link_;
  const sim::MissionSetup& setup_;
  ExecutorOptions options_;
  Logger log_;
  Estimator estimator_;
  double stopped_clock_s_ = 0;
};

// Shared by the executor and calibration: GUIDED, telemetry rates, arm, takeoff.
struct TakeoffTimes {
  double command_s = 0;      // vehicle time the accepted NAV_TAKEOFF was sent
  double at_altitude_s = 0;  // vehicle time the takeoff rule held
  Eigen::Vector3d ground_ned_m = Eigen::Vector3d::Zero();
};
// `before_arming` (if given) runs once the ground position is known, before arming: the AUTO
// mission's upload, so a refused upload aborts on the ground.
Expected<TakeoffTimes> prepare_and_take_off(
    VehicleLink& link, const ExecutorOptions& options, double timeout_s, const Logger& log,
    const std::function<Status(const TakeoffTimes&)>& before_arming = {});

// The AUTO mission of a plan, for a vehicle on the ground at `ground`: item 0 home, items
// 1..N a NAV_WAYPOINT per POI (GLOBAL_RELATIVE_ALT_INT, the mission altitude, hold
// options.auto_hold_s), item N+1 a NAV_WAYPOINT at home (no hold). Positions: the plan's offsets
// from its home (x east, y north) by ArduPilot's flat-earth conversion (Location::offset).
std::vector<mavlink::MissionItemInt> mission_items(const mission::Plan& plan,
                                                   const GlobalSample& ground,
                                                   const ExecutorOptions& options);
// The vehicle's GLOBAL_POSITION_INT (pumping the link up to 10 s for the first one): where an
// AUTO mission's items are placed.
Expected<GlobalSample> wait_global_position(VehicleLink& link);
// A vehicle's mission read back as a plan (staygo fly --mode auto without --plan): every
// NAV_WAYPOINT after item 0 is a POI, except a last one within 1 m of home (the return home);
// x east, y north in metres from item 0 (home). Other items are refused, naming them.
Expected<mission::Plan> plan_from_mission(const std::vector<mavlink::MissionItemInt>& items);
// Waits until the arrival rule holds at `target_ned_m`, for samples from not_before_s on.
Expected<double> wait_arrival(VehicleLink& link, const Eigen::Vector3d& target_ned_m,
                              const ExecutorOptions& options, double not_before_s,
                              double deadline_s, const std::string& what);
// LAND (mode 9) now; returns (command time, landed time).
Expected<std::pair<double, double>> land(VehicleLink& link, double deadline_after_s);
// The safe action after a failure: BRAKE then RTL in the air, disarm on the ground.
void safe_action(VehicleLink& link, bool airborne, const Logger& log);

}  // namespace staygo::executor
