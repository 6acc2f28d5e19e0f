#pragma once
// How the executor flies (`staygo fly`, `staygo calibrate`): GUIDED or AUTO, the arrival and
// takeoff rules, telemetry rate and phase timeouts.
#include <string_view>

#include "core/expected.hpp"
#include "executor/mission_transfer.hpp"
#include "flight/params.hpp"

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

}  // namespace staygo::executor
