#include "flight/scurve.hpp"

#include <algorithm>
#include <cmath>

namespace staygo::flight {
namespace {

// Constant-acceleration time t4 of a phase with rise T = tj + Am/Jm that reaches at most
// speed_max (Am * (T + t4)) and covers at most half_length_m (Am (T + t4)(2T + t4) / 2).
double const_accel_time(double accel, double rise_s, double speed_max, double half_length_m) {
  const double by_speed = (speed_max - accel * rise_s) / accel;
  const double by_length =
      (-3.0 * rise_s + std::sqrt(rise_s * rise_s + 8.0 * half_length_m / accel)) / 2.0;
  return std::max(0.0, std::min(by_speed, by_length));
}

}  // namespace

SCurveLimits SCurveLimits::from(const FlightParams& params) {
  SCurveLimits lim;
  // AC_WPNav::calc_scurve_jerk_and_snap: the attitude controller's rate limits are 0 (off) by
  // default, so jerk is WPNAV_JERK; snap from the input time constant, then halved.
  lim.jerk_mps3 = params.wpnav_jerk_mps3;
  lim.snap_mps4 = 0.5 * lim.jerk_mps3 * M_PI / (2.0 * std::max(params.atc_input_tc_s, 0.1));
  lim.accel_mps2 = params.wpnav_accel_mps2;
  lim.speed_mps = params.wpnav_speed_mps;
  return lim;
}

double SCurveLimits::jerk_time_s() const { return jerk_mps3 * M_PI / (2.0 * snap_mps4); }

SpeedChange plan_speed_change(const SCurveLimits& lim, double half_length_m) {
  SpeedChange c;
  const double snap = lim.snap_mps4;
  double jerk = lim.jerk_mps3;
  double accel = lim.accel_mps2;
  const double speed = lim.speed_mps;
  const double length = half_length_m;
  if (!(snap > 0.0 && jerk > 0.0 && accel > 0.0 && speed > 0.0 && length > 0.0)) return c;
  double tj = lim.jerk_time_s();
  const double reachable = std::min({accel, speed / (2.0 * tj), length / (4.0 * tj * tj)});
  if (!(reachable > 0.0)) return c;
  if (reachable < jerk * tj) {
    // Too small a change for a full jerk ramp: shorten the ramp (and so the jerk) until two
    // ramps fit the speed, the length and the acceleration; acceleration peaks at Jm * tj.
    tj = std::min({tj, std::pow(length * M_PI / (8.0 * snap), 0.25),
                   std::cbrt(speed * M_PI / (4.0 * snap)), std::sqrt(accel * M_PI / (2.0 * snap))});
    jerk = 2.0 * snap * tj / M_PI;
    accel = jerk * tj;
    c.jerk_mps3 = jerk;
    c.jerk_time_s = tj;
    const bool no_room = speed <= 2.0 * accel * tj || length <= 4.0 * accel * tj * tj;
    c.const_accel_s = no_room ? 0.0 : const_accel_time(accel, tj + accel / jerk, speed, length);
    return c;
  }
  const auto rise_of = [&](double a) { return tj + a / jerk; };
  if (speed < accel * rise_of(accel) || length < accel * rise_of(accel) * rise_of(accel)) {
    // Peak acceleration not reached: the largest one for which the speed change
    // (a * (tj + a / Jm)) and its distance (a * (tj + a / Jm)^2) still fit.
    const double by_speed = jerk * (-tj + std::sqrt(tj * tj + 4.0 * speed / jerk)) / 2.0;
    double lo = 0.0;
    double hi = accel;
    for (int i = 0; i < 100; ++i) {  // distance grows monotonically with a
      const double mid = 0.5 * (lo + hi);
      (mid * rise_of(mid) * rise_of(mid) < length ? lo : hi) = mid;
    }
    accel = std::min({accel, by_speed, lo});
  } else {
    c.const_accel_s = const_accel_time(accel, rise_of(accel), speed, length);
  }
  c.jerk_mps3 = jerk;
  c.jerk_time_s = tj;
  c.const_jerk_s = std::max(0.0, accel / jerk - tj);
  return c;
}

void SCurve::add_speed_change(const SpeedChange& c, double sign) {
  const double j = sign * c.jerk_mps3;
  segments_.push_back({c.jerk_time_s, Kind::rise, j});
  segments_.push_back({c.const_jerk_s, Kind::constant, j});
  segments_.push_back({c.jerk_time_s, Kind::fall, j});
  segments_.push_back({c.const_accel_s, Kind::constant, 0.0});
  segments_.push_back({c.jerk_time_s, Kind::rise, -j});
  segments_.push_back({c.const_jerk_s, Kind::constant, -j});
  segments_.push_back({c.jerk_time_s, Kind::fall, -j});
}

SCurve SCurve::rest_to_rest(const SCurveLimits& lim, double distance_m) {
  SCurve curve;
  curve.distance_m_ = std::max(distance_m, 0.0);
  const SpeedChange change = plan_speed_change(lim, curve.distance_m_ / 2.0);
  if (!(change.jerk_mps3 > 0.0)) return curve;
  curve.add_speed_change(change, 1.0);
  curve.accel_phase_s_ = change.duration_s();
  // Speed and position at the end of the acceleration, from the segments themselves.
  AxisState s;
  for (const auto& seg : curve.segments_) s = advance(s, seg, seg.duration_s);
  curve.peak_speed_mps_ = s.vel_mps;
  const double cruise_s =
      s.vel_mps > 0.0 ? std::max(0.0, (curve.distance_m_ - 2.0 * s.pos_m) / s.vel_mps) : 0.0;
  curve.segments_.push_back({cruise_s, Kind::constant, 0.0});
  curve.add_speed_change(change, -1.0);
  for (const auto& seg : curve.segments_) curve.duration_s_ += seg.duration_s;
  return curve;
}

SCurve SCurve::from_speed(const SCurveLimits& lim, double speed0_mps, double distance_m) {
  if (!(speed0_mps > 0.0)) return rest_to_rest(lim, distance_m);
  SCurve curve;
  curve.distance_m_ = std::max(distance_m, 0.0);
  curve.initial_speed_mps_ = speed0_mps;
  // A speed change's shape does not depend on the speed it starts from: up by du is the
  // change from rest to du, its distance speed0 * duration more; the braking from u is the
  // change from rest to u, mirrored. Planned without a length limit (the speed binds).
  constexpr double kUnbounded = 1e12;
  const auto change_to = [&](double speed) {
    SCurveLimits l = lim;
    l.speed_mps = speed;
    return plan_speed_change(l, kUnbounded);
  };
  const auto distance_for = [&](double peak) {
    const SpeedChange up = change_to(peak - speed0_mps);
    const double up_m = up.jerk_mps3 > 0.0 ? speed0_mps * up.duration_s() + up.distance_m() : 0.0;
    return up_m + change_to(peak).distance_m();
  };
  double peak = std::max(speed0_mps, lim.speed_mps);
  if (distance_for(peak) > curve.distance_m_) {
    double lo = speed0_mps;
    double hi = peak;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (distance_for(mid) <= curve.distance_m_ ? lo : hi) = mid;
    }
    peak = lo;
  }
  const SpeedChange up = change_to(peak - speed0_mps);
  if (up.jerk_mps3 > 0.0 && peak > speed0_mps) curve.add_speed_change(up, 1.0);
  AxisState s;
  s.vel_mps = speed0_mps;
  for (const auto& seg : curve.segments_) s = advance(s, seg, seg.duration_s);
  curve.accel_phase_s_ = 0.0;
  for (const auto& seg : curve.segments_) curve.accel_phase_s_ += seg.duration_s;
  curve.peak_speed_mps_ = s.vel_mps;
  const SpeedChange down = change_to(s.vel_mps);
  const double cruise_s =
      std::max(0.0, (curve.distance_m_ - s.pos_m - down.distance_m()) / s.vel_mps);
  curve.segments_.push_back({cruise_s, Kind::constant, 0.0});
  if (down.jerk_mps3 > 0.0) curve.add_speed_change(down, -1.0);
  for (const auto& seg : curve.segments_) curve.duration_s_ += seg.duration_s;
  return curve;
}

AxisState SCurve::advance(const AxisState& s, const Segment& seg, double t) {
  // Closed-form integrals of the segment's jerk over [0, t].
  AxisState out = s;
  const double t2 = t * t;
  const double t3 = t2 * t;
  if (seg.kind == Kind::constant || !(seg.duration_s > 0.0)) {
    const double j = seg.kind == Kind::constant ? seg.jerk_mps3 : 0.0;
    out.jerk_mps3 = j;
    out.accel_mps2 = s.accel_mps2 + j * t;
    out.vel_mps = s.vel_mps + s.accel_mps2 * t + j * t2 / 2.0;
    out.pos_m = s.pos_m + s.vel_mps * t + s.accel_mps2 * t2 / 2.0 + j * t3 / 6.0;
    return out;
  }
  // rise: j = a (1 - cos(b t)); fall: j = a (1 + cos(b t)), a = Jm / 2, b = pi / tj.
  const double a = seg.jerk_mps3 / 2.0;
  const double b = M_PI / seg.duration_s;
  const double sgn = seg.kind == Kind::rise ? -1.0 : 1.0;
  const double sn = std::sin(b * t);
  const double cs = std::cos(b * t);
  out.jerk_mps3 = a * (1.0 + sgn * cs);
  out.accel_mps2 = s.accel_mps2 + a * t + sgn * (a / b) * sn;
  out.vel_mps = s.vel_mps + s.accel_mps2 * t + a * t2 / 2.0 + sgn * (a / (b * b)) * (1.0 - cs);
  out.pos_m = s.pos_m + s.vel_mps * t + s.accel_mps2 * t2 / 2.0 + a * t3 / 6.0 +
              sgn * (a / (b * b)) * t - sgn * (a / (b * b * b)) * sn;
  return out;
}

AxisState SCurve::state_at(double t_s) const {
  AxisState s;
  s.vel_mps = initial_speed_mps_;
  double remaining = std::clamp(t_s, 0.0, duration_s_);
  for (const auto& seg : segments_) {
    if (remaining <= seg.duration_s) return advance(s, seg, remaining);
    s = advance(s, seg, seg.duration_s);
    remaining -= seg.duration_s;
  }
  s.jerk_mps3 = 0.0;
  return s;
}

}  // namespace staygo::flight
