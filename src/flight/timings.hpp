#pragma once
// The kinematic model's timings as plain functions (what make_kinematic_model() wraps), for
// tests and tools that want one profile without the FlightModel interface.
#include "flight/params.hpp"

namespace staygo::flight {

// GUIDED: GuidedMotion (flight/motion.hpp) flown at 400 Hz until the arrival rule holds.
double guided_leg_time_s(const FlightParams& p, double distance_m);
double guided_penalty_time_s(const FlightParams& p, double leg_m, double proc_s);
// Takeoff (both profiles): takeoff_delay_s, then the vertical shaper climbs to mission_alt_m
// until within 0.3 m and under 0.2 m/s.
double guided_takeoff_time_s(const FlightParams& p);
// LAND mode from hover at mission_alt_m until the land detector reports landed.
double land_mode_time_s(const FlightParams& p);
// AUTO: AutoMotion (flight/auto_motion.hpp) flown at 400 Hz until the arrival rule holds.
// A leg as the SITL table times it: STAYGO_AUTO_START_DELAY + auto_leg_flight_time_s.
double auto_leg_time_s(const FlightParams& p, double distance_m);
// The S-curve leg from a hover alone, without the start delay.
double auto_leg_flight_time_s(const FlightParams& p, double distance_m);
double auto_penalty_time_s(const FlightParams& p, double leg_m, double proc_s);

}  // namespace staygo::flight
