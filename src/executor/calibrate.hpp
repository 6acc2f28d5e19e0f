#pragma once
// `staygo calibrate`: flies the paper's V1 manoeuvres on a vehicle and measures the timings a
// flight::FlightModel needs, as a calibration table (kind,leg_m,proc_s,time_s; the format of
// config/calibration/arducopter-sitl-guided-4mps.csv, read by flight::parse_calibration_table):
//  - takeoff: from the accepted NAV_TAKEOFF until within takeoff_tolerance_m of the altitude
//    and slower than takeoff_speed_mps vertically (row leg_m = the altitude);
//  - leg L: hover to hover over L metres (out north, then back: the mean of the two), until
//    the arrival rule holds;
//  - penalty procT: head for a point penalty_leg_m north; procT after that command, command
//    the return; time from the return command until the arrival rule holds at the start;
//  - land: LAND from hover at the altitude until the vehicle reports it is on the ground.
// In AUTO (plan.mode, `calibrate --mode auto`; config/calibration/README.md, "AUTO missions"):
// one mission uploaded on the ground before arming (item 0 home, 1 the start A above the
// takeoff point, then a point B leg_m north per leg and one penalty_leg_m north, every
// waypoint held auto_hold_s so the vehicle never continues on its own), takeoff in GUIDED, then
//  - leg L: hovering in GUIDED, B made current, mode AUTO; from the AUTO command until the
//    arrival rule holds at B; back the same way to A (GUIDED, A current, AUTO): the mean;
//  - penalty procT: hovering at A in GUIDED, the penalty's B made current, mode AUTO; procT
//    after the AUTO command, MAV_CMD_DO_SET_MISSION_CURRENT to A; from that command until the
//    arrival rule holds at A. procT counts from the command, as a mission's does (the result
//    comes procT after the go command) and as FlightModel::penalty_time_s reads a table: the
//    rows equal `timings --profile auto`'s mission_penalty_s; the SITL table's rows count it
//    from the vehicle's departure, STAYGO_AUTO_START_DELAY later (its penalty_s).
#include <iosfwd>
#include <optional>
#include <vector>

#include "core/expected.hpp"
#include "executor/mission_executor.hpp"

namespace staygo::executor {

struct CalibrationRow {
  std::string kind;  // takeoff, land, leg, penalty
  double leg_m = 0;
  std::optional<double> proc_s;
  double time_s = 0;
};

struct CalibrationPlan {
  std::vector<double> legs_m{25, 50, 100};
  std::vector<double> procs_s{2, 4, 6, 8, 10, 12, 14};
  double penalty_leg_m = 50;
  FlightMode mode = FlightMode::guided;
  double timeout_s = 300;  // vehicle seconds for any one manoeuvre
};

Expected<std::vector<CalibrationRow>> calibrate(VehicleLink& link, const ExecutorOptions& options,
                                                const CalibrationPlan& plan, const Logger& log);
void write_calibration_csv(std::ostream& out, const std::vector<CalibrationRow>& rows);

}  // namespace staygo::executor
