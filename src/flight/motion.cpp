#include "flight/motion.hpp"

#include <algorithm>
#include <cmath>

#include "flight/vector_limits.hpp"

namespace staygo::flight {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Limits the acceleration to accel_max, keeping the part across the velocity first
// (limit_accel_xy), so a turn is not cut short by braking.
void limit_accel_xy(const Vector2d& vel, Vector2d& accel, double accel_max) {
  if (accel.squaredNorm() <= accel_max * accel_max) return;
  if (vel.isZero(0.0)) {
    limit_length(accel, accel_max);
    return;
  }
  const Vector2d unit = vel.normalized();
  double along = unit.dot(accel);
  Vector2d cross = accel - unit * along;
  if (cross.norm() > accel_max) {
    limit_length(cross, accel_max);
    along = 0.0;
  } else {
    const double along_max = std::sqrt(std::max(0.0, accel_max * accel_max - cross.squaredNorm()));
    along = std::clamp(along, -along_max, along_max);
  }
  accel = cross + unit * along;
}

// Horizontal jerk-limited shaping of (pos, vel, accel) towards a fixed destination: as
// shape_pos_vel_accel_xy + shape_vel_accel_xy of ArduPilot 4.5-4.7 with zero desired velocity
// and acceleration. Position error -> velocity by a square-root controller that brakes at half
// WPNAV_ACCEL (ArduPilot keeps the other half for cornering), velocity error -> acceleration by
// a second one, then the jerk limit.
void shape_xy(const Vector2d& dest, const Vector2d& pos, const Vector2d& vel, Vector2d& accel,
              double vel_max, double accel_max, double jerk_max, double dt) {
  const double kp_vel = 0.5 * jerk_max / accel_max;
  const Vector2d pos_error = dest - pos;
  const double pos_error_m = pos_error.norm();
  Vector2d vel_target = Vector2d::Zero();
  if (pos_error_m > 0.0) {
    vel_target =
        pos_error * (sqrt_controller(pos_error_m, kp_vel, 0.5 * accel_max, dt) / pos_error_m);
  }
  if (vel_max > 0.0) limit_length(vel_target, vel_max);
  const double kp_accel = jerk_max / accel_max;
  const Vector2d vel_error = vel_target - vel;
  const double vel_error_mps = vel_error.norm();
  Vector2d accel_target = Vector2d::Zero();
  if (vel_error_mps > 0.0) {
    accel_target =
        vel_error * (sqrt_controller(vel_error_mps, kp_accel, jerk_max, dt) / vel_error_mps);
  }
  limit_accel_xy(vel_target, accel_target, accel_max);
  Vector2d delta = accel_target - accel;
  limit_length(delta, jerk_max * dt);
  accel += delta;
}

// Vertical counterpart (shape_pos_vel_accel + shape_vel_accel, single axis).
void shape_z(double dest, double pos, double vel, double& accel, double vel_max, double accel_max,
             double jerk_max, double dt) {
  const double kp_vel = 0.5 * jerk_max / accel_max;
  double vel_target = sqrt_controller(dest - pos, kp_vel, 0.5 * accel_max, dt);
  if (vel_max > 0.0) vel_target = std::clamp(vel_target, -vel_max, vel_max);
  const double kp_accel = jerk_max / accel_max;
  const double accel_target =
      std::clamp(sqrt_controller(vel_target - vel, kp_accel, jerk_max, dt), -accel_max, accel_max);
  accel += std::clamp(accel_target - accel, -jerk_max * dt, jerk_max * dt);
}

void integrate(KinematicState& s, double dt) {
  s.pos_m += s.vel_mps * dt + s.accel_mps2 * (0.5 * dt * dt);
  s.vel_mps += s.accel_mps2 * dt;
}

}  // namespace

double add_repeatedly(double x, double dt, long long n) {
  // Within one binade [2^(e-1), 2^e) the doubles are a grid of spacing u, and x + dt rounds to
  // x + c with c = dt rounded to a multiple of u (dt = 1/400 is never halfway between two,
  // so the rounding does not depend on x). Whole runs of additions that stay inside the
  // binade are therefore one exact multiplication; the additions that cross into the next
  // binade are done one by one.
  while (n > 0) {
    if (!(x > 0.0) || !(dt > 0.0)) {
      x += dt;
      --n;
      continue;
    }
    int e = 0;
    std::frexp(x, &e);  // x in [2^(e-1), 2^e)
    const double next = std::ldexp(1.0, e);
    const double u = std::ldexp(1.0, e - 53);
    const double c = std::nearbyint(dt / u) * u;
    const double room = std::floor((next - x) / c) - 2.0;  // additions that stay below next
    const long long run =
        room >= 1.0 ? static_cast<long long>(std::min(room, static_cast<double>(n))) : 0;
    if (run > 0) {
      x += static_cast<double>(run) * c;  // exact: a multiple of u inside the binade
      n -= run;
    }
    if (n > 0) {
      x += dt;
      --n;
    }
  }
  return x;
}

// Largest speed along `direction` within the horizontal and vertical limits (kinematic_limit).
double kinematic_limit(const Eigen::Vector3d& direction, double max_xy, double max_down,
                       double max_up) {
  const double length = direction.norm();
  if (!(length > 0.0) || !(max_xy > 0.0) || !(max_down > 0.0) || !(max_up > 0.0)) return 0.0;
  const double dir_xy = direction.head<2>().norm() / length;
  const double dir_z = direction.z() / length;
  if (dir_xy == 0.0) return dir_z > 0.0 ? max_up : max_down;
  if (dir_z == 0.0) return max_xy;
  const double slope = dir_z / dir_xy;
  const double max_z = slope > 0.0 ? max_up : max_down;
  if (std::fabs(slope) < max_z / max_xy) return max_xy / dir_xy;
  return std::fabs(max_z / dir_z);
}

double sqrt_controller(double error, double p, double second_ord_lim, double dt) {
  double rate = 0.0;
  if (!(second_ord_lim > 0.0)) {
    rate = error * p;
  } else if (p == 0.0) {
    rate = std::copysign(std::sqrt(2.0 * second_ord_lim * std::fabs(error)), error);
  } else {
    const double linear_dist = second_ord_lim / (p * p);
    if (error > linear_dist) {
      rate = std::sqrt(2.0 * second_ord_lim * (error - linear_dist / 2.0));
    } else if (error < -linear_dist) {
      rate = -std::sqrt(2.0 * second_ord_lim * (-error - linear_dist / 2.0));
    } else {
      rate = error * p;
    }
  }
  if (dt > 0.0) return std::clamp(rate, -std::fabs(error) / dt, std::fabs(error) / dt);
  return rate;
}

GuidedMotion::GuidedMotion(const FlightParams& params, const Vector3d& hover_pos_m)
    : params_(params), speed_xy_mps_(params.wpnav_speed_mps), destination_m_(hover_pos_m) {
  target_.pos_m = hover_pos_m;
  vehicle_.pos_m = hover_pos_m;
}

void GuidedMotion::set_position_target(const Vector3d& target_m) { destination_m_ = target_m; }

void GuidedMotion::shape_target(double dt) {
  // As input_pos_xyz: move the kinematic target on, then shape its acceleration for the
  // straight line to the destination, the speed split between the axes by kinematic_limit.
  integrate(target_, dt);
  const Vector3d to_dest = destination_m_ - target_.pos_m;
  double vel_max_xy = 0.0;
  double vel_max_z = 0.0;
  if (to_dest.squaredNorm() > 0.0) {
    const Vector3d unit = to_dest.normalized();
    const double vel_max = kinematic_limit(unit, speed_xy_mps_, params_.wpnav_speed_dn_mps,
                                           params_.wpnav_speed_up_mps);
    vel_max_xy = vel_max * unit.head<2>().norm();
    vel_max_z = std::fabs(vel_max * unit.z());
  }
  Vector2d accel_xy = target_.accel_mps2.head<2>();
  shape_xy(destination_m_.head<2>(), target_.pos_m.head<2>(), target_.vel_mps.head<2>(), accel_xy,
           vel_max_xy, params_.wpnav_accel_mps2, params_.psc_jerk_xy_mps3, dt);
  target_.accel_mps2.head<2>() = accel_xy;
  double accel_z = target_.accel_mps2.z();
  shape_z(destination_m_.z(), target_.pos_m.z(), target_.vel_mps.z(), accel_z, vel_max_z,
          params_.wpnav_accel_z_mps2, params_.psc_jerk_z_mps3, dt);
  target_.accel_mps2.z() = accel_z;
}

void GuidedMotion::track_target(double dt) {
  // update_xy_controller / update_z_controller: position P -> velocity PI (+ feed forward).
  const Vector3d pos_error = target_.pos_m - vehicle_.pos_m;
  const Vector2d vel_cmd_xy = target_.vel_mps.head<2>() + params_.psc_posxy_p * pos_error.head<2>();
  const Vector2d vel_error_xy = vel_cmd_xy - vehicle_.vel_mps.head<2>();
  vel_integrator_mps2_ += params_.psc_velxy_i * vel_error_xy * dt;
  limit_length(vel_integrator_mps2_, 10.0);  // PSC_VELXY_IMAX 1000 cm/s/s
  Vector2d demand_xy =
      target_.accel_mps2.head<2>() + params_.psc_velxy_p * vel_error_xy + vel_integrator_mps2_;
  // Lean angle limit: ANGLE_MAX 30 degrees.
  limit_length(demand_xy, 9.80665 * std::tan(30.0 * M_PI / 180.0));
  const double vel_cmd_z = target_.vel_mps.z() + params_.psc_posz_p * pos_error.z();
  const double demand_z =
      target_.accel_mps2.z() + params_.psc_velz_p * (vel_cmd_z - vehicle_.vel_mps.z());
  const Vector3d demand(demand_xy.x(), demand_xy.y(), demand_z);
  // The airframe does not reach the demanded acceleration at once.
  const double alpha = params_.accel_tc_s > 0.0 ? dt / (params_.accel_tc_s + dt) : 1.0;
  vehicle_.accel_mps2 += (demand - vehicle_.accel_mps2) * alpha;
  integrate(vehicle_, dt);
}

void GuidedMotion::step(double dt_s) {
  if (!(dt_s > 0.0)) return;
  shape_target(dt_s);
  track_target(dt_s);
  time_s_ += dt_s;
}

long long GuidedMotion::skip_steady_cruise(double margin_s, long long max_steps) {
  // Steady to within these: far below what moves the arrival by a loop step.
  constexpr double kTolerance = 1e-9;
  const Vector3d to_dest = destination_m_ - target_.pos_m;
  const double remaining_m = to_dest.norm();
  if (!(remaining_m > 0.0)) return 0;
  const Vector3d unit = to_dest / remaining_m;
  const double vel_max =
      kinematic_limit(unit, speed_xy_mps_, params_.wpnav_speed_dn_mps, params_.wpnav_speed_up_mps);
  if (!(vel_max > 0.0)) return 0;
  const Vector3d cruise = unit * vel_max;
  if ((target_.vel_mps - cruise).norm() > kTolerance || target_.accel_mps2.norm() > kTolerance ||
      (vehicle_.vel_mps - target_.vel_mps).norm() > kTolerance ||
      vehicle_.accel_mps2.norm() > kTolerance ||
      // The vehicle tracks the target after the target has moved on, so in steady cruise
      // it leads the target by exactly one step's travel (and the integrator is empty).
      (vehicle_.pos_m - target_.pos_m - target_.vel_mps * kLoopDt_s).norm() > kTolerance ||
      vel_integrator_mps2_.norm() > kTolerance)
    return 0;
  // Braking starts where the shaper's square-root controller asks less than the cruise speed:
  // e < v^2 / a + linear_dist / 2 (sqrt_controller with limit a / 2, gain j / (2 a)), on
  // each axis that moves; the larger, plus the margin, stays ahead.
  const auto brake_m = [&](double accel, double jerk) {
    const double kp = 0.5 * jerk / accel;
    const double linear_dist = 0.5 * accel / (kp * kp);
    return vel_max * vel_max / accel + linear_dist;
  };
  const double brake_xy_m = unit.head<2>().squaredNorm() > 0.0
                                ? brake_m(params_.wpnav_accel_mps2, params_.psc_jerk_xy_mps3)
                                : 0.0;
  const double brake_z_m =
      unit.z() != 0.0 ? brake_m(params_.wpnav_accel_z_mps2, params_.psc_jerk_z_mps3) : 0.0;
  const double keep_m = std::max(brake_xy_m, brake_z_m) + vel_max * margin_s;
  const double step_m = vel_max * kLoopDt_s;
  const double steps =
      std::min(std::floor((remaining_m - keep_m) / step_m), static_cast<double>(max_steps));
  if (!(steps >= 1.0)) return 0;
  const Vector3d shift = target_.vel_mps * (steps * kLoopDt_s);
  target_.pos_m += shift;
  vehicle_.pos_m += shift;
  time_s_ = add_repeatedly(time_s_, kLoopDt_s, static_cast<long long>(steps));
  return static_cast<long long>(steps);
}

bool GuidedMotion::arrived(double radius_m, double speed_mps) const {
  return (vehicle_.pos_m - destination_m_).norm() <= radius_m &&
         vehicle_.vel_mps.norm() < speed_mps;
}

double fly_until_arrived(GuidedMotion& motion, const Eigen::Vector3d& target_m, double max_time_s) {
  motion.set_position_target(target_m);
  const double start_s = motion.time_s();
  // A long leg's steady cruise is skipped in closed form (checked once a simulated second),
  // so a leg costs the same whatever its length; ordinary legs never cruise that long.
  for (long long n = 1; !motion.arrived(); ++n) {
    if (motion.time_s() - start_s >= max_time_s) return max_time_s;
    motion.step(kLoopDt_s);
    if (n % kCruiseCheckSteps == 0) motion.skip_steady_cruise(kCruiseMargin_s);
  }
  return motion.time_s() - start_s;
}

LandDescent::LandDescent(const FlightParams& params, double alt_m)
    : params_(params), alt_m_(alt_m) {}

void LandDescent::step(double dt_s) {
  if (touched_down()) {
    on_ground_s_ += dt_s;
    return;
  }
  const double accel_max = params_.wpnav_accel_z_mps2;
  const double jerk_max = params_.psc_jerk_z_mps3;
  const double high_rate = std::max(params_.wpnav_speed_dn_mps, params_.land_speed_mps);
  double rate = sqrt_controller(std::max(params_.land_alt_low_m, 1.0) - alt_m_, params_.psc_posz_p,
                                accel_max, dt_s);
  rate = std::clamp(rate, -high_rate, -params_.land_speed_mps);
  const double accel_target =
      std::clamp(sqrt_controller(rate - vel_mps_, jerk_max / accel_max, jerk_max, dt_s), -accel_max,
                 accel_max);
  accel_mps2_ += std::clamp(accel_target - accel_mps2_, -jerk_max * dt_s, jerk_max * dt_s);
  alt_m_ += vel_mps_ * dt_s + 0.5 * accel_mps2_ * dt_s * dt_s;
  vel_mps_ += accel_mps2_ * dt_s;
  if (alt_m_ <= 0.0) {
    alt_m_ = 0.0;
    vel_mps_ = 0.0;
    accel_mps2_ = 0.0;
  }
}

}  // namespace staygo::flight
