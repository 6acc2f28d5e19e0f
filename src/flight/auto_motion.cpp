#include "flight/auto_motion.hpp"

#include <algorithm>
#include <cmath>

#include "flight/vector_limits.hpp"

namespace staygo::flight {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// AP_Math stopping_distance: the square-root controller's braking distance from speed_mps.
double stopping_distance(double speed_mps, double p, double accel_max) {
  if (!(p > 0.0) || !(accel_max > 0.0)) return 0.0;
  if (speed_mps < accel_max / p) return speed_mps / p;
  return accel_max / (2.0 * p * p) + speed_mps * speed_mps / (2.0 * accel_max);
}

// The position error at which sqrt_controller(p, accel_max) asks for speed_mps (its inverse).
double error_for_speed(double speed_mps, double p, double accel_max) {
  if (!(p > 0.0) || !(accel_max > 0.0)) return speed_mps / std::max(p, 1e-9);
  if (speed_mps <= accel_max / p) return speed_mps / p;
  return speed_mps * speed_mps / (2.0 * accel_max) + accel_max / (2.0 * p * p);
}

}  // namespace

AutoMotion::AutoMotion(const FlightParams& params, const Vector3d& hover_pos_m)
    : params_(params),
      speed_xy_mps_(params.wpnav_speed_mps),
      limits_(SCurveLimits::from(params)),
      origin_m_(hover_pos_m),
      destination_m_(hover_pos_m) {
  target_.pos_m = hover_pos_m;
  vehicle_.pos_m = hover_pos_m;
}

Vector3d AutoMotion::stopping_point_m() const {
  Vector3d stop = vehicle_.pos_m;
  stop.z() = target_.pos_m.z();
  const Vector2d vel = vehicle_.vel_mps.head<2>();
  const double speed = vel.norm();
  if (!(speed > 0.0)) return stop;
  // The position controller's speed limit, which DO_CHANGE_SPEED moves with the legs' speed
  // (AC_WPNav::set_speed_NE: set_max_speed_accel_NE).
  const double dist = stopping_distance(std::min(speed, speed_xy_mps_), params_.psc_posxy_p,
                                        params_.wpnav_accel_mps2);
  stop.head<2>() += vel * (dist / speed);
  return stop;
}

void AutoMotion::set_destination(const Vector3d& dest_m) {
  if (!reached_) {
    // Interrupted: wp_and_spline_init at the stopping point, zero target velocity and
    // acceleration, velocity integrator cleared (init_NE_controller_stopping_point).
    destination_m_ = stopping_point_m();
    target_.pos_m = destination_m_;
    target_.vel_mps.setZero();
    target_.accel_mps2.setZero();
    vel_integrator_mps2_.setZero();
    track_dt_scalar_ = 1.0;
  }
  origin_m_ = destination_m_;  // the previous destination (or the stopping point)
  destination_m_ = dest_m;
  const Vector3d delta = destination_m_ - origin_m_;
  const double length = delta.norm();
  direction_ = length > 0.0 ? Vector3d(delta / length) : Vector3d::Zero();
  SCurveLimits lim = limits_;
  if (length > 0.0) {
    lim.speed_mps = kinematic_limit(direction_, speed_xy_mps_, params_.wpnav_speed_dn_mps,
                                    params_.wpnav_speed_up_mps);
    lim.accel_mps2 = kinematic_limit(direction_, params_.wpnav_accel_mps2,
                                     params_.wpnav_accel_z_mps2, params_.wpnav_accel_z_mps2);
  }
  leg_ = SCurve::rest_to_rest(lim, length);
  curve_time_s_ = 0.0;
  reached_ = false;
}

void AutoMotion::set_speed_xy(double speed_mps) {
  if (speed_mps == speed_xy_mps_) return;
  speed_xy_mps_ = speed_mps;
  if (reached_ || !(leg_.duration_s() > 0.0) || curve_time_s_ >= leg_.duration_s()) return;
  const AxisState now = leg_.state_at(curve_time_s_);
  origin_m_ += direction_ * now.pos_m;
  const double remaining_m = (destination_m_ - origin_m_).dot(direction_);
  SCurveLimits lim = limits_;
  lim.speed_mps = kinematic_limit(direction_, speed_xy_mps_, params_.wpnav_speed_dn_mps,
                                  params_.wpnav_speed_up_mps);
  lim.accel_mps2 = kinematic_limit(direction_, params_.wpnav_accel_mps2, params_.wpnav_accel_z_mps2,
                                   params_.wpnav_accel_z_mps2);
  leg_ = SCurve::from_speed(lim, now.vel_mps, remaining_m);
  curve_time_s_ = 0.0;
}

void AutoMotion::advance_target(double dt) {
  // AC_WPNav::advance_wp_target_along_track: slow the curve's clock when the vehicle cannot
  // keep up (5 % margin), the rate filtered with time constant WPNAV_ACCEL / WPNAV_JERK.
  double scalar = 1.0;
  const double target_speed = target_.vel_mps.norm();
  if (target_speed > 0.0) {
    const Vector3d along = target_.vel_mps / target_speed;
    const double track_error = pos_error_m_.dot(along.head<2>());
    const double track_speed = vehicle_.vel_mps.dot(along);
    scalar = std::clamp(0.05 + (track_speed - params_.psc_posxy_p * track_error) / target_speed,
                        0.0, 1.0);
  }
  const double tc_s =
      params_.wpnav_jerk_mps3 > 0.0 ? params_.wpnav_accel_mps2 / params_.wpnav_jerk_mps3 : 1.0;
  track_dt_scalar_ += (scalar - track_dt_scalar_) * (dt / tc_s);
  curve_time_s_ = std::min(curve_time_s_ + track_dt_scalar_ * dt, leg_.duration_s());
  const AxisState s = leg_.state_at(curve_time_s_);
  target_.pos_m = origin_m_ + direction_ * s.pos_m;
  target_.vel_mps = direction_ * s.vel_mps;
  target_.accel_mps2 = direction_ * s.accel_mps2;
  if (!reached_ && curve_time_s_ >= leg_.duration_s() &&
      (vehicle_.pos_m - destination_m_).norm() <= params_.wpnav_radius_m) {
    reached_ = true;
  }
}

void AutoMotion::track_target(double dt) {
  // AC_PosControl::update_NE_controller: the error is limited to what maps to the controller's
  // speed (WPNAV_SPEED, or a DO_CHANGE_SPEED's: AC_WPNav::set_speed_NE sets the correction
  // speed too), then a square-root controller turns it into a velocity correction.
  pos_error_m_ = (target_.pos_m - vehicle_.pos_m).head<2>();
  const double accel_max = params_.wpnav_accel_mps2;
  limit_length(pos_error_m_, error_for_speed(speed_xy_mps_, params_.psc_posxy_p, accel_max));
  Vector2d vel_cmd = target_.vel_mps.head<2>();
  const double error_m = pos_error_m_.norm();
  if (error_m > 0.0) {
    vel_cmd +=
        pos_error_m_ * (sqrt_controller(error_m, params_.psc_posxy_p, accel_max, dt) / error_m);
  }
  const Vector2d vel_error = vel_cmd - vehicle_.vel_mps.head<2>();
  vel_integrator_mps2_ += params_.psc_velxy_i * vel_error * dt;
  limit_length(vel_integrator_mps2_, 10.0);  // PSC_VELXY_IMAX 1000 cm/s/s
  Vector2d demand =
      target_.accel_mps2.head<2>() + params_.psc_velxy_p * vel_error + vel_integrator_mps2_;
  limit_length(demand, 9.80665 * std::tan(30.0 * M_PI / 180.0));  // ANGLE_MAX 30 degrees
  const double alpha = params_.accel_tc_s > 0.0 ? dt / (params_.accel_tc_s + dt) : 1.0;
  Vector2d accel = vehicle_.accel_mps2.head<2>();
  accel += (demand - accel) * alpha;
  vehicle_.pos_m.head<2>() += vehicle_.vel_mps.head<2>() * dt + accel * (0.5 * dt * dt);
  vehicle_.vel_mps.head<2>() += accel * dt;
  vehicle_.accel_mps2.head<2>() = accel;
  // Level legs: the altitude follows the target.
  vehicle_.pos_m.z() = target_.pos_m.z();
  vehicle_.vel_mps.z() = target_.vel_mps.z();
  vehicle_.accel_mps2.z() = target_.accel_mps2.z();
}

void AutoMotion::step(double dt_s) {
  if (!(dt_s > 0.0)) return;
  advance_target(dt_s);
  track_target(dt_s);
  time_s_ += dt_s;
}

bool AutoMotion::arrived() const {
  return (vehicle_.pos_m - destination_m_).norm() <= params_.arrival_radius_m &&
         vehicle_.vel_mps.norm() < params_.arrival_speed_mps;
}

AutoNavigator::AutoNavigator(const FlightParams& params, const Vector3d& hover_pos_m)
    : params_(params), speed_xy_mps_(params.wpnav_speed_mps), motion_(params, hover_pos_m) {}

void AutoNavigator::set_speed_xy(double speed_mps) {
  speed_xy_mps_ = speed_mps;
  motion_.set_speed_xy(speed_mps);
}

void AutoNavigator::set_current_item(const Vector3d& dest_m) {
  if (leg_pending() || motion_.reached_destination()) {
    leg_starts_at_s_ = time_s_ + params_.auto_start_delay_s;
    pending_dest_m_ = dest_m;
    return;
  }
  motion_.set_destination(dest_m);
}

void AutoNavigator::step(double dt_s) {
  if (!(dt_s > 0.0)) return;
  // Half a step of tolerance, so a delay of k loop steps starts the leg on step k.
  if (pending_dest_m_ && time_s_ >= leg_starts_at_s_ - 0.5 * dt_s) {
    motion_ = AutoMotion(params_, motion_.vehicle().pos_m);
    motion_.set_speed_xy(speed_xy_mps_);
    motion_.set_destination(*pending_dest_m_);
    pending_dest_m_.reset();
  }
  motion_.step(dt_s);
  time_s_ += dt_s;
}

bool AutoNavigator::arrived() const {
  return (vehicle().pos_m - destination_m()).norm() <= params_.arrival_radius_m &&
         vehicle().vel_mps.norm() < params_.arrival_speed_mps;
}

}  // namespace staygo::flight
