#pragma once
// The kinematic model's timings as plain functions (what make_kinematic_model() wraps), for
// tests and tools that want one profile without the FlightModel interface.
#include "flight/params.hpp"

namespace staygo::flight {

// A third decision besides wait and go (measured by `staygo bench --speed-choice`, not flown):
// go at a slower horizontal speed until the result is in. The vehicle is sent toward wp_{i+1}
// (leg_m away) at speed_mps (MAV_CMD_DO_CHANGE_SPEED before the go); proc_s after the go
// command (counted as penalty_time_s counts it) it is either sped up to WPNAV_SPEED toward
// wp_{i+1} (no event) or told back to wp_i at WPNAV_SPEED (an event). With speed_mps =
// WPNAV_SPEED these are the leg and the penalty of a plain go.
struct SlowGoTimes {
  double arrival_s = 0;  // no event: from the go command until the arrival rule holds at wp_{i+1}
  double return_s = 0;   // an event: from the return command until it holds at wp_i again
};
SlowGoTimes guided_slow_go_times(const FlightParams& p, double leg_m, double proc_s,
                                 double speed_mps);
SlowGoTimes auto_slow_go_times(const FlightParams& p, double leg_m, double proc_s,
                               double speed_mps);

// GUIDED: GuidedMotion (flight/motion.hpp) flown at 400 Hz until the arrival rule holds.
double guided_leg_time_s(const FlightParams& p, double distance_m);
double guided_penalty_time_s(const FlightParams& p, double leg_m, double proc_s);
// Takeoff (both profiles): takeoff_delay_s, then the vertical shaper climbs to mission_alt_m
// until within 0.3 m and under 0.2 m/s.
double guided_takeoff_time_s(const FlightParams& p);
// LAND mode from hover at mission_alt_m until the land detector reports landed.
double land_mode_time_s(const FlightParams& p);
// AUTO: AutoNavigator (flight/auto_motion.hpp) flown at 400 Hz until the arrival rule holds.
// A leg from its command, as the SITL table times it: STAYGO_AUTO_START_DELAY +
// auto_leg_flight_time_s.
double auto_leg_time_s(const FlightParams& p, double distance_m);
// The S-curve leg from a hover alone, without the start delay.
double auto_leg_flight_time_s(const FlightParams& p, double distance_m);
// The penalty in a mission (FlightModel::penalty_time_s): the return commanded proc_s after the
// go command, the vehicle having left STAYGO_AUTO_START_DELAY after that command.
double auto_penalty_time_s(const FlightParams& p, double leg_m, double proc_s);
// The penalty as the SITL table times it: the return commanded proc_s after the vehicle
// started toward wp_{i+1} (= auto_penalty_time_s at proc_s + STAYGO_AUTO_START_DELAY).
double auto_penalty_after_leaving_s(const FlightParams& p, double leg_m, double proc_s);

}  // namespace staygo::flight
