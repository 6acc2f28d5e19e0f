#pragma once
// Time-stepped motion of an ArduCopter flying to GUIDED-mode position targets (paper-setup §2).
//
// How to use:
//  1. Construct with the vehicle parameters and the hover position (x east, y north, z up, m).
//  2. set_position_target() at any time: the kinematic target is re-shaped from its current
//     position, velocity and acceleration (so a new target while moving brakes and turns back).
//  3. Call step(kLoopDt_s) (ArduCopter's 400 Hz loop) and read the state.
//
// Two layers, as in AC_PosControl: a jerk-limited kinematic target (input_pos_xyz: the
// square-root shaper of AP_Math/control.cpp limited by WPNAV_SPEED / WPNAV_ACCEL / PSC_JERK_XY
// horizontally and WPNAV_SPEED_UP/DN / WPNAV_ACCEL_Z / PSC_JERK_Z vertically), and a vehicle
// that tracks it (position P, velocity PI plus the target's acceleration as feed forward, and
// a first-order lag from demanded to achieved acceleration standing in for the lean-angle
// response). The same code is meant to drive a real-time MAVLink vehicle emulator.
#include <Eigen/Core>

#include "flight/params.hpp"

namespace staygo::flight {

inline constexpr double kLoopRateHz = 400.0;  // ArduCopter's main loop
inline constexpr double kLoopDt_s = 1.0 / kLoopRateHz;

// AP_Math/control.cpp's sqrt_controller: linear (gain p) near zero error, sqrt(2·a·e) beyond,
// never overshooting the error within one step of dt (dt <= 0 disables that clamp).
double sqrt_controller(double error, double p, double second_ord_lim, double dt);

// x + dt + dt + ... (n times) exactly as that loop of additions rounds, in O(log) steps: the
// loop's clock, for skipping the cruise without changing a single bit of the time.
double add_repeatedly(double x, double dt, long long n);

// Largest speed (or acceleration) along `direction` within the horizontal limit max_xy and the
// vertical ones (AP_Math kinematic_limit); 0 for a zero direction.
double kinematic_limit(const Eigen::Vector3d& direction, double max_xy, double max_down,
                       double max_up);

// One shaped kinematic axis set (position, velocity, acceleration) in 3D.
struct KinematicState {
  Eigen::Vector3d pos_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
};

class GuidedMotion {
 public:
  GuidedMotion(const FlightParams& params, const Eigen::Vector3d& hover_pos_m);

  // A new position target (GUIDED SET_POSITION_TARGET); takes effect from the next step.
  void set_position_target(const Eigen::Vector3d& target_m);
  // MAV_CMD_DO_CHANGE_SPEED in GUIDED (AC_PosControl::set_max_speed_accel_xy): the shaper's
  // horizontal speed limit from the next step on (WPNAV_SPEED at construction). Above it, the
  // target slows along the shaper's jerk-limited ramp; below it, it speeds up the same way.
  void set_max_speed_xy(double speed_mps) { speed_xy_mps_ = speed_mps; }
  double max_speed_xy() const { return speed_xy_mps_; }
  // Advances the shaper and the vehicle by dt_s (normally kLoopDt_s).
  void step(double dt_s);

  const Eigen::Vector3d& destination_m() const { return destination_m_; }
  const KinematicState& target() const { return target_; }    // shaped kinematic target
  const KinematicState& vehicle() const { return vehicle_; }  // the simulated vehicle
  double time_s() const { return time_s_; }
  // paper-setup §2 arrival rule at the destination: within radius and slower than speed.
  bool arrived(double radius_m, double speed_mps) const;
  bool arrived() const { return arrived(params_.arrival_radius_m, params_.arrival_speed_mps); }

  // The cruise of a long leg in closed form: once target and vehicle fly a steady straight
  // cruise (speed at the limit, no acceleration, no tracking error), every loop step only
  // moves both on by the same v·dt. Skips whole steps of it, keeping the braking distance
  // plus margin_s of cruise ahead, so braking and arrival are integrated as ever. Returns the
  // steps skipped (0 when not cruising steadily or too close), at most max_steps. The clock
  // advances as the skipped steps' additions would (add_repeatedly), so a leg's time is the
  // same to the bit as when integrated step by step.
  long long skip_steady_cruise(double margin_s, long long max_steps = kNoStepLimit);
  static constexpr long long kNoStepLimit = 1LL << 62;

 private:
  void shape_target(double dt_s);
  void track_target(double dt_s);

  FlightParams params_;
  double speed_xy_mps_;
  Eigen::Vector3d destination_m_;
  KinematicState target_;
  KinematicState vehicle_;
  Eigen::Vector2d vel_integrator_mps2_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d accel_demand_mps2_ = Eigen::Vector3d::Zero();
  double time_s_ = 0.0;
};

// ArduCopter's LAND vertical: a descent-rate target, WPNAV_SPEED_DN high up blending into
// LAND_SPEED below LAND_ALT_LOW (sqrt_controller towards LAND_ALT_LOW, as land_run_vertical),
// shaped by WPNAV_ACCEL_Z / PSC_JERK_Z. step() at kLoopDt_s; landed() once the land detector
// has seen the vehicle on the ground for land_detect_delay_s. land_mode_time_s() and the
// MAVLink emulator's LAND mode both fly this.
class LandDescent {
 public:
  LandDescent(const FlightParams& params, double alt_m);
  void step(double dt_s);
  double alt_m() const { return alt_m_; }
  double climb_rate_mps() const { return vel_mps_; }  // up positive
  bool touched_down() const { return alt_m_ <= 0.0; }
  bool landed() const { return touched_down() && on_ground_s_ >= params_.land_detect_delay_s; }

 private:
  FlightParams params_;
  double alt_m_;
  double vel_mps_ = 0.0;
  double accel_mps2_ = 0.0;
  double on_ground_s_ = 0.0;
};

// How fly_until_arrived skips a steady cruise: checked once a simulated second, keeping 5 s of
// cruise ahead of the braking point.
inline constexpr long long kCruiseCheckSteps = 400;
inline constexpr double kCruiseMargin_s = 5.0;

// Runs a GuidedMotion from `start` to `target` until it has arrived (or max_time_s passed:
// a guard against a runaway loop); returns the time taken, or max_time_s.
double fly_until_arrived(GuidedMotion& motion, const Eigen::Vector3d& target_m, double max_time_s);

}  // namespace staygo::flight
