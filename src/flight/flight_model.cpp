#include "flight/flight_model.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "flight/auto_motion.hpp"
#include "flight/motion.hpp"
#include "flight/scurve.hpp"
#include "flight/timings.hpp"

namespace staygo::flight {
namespace {

using Eigen::Vector3d;

// Guard against a runaway loop: no leg may take longer than this many times its cruise time.
double time_guard_s(double distance_m, double speed_mps) {
  return 60.0 + 5.0 * distance_m / std::max(speed_mps, 0.01);
}

class KinematicModel final : public FlightModel {
 public:
  KinematicModel(const FlightParams& params, Profile profile)
      : params_(params), profile_(profile) {}

  double takeoff_time_s() const override { return guided_takeoff_time_s(params_); }
  double land_time_s() const override { return land_mode_time_s(params_); }

  double leg_time_s(double distance_m) const override {
    return profile_ == Profile::guided ? guided_leg_time_s(params_, distance_m)
                                       : auto_leg_time_s(params_, distance_m);
  }

  double penalty_time_s(double leg_m, double proc_s) const override {
    return profile_ == Profile::guided ? guided_penalty_time_s(params_, leg_m, proc_s)
                                       : auto_penalty_time_s(params_, leg_m, proc_s);
  }

  std::string describe() const override {
    return fmt::format(
        "{} profile, WPNAV_SPEED {:g} m/s, WPNAV_ACCEL {:g} m/s/s, {} {:g} m/s/s/s",
        to_string(profile_), params_.wpnav_speed_mps, params_.wpnav_accel_mps2,
        profile_ == Profile::guided ? "PSC_JERK_XY" : "WPNAV_JERK",
        profile_ == Profile::guided ? params_.psc_jerk_xy_mps3 : params_.wpnav_jerk_mps3);
  }

 private:
  FlightParams params_;
  Profile profile_;
};

// Flies an AutoMotion or AutoNavigator until the arrival rule holds (or guard_s passed);
// returns the time taken.
template <class Motion>
double fly_auto_until_arrived(Motion& motion, double guard_s) {
  const double start_s = motion.time_s();
  while (!motion.arrived()) {
    if (motion.time_s() - start_s >= guard_s) return guard_s;
    motion.step(kLoopDt_s);
  }
  return motion.time_s() - start_s;
}

}  // namespace

double guided_leg_time_s(const FlightParams& p, double distance_m) {
  const Vector3d start(0.0, 0.0, p.mission_alt_m);
  GuidedMotion motion(p, start);
  return fly_until_arrived(motion, start + Vector3d(std::max(distance_m, 0.0), 0.0, 0.0),
                           time_guard_s(distance_m, p.wpnav_speed_mps));
}

double guided_penalty_time_s(const FlightParams& p, double leg_m, double proc_s) {
  const Vector3d home(0.0, 0.0, p.mission_alt_m);
  const Vector3d next = home + Vector3d(std::max(leg_m, 0.0), 0.0, 0.0);
  GuidedMotion motion(p, home);
  motion.set_position_target(next);
  const double guard_s = time_guard_s(leg_m, p.wpnav_speed_mps);
  // Half a step of tolerance so that proc_s = k * dt lands on step k.
  for (long long n = 1; motion.time_s() < proc_s - 0.5 * kLoopDt_s; ++n) {
    if (motion.arrived() || motion.time_s() > guard_s) return guided_leg_time_s(p, leg_m);
    motion.step(kLoopDt_s);
    // A long procT on a long leg: skip the cruise, but never past the return order.
    const double steps_left = std::floor((proc_s - motion.time_s()) / kLoopDt_s) - 2.0;
    if (n % kCruiseCheckSteps == 0 && steps_left >= 1.0)
      motion.skip_steady_cruise(kCruiseMargin_s, static_cast<long long>(steps_left));
  }
  if (motion.arrived()) return guided_leg_time_s(p, leg_m);
  return fly_until_arrived(motion, home, guard_s);
}

SlowGoTimes guided_slow_go_times(const FlightParams& p, double leg_m, double proc_s,
                                 double speed_mps) {
  const Vector3d home(0.0, 0.0, p.mission_alt_m);
  const Vector3d next = home + Vector3d(std::max(leg_m, 0.0), 0.0, 0.0);
  GuidedMotion motion(p, home);
  motion.set_max_speed_xy(speed_mps);
  motion.set_position_target(next);
  const double guard_s = time_guard_s(leg_m, std::min(speed_mps, p.wpnav_speed_mps));
  while (motion.time_s() < proc_s - 0.5 * kLoopDt_s) {
    if (motion.arrived() || motion.time_s() > guard_s)
      return {motion.time_s(), guided_leg_time_s(p, leg_m)};
    motion.step(kLoopDt_s);
  }
  if (motion.arrived()) return {motion.time_s(), guided_leg_time_s(p, leg_m)};
  GuidedMotion back = motion;
  const double at_result_s = motion.time_s();
  motion.set_max_speed_xy(p.wpnav_speed_mps);
  const double on_s = fly_until_arrived(motion, next, guard_s);
  back.set_max_speed_xy(p.wpnav_speed_mps);
  return {at_result_s + on_s, fly_until_arrived(back, home, guard_s)};
}

double guided_takeoff_time_s(const FlightParams& p) {
  // Takeoff ends within 0.3 m of the altitude and under 0.2 m/s (calibration/README.md).
  GuidedMotion motion(p, Vector3d::Zero());
  motion.set_position_target(Vector3d(0.0, 0.0, p.mission_alt_m));
  const double guard_s = time_guard_s(p.mission_alt_m, p.wpnav_speed_up_mps);
  while (!motion.arrived(0.3, 0.2) && motion.time_s() < guard_s) motion.step(kLoopDt_s);
  return p.takeoff_delay_s + motion.time_s();
}

double land_mode_time_s(const FlightParams& p) {
  LandDescent descent(p, p.mission_alt_m);
  double t_s = 0.0;
  const double guard_s = time_guard_s(p.mission_alt_m, p.land_speed_mps) + p.land_detect_delay_s;
  while (!descent.touched_down() && t_s < guard_s) {
    descent.step(kLoopDt_s);
    t_s += kLoopDt_s;
  }
  // The land detector's delay is a closed form here; the stepped descent counts it in landed().
  return t_s + p.land_detect_delay_s;
}

double auto_leg_time_s(const FlightParams& p, double distance_m) {
  // The table's AUTO legs start with the command: the start delay, then the S-curve.
  const Vector3d start(0.0, 0.0, p.mission_alt_m);
  AutoNavigator nav(p, start);
  nav.set_current_item(start + Vector3d(std::max(distance_m, 0.0), 0.0, 0.0));
  return fly_auto_until_arrived(nav,
                                p.auto_start_delay_s + time_guard_s(distance_m, p.wpnav_speed_mps));
}

double auto_leg_flight_time_s(const FlightParams& p, double distance_m) {
  const Vector3d start(0.0, 0.0, p.mission_alt_m);
  AutoMotion motion(p, start);
  motion.set_destination(start + Vector3d(std::max(distance_m, 0.0), 0.0, 0.0));
  return fly_auto_until_arrived(motion, time_guard_s(distance_m, p.wpnav_speed_mps));
}

double auto_penalty_time_s(const FlightParams& p, double leg_m, double proc_s) {
  // A mission's abort: the go command (DO_SET_MISSION_CURRENT to wp_{i+1}) at 0, the leg
  // starting STAYGO_AUTO_START_DELAY later, the return (wp_i made current again) at proc_s;
  // timed from the return until the arrival rule holds at wp_i. The emulator flies the same
  // AutoNavigator, so `fly --mode auto` and `simulate --profile auto` agree.
  const double leg_s = auto_leg_time_s(p, leg_m);
  if (proc_s >= leg_s) return leg_s;
  const Vector3d home(0.0, 0.0, p.mission_alt_m);
  AutoNavigator nav(p, home);
  nav.set_current_item(home + Vector3d(std::max(leg_m, 0.0), 0.0, 0.0));
  const double guard_s = p.auto_start_delay_s + time_guard_s(leg_m, p.wpnav_speed_mps);
  while (nav.time_s() < proc_s - 0.5 * kLoopDt_s) {
    if (nav.arrived() || nav.time_s() > guard_s) return leg_s;
    nav.step(kLoopDt_s);
  }
  if (nav.arrived()) return leg_s;
  nav.set_current_item(home);  // replanned from the stopping point (at once, if it had left)
  return fly_auto_until_arrived(nav, guard_s);
}

SlowGoTimes auto_slow_go_times(const FlightParams& p, double leg_m, double proc_s,
                               double speed_mps) {
  const Vector3d home(0.0, 0.0, p.mission_alt_m);
  AutoNavigator nav(p, home);
  nav.set_speed_xy(speed_mps);
  nav.set_current_item(home + Vector3d(std::max(leg_m, 0.0), 0.0, 0.0));
  const double guard_s =
      p.auto_start_delay_s + time_guard_s(leg_m, std::min(speed_mps, p.wpnav_speed_mps));
  while (nav.time_s() < proc_s - 0.5 * kLoopDt_s) {
    if (nav.arrived() || nav.time_s() > guard_s) return {nav.time_s(), auto_leg_time_s(p, leg_m)};
    nav.step(kLoopDt_s);
  }
  if (nav.arrived()) return {nav.time_s(), auto_leg_time_s(p, leg_m)};
  AutoNavigator back = nav;
  const double at_result_s = nav.time_s();
  nav.set_speed_xy(p.wpnav_speed_mps);
  const double on_s = fly_auto_until_arrived(nav, guard_s);
  back.set_speed_xy(p.wpnav_speed_mps);
  back.set_current_item(home);
  return {at_result_s + on_s, fly_auto_until_arrived(back, guard_s)};
}

double auto_penalty_after_leaving_s(const FlightParams& p, double leg_m, double proc_s) {
  // The SITL table's penalty rows count proc_s from the vehicle starting toward wp_{i+1}.
  return auto_penalty_time_s(p, leg_m, proc_s + p.auto_start_delay_s);
}

std::string_view to_string(Profile profile) {
  return profile == Profile::guided ? "guided" : "auto";
}

Expected<Profile> parse_profile(std::string_view text) {
  if (text == "guided") return Profile::guided;
  if (text == "auto") return Profile::auto_mission;
  return Error{ErrorCode::invalid_input,
               fmt::format("unknown profile '{}' (expected guided or auto)", text)};
}

std::unique_ptr<FlightModel> make_kinematic_model(const FlightParams& params, Profile profile) {
  return std::make_unique<KinematicModel>(params, profile);
}

}  // namespace staygo::flight
