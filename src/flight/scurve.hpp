#pragma once
// AUTO-mission straight legs as S-curves, the kinematic shape of ArduPilot's AP_Math/SCurve
// (paper-setup §2). Each speed change is seven segments: jerk rises along a raised cosine for
// tj, holds at Jm, falls for tj; acceleration holds; then the mirror image. The limits are
// AC_WPNav's: jerk WPNAV_JERK, snap 0.5 * jerk * pi / (2 * max(ATC_INPUT_TC, 0.1)), so
// tj = jerk * pi / (2 * snap); acceleration WPNAV_ACCEL and speed WPNAV_SPEED. A leg too short to
// reach them lowers the peak acceleration (or, below Jm * tj, the jerk time) and the speed.
// Written here from the same shape and constraints; not ArduPilot's code.
//
// How to use: SCurveLimits::from(params); SCurve::rest_to_rest(limits, distance_m); then
// duration_s() and state_at(t) (closed form, any t).
#include <vector>

#include "flight/params.hpp"

namespace staygo::flight {

struct SCurveLimits {
  double snap_mps4 = 5.236;
  double jerk_mps3 = 1.0;
  double accel_mps2 = 2.5;
  double speed_mps = 4.0;
  static SCurveLimits from(const FlightParams& params);
  // Duration of one raised-cosine jerk ramp at full jerk.
  double jerk_time_s() const;
};

struct AxisState {
  double pos_m = 0.0;
  double vel_mps = 0.0;
  double accel_mps2 = 0.0;
  double jerk_mps3 = 0.0;
};

// One speed change from rest to peak speed (and, mirrored, back): SCurve's calculate_path.
struct SpeedChange {
  double jerk_mps3 = 0.0;      // Jm, peak jerk
  double jerk_time_s = 0.0;    // tj, one raised-cosine ramp
  double const_jerk_s = 0.0;   // t2 (= t6), jerk held at Jm
  double const_accel_s = 0.0;  // t4, acceleration held at its peak
  double peak_accel_mps2() const { return jerk_mps3 * (jerk_time_s + const_jerk_s); }
  double duration_s() const { return 4.0 * jerk_time_s + 2.0 * const_jerk_s + const_accel_s; }
  // Rises and falls are symmetric: the acceleration's area is peak * (rise + hold).
  double speed_gain_mps() const { return peak_accel_mps2() * (duration_s() + const_accel_s) / 2.0; }
  // The speed curve is point-symmetric about its middle.
  double distance_m() const { return speed_gain_mps() * duration_s() / 2.0; }
};
// From rest to at most speed_max within at most half_length_m.
SpeedChange plan_speed_change(const SCurveLimits& limits, double half_length_m);

class SCurve {
 public:
  // Hover to hover over distance_m (>= 0) along one axis.
  static SCurve rest_to_rest(const SCurveLimits& limits, double distance_m);
  // From cruising at speed0_mps (> 0) to rest over distance_m: one speed change up to at most
  // limits.speed_mps (never down: a lower limit cruises on at speed0_mps), a cruise, the
  // braking. The peak is lowered (bisection) until the speed change and the braking fit; if even
  // the braking from speed0_mps does not fit, the curve brakes at once (and ends past
  // distance_m). speed0_mps <= 0 is rest_to_rest.
  static SCurve from_speed(const SCurveLimits& limits, double speed0_mps, double distance_m);

  double duration_s() const { return duration_s_; }
  double distance_m() const { return distance_m_; }
  double peak_speed_mps() const { return peak_speed_mps_; }
  // Time of the acceleration phase (0 to peak speed).
  double accel_phase_s() const { return accel_phase_s_; }
  // State at time t, clamped to [0, duration].
  AxisState state_at(double t_s) const;

 private:
  enum class Kind { constant, rise, fall };  // constant jerk, raised-cosine rise / fall of |jerk|
  struct Segment {
    double duration_s;
    Kind kind;
    double jerk_mps3;  // the held jerk (constant) or the ramp's peak (rise, fall)
  };
  void add_speed_change(const SpeedChange& change, double sign);
  static AxisState advance(const AxisState& s, const Segment& seg, double t_s);

  std::vector<Segment> segments_;
  double duration_s_ = 0.0;
  double distance_m_ = 0.0;
  double peak_speed_mps_ = 0.0;
  double accel_phase_s_ = 0.0;
  double initial_speed_mps_ = 0.0;
};

}  // namespace staygo::flight
