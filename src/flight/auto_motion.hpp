#pragma once
// Time-stepped motion of an ArduCopter flying an AUTO mission's straight legs (paper-setup §2),
// as AC_WPNav (ArduPilot master, 2025) drives AC_PosControl:
//  - each leg is an S-curve (flight/scurve.hpp) from its origin to the waypoint;
//  - the curve's clock runs at a rate (track_dt_scalar) that slows when the vehicle falls
//    behind its target, filtered with the time constant WPNAV_ACCEL / WPNAV_JERK;
//  - a new current item while the last one is unfinished (MAV_CMD_DO_SET_MISSION_CURRENT)
//    re-initialises the controller at the stopping point (from the vehicle's position and
//    velocity: stopping_distance with PSC_POSXY_P and WPNAV_ACCEL) with zero target velocity,
//    and plans the new S-curve from there: braking and the way back overlap;
//  - the vehicle tracks the target: position error (limited to what the square-root
//    controller maps to WPNAV_SPEED) -> velocity correction by sqrt_controller(PSC_POSXY_P,
//    WPNAV_ACCEL), velocity PI (PSC_VELXY_P/I) plus the target's acceleration, 30 deg lean
//    limit, optional first-order lag STAYGO_ACCEL_TC (default 0, as for GUIDED).
// Legs are flown level; the vehicle holds the target's altitude.
//
// How to use: AutoMotion m(params, hover); m.set_destination(wp); m.step(kLoopDt_s) until
// m.arrived(); set_destination() again at any time for the next (or an earlier) item.
#include <Eigen/Core>

#include <optional>

#include "flight/motion.hpp"
#include "flight/params.hpp"
#include "flight/scurve.hpp"

namespace staygo::flight {

class AutoMotion {
 public:
  AutoMotion(const FlightParams& params, const Eigen::Vector3d& hover_pos_m);

  // The mission's current item becomes a waypoint at dest_m (AC_WPNav::set_wp_destination).
  void set_destination(const Eigen::Vector3d& dest_m);
  // MAV_CMD_DO_CHANGE_SPEED (AC_WPNav::set_speed_NE): the horizontal speed of the legs planned
  // from now on (WPNAV_SPEED at construction) and, mid-leg, a raise of the current leg's speed:
  // the rest of the leg is replanned from the target's point and speed on the curve (a speed
  // change up, a cruise, the braking: SCurve::from_speed; exact when the curve cruises then, as
  // after the slow leg's ramp; its acceleration is dropped if it is still ramping).
  void set_speed_xy(double speed_mps);
  void step(double dt_s);

  const Eigen::Vector3d& destination_m() const { return destination_m_; }
  const KinematicState& target() const { return target_; }
  const KinematicState& vehicle() const { return vehicle_; }
  double time_s() const { return time_s_; }
  // ArduPilot's own rule: the S-curve has finished and the vehicle is within WPNAV_RADIUS.
  bool reached_destination() const { return reached_; }
  // paper-setup §2 arrival rule (STAYGO_ARRIVAL_RADIUS and STAYGO_ARRIVAL_SPEED).
  bool arrived() const;
  // Where AC_PosControl::get_stopping_point_NE would put the vehicle now.
  Eigen::Vector3d stopping_point_m() const;

 private:
  void advance_target(double dt_s);
  void track_target(double dt_s);

  FlightParams params_;
  double speed_xy_mps_;
  SCurveLimits limits_;
  SCurve leg_;
  Eigen::Vector3d origin_m_;
  Eigen::Vector3d destination_m_;
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();
  double curve_time_s_ = 0.0;
  double track_dt_scalar_ = 1.0;
  bool reached_ = true;
  KinematicState target_;
  KinematicState vehicle_;
  Eigen::Vector2d pos_error_m_ = Eigen::Vector2d::Zero();  // target - vehicle, after limiting
  Eigen::Vector2d vel_integrator_mps2_ = Eigen::Vector2d::Zero();
  double time_s_ = 0.0;
};

// An AUTO mission's motion item by item, as the vehicle flies it (the emulator's AUTO mode
// and the AUTO profile's timings are this one class, paper-setup §2):
//  - an item made current while the vehicle hovers (its last item reached, or a leg still
//    waiting to start) starts its leg STAYGO_AUTO_START_DELAY after the command, from a fresh
//    AC_WPNav at the vehicle's position (wp_and_spline_init), so nothing of the last leg's
//    curve clock carries over (a reused AutoMotion's clock filter starts such a leg ~2.3 s
//    late); a second command while waiting restarts the delay;
//  - one made current while the vehicle flies replans at once from the stopping point
//    (AutoMotion::set_destination): the abort.
class AutoNavigator {
 public:
  AutoNavigator(const FlightParams& params, const Eigen::Vector3d& hover_pos_m);

  void set_current_item(const Eigen::Vector3d& dest_m);
  // MAV_CMD_DO_CHANGE_SPEED: AutoMotion::set_speed_xy now, and for every leg started later.
  void set_speed_xy(double speed_mps);
  void step(double dt_s);

  // The current item's position (also while its leg waits for the start delay).
  const Eigen::Vector3d& destination_m() const {
    return pending_dest_m_ ? *pending_dest_m_ : motion_.destination_m();
  }
  const KinematicState& vehicle() const { return motion_.vehicle(); }
  bool leg_pending() const { return pending_dest_m_.has_value(); }
  // ArduPilot's rule for the current item (never while its leg waits to start).
  bool reached_destination() const { return !leg_pending() && motion_.reached_destination(); }
  // paper-setup §2 arrival rule at the current item.
  bool arrived() const;
  double time_s() const { return time_s_; }

 private:
  FlightParams params_;
  double speed_xy_mps_;
  AutoMotion motion_;
  std::optional<Eigen::Vector3d> pending_dest_m_;
  double leg_starts_at_s_ = 0.0;
  double time_s_ = 0.0;
};

}  // namespace staygo::flight
