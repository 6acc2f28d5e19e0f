// GuidedMotion and the S-curve, in the style of ArduPilot's test_scurve.cpp: named cases, each
// checked against the physical limits and against independent computations.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "flight/auto_motion.hpp"
#include "flight/motion.hpp"
#include "flight/scurve.hpp"
#include "flight/timings.hpp"

using namespace staygo::flight;

namespace {

struct LegCase {
  const char* name;
  double distance_m;
  double speed_mps;
};

const std::vector<LegCase> kLegCases{
    {"short_0.5m", 0.5, 4.0}, {"short_3m", 3.0, 4.0},      {"paper_50m", 50.0, 4.0},
    {"slow_1mps", 40.0, 1.0}, {"fast_20mps", 300.0, 20.0}, {"long_5km", 5000.0, 4.0},
};

FlightParams with_speed(double speed_mps) {
  FlightParams p;
  p.wpnav_speed_mps = speed_mps;
  return p;
}

TEST(GuidedMotion, ShapedTargetRespectsLimitsAndIntegrates) {
  for (const auto& c : kLegCases) {
    SCOPED_TRACE(c.name);
    const FlightParams p = with_speed(c.speed_mps);
    GuidedMotion m(p, {0, 0, 10});
    m.set_position_target({c.distance_m, 0, 10});
    double path_m = 0.0;  // integrated speed
    Eigen::Vector3d prev_accel = Eigen::Vector3d::Zero();
    const double guard_s = 60.0 + 5.0 * c.distance_m / c.speed_mps;  // runaway guard
    while (m.time_s() < guard_s && !m.arrived()) {
      const Eigen::Vector3d prev_pos = m.target().pos_m;
      const Eigen::Vector3d prev_vel = m.target().vel_mps;
      m.step(kLoopDt_s);
      const auto& t = m.target();
      ASSERT_LE(t.vel_mps.norm(), c.speed_mps * (1 + 1e-9) + 1e-9);
      ASSERT_LE(t.accel_mps2.norm(), p.wpnav_accel_mps2 * (1 + 1e-9));
      ASSERT_LE((t.accel_mps2 - prev_accel).norm() / kLoopDt_s, p.psc_jerk_xy_mps3 * (1 + 1e-6));
      // Finite difference of position = mean of the velocities over the step.
      const Eigen::Vector3d fd = (t.pos_m - prev_pos) / kLoopDt_s;
      ASSERT_NEAR((fd - 0.5 * (t.vel_mps + prev_vel)).norm(), 0.0, 1e-6);
      path_m += 0.5 * (t.vel_mps.norm() + prev_vel.norm()) * kLoopDt_s;
      prev_accel = t.accel_mps2;
    }
    ASSERT_TRUE(m.arrived());
    // Straight line without reversal: the path length is the distance flown.
    EXPECT_NEAR(path_m, m.target().pos_m.x(), 1e-3 + 1e-6 * c.distance_m);
    EXPECT_NEAR(m.vehicle().pos_m.x(), c.distance_m, p.arrival_radius_m);
  }
}

TEST(GuidedMotion, LegTimeMonotoneInDistanceAndDecreasingInSpeed) {
  const FlightParams p;
  double last = -1.0;
  for (double d : {0.5, 1.5, 2.0, 5.0, 10.0, 25.0, 50.0, 100.0, 400.0, 1000.0, 5000.0}) {
    const double t = guided_leg_time_s(p, d);
    EXPECT_GE(t, last) << d;
    last = t;
  }
  double slower = 1e9;
  for (double v : {1.0, 2.0, 4.0, 8.0, 12.0, 20.0}) {
    const double t = guided_leg_time_s(with_speed(v), 200.0);
    EXPECT_LT(t, slower) << v;
    slower = t;
  }
}

TEST(GuidedMotion, LongLegsGrowByDistanceOverSpeed) {
  for (double v : {1.0, 4.0, 10.0}) {
    const FlightParams p = with_speed(v);
    const double a = guided_leg_time_s(p, 1000.0);
    const double b = guided_leg_time_s(p, 2000.0);
    EXPECT_NEAR(b - a, 1000.0 / v, 2 * kLoopDt_s) << v;
  }
}

TEST(GuidedMotion, WithinArrivalRadiusIsArrivedAtOnce) {
  EXPECT_EQ(guided_leg_time_s(FlightParams{}, 0.5), 0.0);
}

TEST(GuidedMotion, AbortBrakesAndReturns) {
  const FlightParams p;
  GuidedMotion m(p, {0, 0, 10});
  m.set_position_target({50, 0, 10});
  while (m.time_s() < 8.0) m.step(kLoopDt_s);
  const double x_at_abort = m.vehicle().pos_m.x();
  const double t = fly_until_arrived(m, {0, 0, 10}, 100.0);
  EXPECT_LT(t, 100.0);
  // A return can never beat flying the way back at cruise speed.
  EXPECT_GT(t, x_at_abort / p.wpnav_speed_mps);
  EXPECT_LE(m.vehicle().pos_m.norm() - 10.0, p.arrival_radius_m);
}

TEST(GuidedPenalty, MonotoneWhileCruisingAndLegTimePastArrival) {
  const FlightParams p;
  const double leg = guided_leg_time_s(p, 50.0);
  double last = 0.0;
  // Until braking for wp_{i+1} starts the penalty grows with procT; later it can shrink
  // again (the vehicle is slowing anyway), as SITL's own 12 s row shows.
  for (double proc = 0.5; proc <= 11.0; proc += 0.5) {
    const double t = guided_penalty_time_s(p, 50.0, proc);
    EXPECT_GT(t, last) << proc;
    last = t;
  }
  EXPECT_DOUBLE_EQ(guided_penalty_time_s(p, 50.0, leg + 0.1), leg);
  EXPECT_DOUBLE_EQ(guided_penalty_time_s(p, 50.0, 100.0), leg);
}

TEST(GuidedPenalty, PlausibleForManyProcTimesAndSpeeds) {
  for (double v : {1.0, 4.0, 20.0}) {
    const FlightParams p = with_speed(v);
    for (double proc : {0.0, 1.0, 3.0, 7.0, 20.0, 60.0}) {
      const double t = guided_penalty_time_s(p, 100.0, proc);
      EXPECT_TRUE(std::isfinite(t));
      EXPECT_GE(t, 0.0);
      EXPECT_LE(t, 2.0 * guided_leg_time_s(p, 100.0) + 10.0) << v << " " << proc;
    }
  }
}

TEST(Vertical, TakeoffAndLandClosedForms) {
  FlightParams p;
  p.takeoff_delay_s = 0.0;
  p.land_detect_delay_s = 0.0;
  // Long climbs: each extra 100 m takes 100 m / WPNAV_SPEED_UP.
  p.mission_alt_m = 100.0;
  const double t100 = guided_takeoff_time_s(p);
  p.mission_alt_m = 200.0;
  EXPECT_NEAR(guided_takeoff_time_s(p) - t100, 100.0 / p.wpnav_speed_up_mps, 0.01);
  // Landing from at most LAND_ALT_LOW: LAND_SPEED all the way, plus the ramp to it.
  p.mission_alt_m = 10.0;
  const double land = land_mode_time_s(p);
  EXPECT_GT(land, 10.0 / p.land_speed_mps);
  EXPECT_LT(land, 10.0 / p.land_speed_mps + 1.5);
}

// ---- AUTO S-curves (as ArduPilot's test_scurve.cpp: named cases, physical limits) ----

struct CurveCase {
  const char* name;
  double distance_m;
  double speed_mps;
  double accel_mps2;
  double jerk_mps3;
  double input_tc_s;
};

const std::vector<CurveCase> kCurveCases{
    {"paper_100m", 100.0, 4.0, 2.5, 1.0, 0.15},   {"paper_25m", 25.0, 4.0, 2.5, 1.0, 0.15},
    {"short_2m", 2.0, 4.0, 2.5, 1.0, 0.15},       {"tiny_5cm", 0.05, 4.0, 2.5, 1.0, 0.15},
    {"crawl_0.1mps", 30.0, 0.1, 2.5, 1.0, 0.15},  {"fast_10mps", 200.0, 10.0, 2.5, 1.0, 0.15},
    {"fast_20mps", 800.0, 20.0, 5.0, 20.0, 0.15}, {"soft_accel", 60.0, 5.0, 0.5, 1.0, 0.15},
    {"tc_zero", 40.0, 4.0, 2.5, 1.0, 0.0},        {"tc_slow", 40.0, 4.0, 2.5, 3.0, 0.8},
};

FlightParams curve_params(const CurveCase& c) {
  FlightParams p;
  p.wpnav_speed_mps = c.speed_mps;
  p.wpnav_accel_mps2 = c.accel_mps2;
  p.wpnav_jerk_mps3 = c.jerk_mps3;
  p.atc_input_tc_s = c.input_tc_s;
  return p;
}

TEST(SCurve, PhysicalLimitsAndDerivatives) {
  for (const auto& c : kCurveCases) {
    SCOPED_TRACE(c.name);
    const SCurveLimits lim = SCurveLimits::from(curve_params(c));
    // AC_WPNav: snap = jerk * pi / (2 * max(tc, 0.1)) / 2, so one jerk ramp lasts 2 * max(tc, 0.1).
    EXPECT_NEAR(lim.jerk_time_s(), 2.0 * std::max(c.input_tc_s, 0.1), 1e-12);
    const SCurve s = SCurve::rest_to_rest(lim, c.distance_m);
    ASSERT_GT(s.duration_s(), 0.0);
    const AxisState end = s.state_at(s.duration_s());
    EXPECT_NEAR(end.pos_m, c.distance_m, 1e-9 * std::max(1.0, c.distance_m));
    EXPECT_NEAR(end.vel_mps, 0.0, 1e-9);
    EXPECT_NEAR(end.accel_mps2, 0.0, 1e-9);
    const double h = 1e-5;
    const int n = 4000;
    double prev_pos = 0.0;
    for (int i = 1; i < n; ++i) {
      const double t = s.duration_s() * i / n;
      const AxisState st = s.state_at(t);
      ASSERT_LE(st.vel_mps, lim.speed_mps * (1 + 1e-9)) << t;
      ASSERT_GE(st.vel_mps, -1e-9) << t;
      ASSERT_LE(std::fabs(st.accel_mps2), lim.accel_mps2 * (1 + 1e-9)) << t;
      ASSERT_LE(std::fabs(st.jerk_mps3), lim.jerk_mps3 * (1 + 1e-9)) << t;
      ASSERT_GE(st.pos_m, prev_pos - 1e-12) << t;
      prev_pos = st.pos_m;
      // Central differences of the closed form: position -> velocity -> acceleration -> jerk,
      // and the jerk's own slope (snap) within the limit.
      const AxisState a = s.state_at(t - h);
      const AxisState b = s.state_at(t + h);
      ASSERT_NEAR((b.pos_m - a.pos_m) / (2 * h), st.vel_mps, 1e-6) << t;
      ASSERT_NEAR((b.vel_mps - a.vel_mps) / (2 * h), st.accel_mps2, 1e-6) << t;
      ASSERT_NEAR((b.accel_mps2 - a.accel_mps2) / (2 * h), st.jerk_mps3, 1e-4) << t;
      ASSERT_LE(std::fabs(b.jerk_mps3 - a.jerk_mps3) / (2 * h), lim.snap_mps4 * (1 + 1e-3)) << t;
    }
  }
}

TEST(SCurve, LongLegDurationClosedForm) {
  // Independent closed forms for a leg long enough to cruise. 4 m/s cannot reach WPNAV_ACCEL
  // (peak a solves a * (tj + a / J) = v); 10 m/s holds it for t4 = (v - a (tj + a / J)) / a.
  for (const double speed : {4.0, 5.0, 10.0}) {
    SCOPED_TRACE(speed);
    FlightParams p;
    p.wpnav_speed_mps = speed;
    const SCurveLimits lim = SCurveLimits::from(p);
    const double tj = 0.3;  // 2 * ATC_INPUT_TC
    const double j = p.wpnav_jerk_mps3;
    const double a =
        std::min(p.wpnav_accel_mps2, j * (-tj + std::sqrt(tj * tj + 4 * speed / j)) / 2);
    const double t4 = std::max(0.0, (speed - a * (tj + a / j)) / a);
    const double phase_s = 2 * (tj + a / j) + t4;
    const double length_m = 500.0;
    const SCurve s = SCurve::rest_to_rest(lim, length_m);
    EXPECT_NEAR(s.accel_phase_s(), phase_s, 1e-9);
    EXPECT_NEAR(s.peak_speed_mps(), speed, 1e-9);
    EXPECT_NEAR(s.duration_s(), 2 * phase_s + (length_m - speed * phase_s) / speed, 1e-9);
  }
}

TEST(SCurve, ShortLegNeverCruisesAndCoversItsLength) {
  const FlightParams p;
  const SCurveLimits lim = SCurveLimits::from(p);
  for (const double d : {0.05, 0.5, 2.0, 8.0}) {
    SCOPED_TRACE(d);
    const SCurve s = SCurve::rest_to_rest(lim, d);
    EXPECT_LT(s.peak_speed_mps(), p.wpnav_speed_mps);
    EXPECT_NEAR(s.duration_s(), 2 * s.accel_phase_s(), 1e-9);
    EXPECT_NEAR(s.state_at(s.accel_phase_s()).pos_m, d / 2, 1e-9);
  }
}

// ---- AutoMotion: AC_WPNav's leg and the replanning on a new current item ----

TEST(AutoMotion, IdealTrackingFollowsTheCurveExactly) {
  for (const auto& c : kCurveCases) {
    if (c.distance_m < 1.0) continue;
    SCOPED_TRACE(c.name);
    const FlightParams p = curve_params(c);
    AutoMotion m(p, {0, 0, 10});
    m.set_destination({0, c.distance_m, 10});  // northwards: any horizontal direction
    const SCurve s = SCurve::rest_to_rest(SCurveLimits::from(p), c.distance_m);
    double worst_track_m = 0.0;
    double worst_clock_m = 0.0;
    while (!m.reached_destination() && m.time_s() < s.duration_s() + 5.0) {
      m.step(kLoopDt_s);
      ASSERT_NEAR(m.vehicle().pos_m.x(), 0.0, 1e-12);
      worst_track_m = std::max(worst_track_m, (m.vehicle().pos_m - m.target().pos_m).norm());
      // The vehicle keeps up, so track_dt_scalar stays (all but) 1 and the curve runs on real
      // time; where the target speed tends to 0 the 400 Hz integration's tiny lag dips it.
      worst_clock_m =
          std::max(worst_clock_m, std::fabs(m.target().pos_m.y() - s.state_at(m.time_s()).pos_m));
    }
    // The target is advanced to the end of the step before the vehicle flies it (as in
    // ArduCopter's loop), so the vehicle runs one loop step ahead of the printed target.
    EXPECT_LT(worst_track_m, 1.1 * c.speed_mps * kLoopDt_s + 1e-3);
    EXPECT_LT(worst_clock_m, 0.1);
    EXPECT_TRUE(m.reached_destination());
    EXPECT_LT(m.time_s(), s.duration_s() + 1.0);
    EXPECT_NEAR(m.target().pos_m.y(), c.distance_m, 1e-9);
    while (!m.arrived() && m.time_s() < s.duration_s() + 5.0) m.step(kLoopDt_s);
    EXPECT_TRUE(m.arrived());
  }
}

TEST(AutoMotion, NewItemReplansFromTheStoppingPoint) {
  const FlightParams p;
  AutoMotion m(p, {0, 0, 10});
  m.set_destination({50, 0, 10});
  while (m.time_s() < 6.0) m.step(kLoopDt_s);
  const double x = m.vehicle().pos_m.x();
  const double v = m.vehicle().vel_mps.x();
  ASSERT_GT(v, p.wpnav_accel_mps2 / p.psc_posxy_p);  // past the linear region of the controller
  // stopping_distance: half the linear distance a/p^2 plus v^2 / 2a.
  const double stop_x = x + p.wpnav_accel_mps2 / 2 + v * v / (2 * p.wpnav_accel_mps2);
  EXPECT_NEAR(m.stopping_point_m().x(), stop_x, 1e-9);
  m.set_destination({0, 0, 10});
  EXPECT_FALSE(m.reached_destination());
  m.step(kLoopDt_s);
  // The new S-curve starts at the stopping point at rest (it moves by jerk * dt^3 / 6 at most).
  EXPECT_NEAR(m.target().pos_m.x(), stop_x, 1e-6);
  EXPECT_NEAR(m.target().vel_mps.x(), 0.0, 1e-3);
  double max_x = 0.0;
  while (!m.arrived() && m.time_s() < 60.0) {
    m.step(kLoopDt_s);
    max_x = std::max(max_x, m.vehicle().pos_m.x());
  }
  EXPECT_TRUE(m.arrived());
  // The vehicle brakes before the stopping point: braking overlaps the way back.
  EXPECT_LT(max_x, stop_x);
  EXPECT_GT(max_x, x);
}

// The mission's penalty (procT from the go command) against a second computation: a bare
// AutoMotion leaving at once, told to return procT - STAYGO_AUTO_START_DELAY later (what the
// vehicle has flown when the result comes).
TEST(AutoProfile, MissionPenaltyCountsTheStartDelay) {
  const FlightParams p;
  for (double proc : {1.5, 4.0, 8.0, 12.0}) {
    AutoMotion m(p, {0, 0, 10});
    m.set_destination({50, 0, 10});
    while (m.time_s() < proc - p.auto_start_delay_s - 0.5 * kLoopDt_s) m.step(kLoopDt_s);
    m.set_destination({0, 0, 10});
    const double start = m.time_s();
    while (!m.arrived()) m.step(kLoopDt_s);
    EXPECT_NEAR(auto_penalty_time_s(p, 50, proc), m.time_s() - start, 1.01 * kLoopDt_s) << proc;
    EXPECT_NEAR(auto_penalty_after_leaving_s(p, 50, proc - p.auto_start_delay_s),
                m.time_s() - start, 1.01 * kLoopDt_s)
        << proc;
  }
  // A result before the vehicle has left: it is still at wp_i.
  EXPECT_DOUBLE_EQ(auto_penalty_time_s(p, 50, 0.5 * p.auto_start_delay_s), 0.0);
}

// After a hold the next leg is the model's leg (a fresh AC_WPNav at the vehicle, the start
// delay): an AutoMotion reused across the hold would start it ~2.3 s late.
TEST(AutoProfile, NavigatorLegAfterAHoldIsTheModelsLeg) {
  const FlightParams p;
  AutoNavigator nav(p, {0, 0, 10});
  nav.set_current_item({50, 0, 10});
  EXPECT_TRUE(nav.leg_pending());
  EXPECT_FALSE(nav.reached_destination());
  while (!nav.arrived()) nav.step(kLoopDt_s);
  EXPECT_NEAR(nav.time_s(), auto_leg_time_s(p, 50), 0.5 * kLoopDt_s);
  while (!nav.reached_destination()) nav.step(kLoopDt_s);
  for (int i = 0; i < 4000; ++i) nav.step(kLoopDt_s);  // a 10 s hold
  const double start = nav.time_s();
  nav.set_current_item({100, 0, 10});
  while (!nav.arrived()) nav.step(kLoopDt_s);
  EXPECT_NEAR(nav.time_s() - start, auto_leg_time_s(p, 50), 1.01 * kLoopDt_s);
  // A second command while the leg waits restarts the delay.
  AutoNavigator twice(p, {0, 0, 10});
  twice.set_current_item({50, 0, 10});
  for (int i = 0; i < 100; ++i) twice.step(kLoopDt_s);
  twice.set_current_item({-50, 0, 10});
  EXPECT_EQ(twice.destination_m().x(), -50.0);
  while (!twice.arrived()) twice.step(kLoopDt_s);
  EXPECT_NEAR(twice.time_s(), 100 * kLoopDt_s + auto_leg_time_s(p, 50), 1.01 * kLoopDt_s);
}

TEST(AutoProfile, LegMonotoneAndPenaltyRules) {
  const FlightParams p;
  double last = -1;
  for (double d : {0.5, 2.0, 10.0, 50.0, 100.0, 1000.0}) {
    const double t = auto_leg_time_s(p, d);
    EXPECT_GE(t, last);
    last = t;
  }
  // Long legs add distance / WPNAV_SPEED, to the loop step that detects the arrival.
  EXPECT_NEAR(auto_leg_time_s(p, 2000) - auto_leg_time_s(p, 1000), 1000 / p.wpnav_speed_mps,
              kLoopDt_s + 1e-9);
  EXPECT_NEAR(auto_leg_time_s(p, 50) - auto_leg_flight_time_s(p, 50), p.auto_start_delay_s, 1e-9);
  const double leg = auto_leg_time_s(p, 50);
  EXPECT_DOUBLE_EQ(auto_penalty_time_s(p, 50, leg), leg);
  // procT from the go command: the vehicle leaves STAYGO_AUTO_START_DELAY (0.69 s) after it, and
  // 1 s after the command it is still within the arrival rule of wp_i (0 s back).
  EXPECT_DOUBLE_EQ(auto_penalty_time_s(p, 50, 1.0), 0.0);
  double prev = 0.0;
  for (double proc = 2; proc < 12; proc += 1) {
    const double t = auto_penalty_time_s(p, 50, proc);
    EXPECT_GT(t, prev) << proc;
    prev = t;
    // Replanning beats "stop, then fly back": never longer than a brake at WPNAV_ACCEL from
    // full speed plus a fresh leg over the whole way out.
    EXPECT_LT(t, p.wpnav_speed_mps / p.wpnav_accel_mps2 + 2.0 + auto_leg_flight_time_s(p, 50))
        << proc;
  }
}

// The cruise skipped in closed form (fly_until_arrived) against the same motion stepped at
// 400 Hz all the way: within one loop step, for long legs and slow, fast and sluggish vehicles.
double fully_integrated_leg_s(const FlightParams& p, double distance_m) {
  GuidedMotion m(p, {0, 0, p.mission_alt_m});
  m.set_position_target({distance_m, 0, p.mission_alt_m});
  while (!m.arrived()) m.step(kLoopDt_s);
  return m.time_s();
}

TEST(GuidedMotion, SkippedCruiseMatchesTheFullIntegration) {
  std::vector<FlightParams> vehicles(4);
  vehicles[1].wpnav_speed_mps = 20.0;  // WPNAV_SPEED's maximum
  vehicles[2].wpnav_speed_mps = 1.0;
  vehicles[3].psc_velxy_i = 0.02;  // a slowly settling integrator (PSC_VELXY_I's minimum)
  vehicles[3].wpnav_accel_mps2 = 0.5;
  for (std::size_t v = 0; v < vehicles.size(); ++v) {
    for (double d : {600.0, 1500.0, 4000.0, 12345.6}) {
      SCOPED_TRACE(testing::Message() << "vehicle " << v << ", " << d << " m");
      const double full_s = fully_integrated_leg_s(vehicles[v], d);
      // The same loop step, and the clock advanced as the additions would: equal to the bit.
      EXPECT_EQ(guided_leg_time_s(vehicles[v], d), full_s);
    }
  }
}

TEST(GuidedMotion, RepeatedAdditionInClosedFormRoundsLikeTheLoop) {
  for (double x0 : {0.0, 0.0025, 1.0, 13.0, 1000.3, 65535.9})
    for (long long n : {1LL, 7LL, 1000LL, 123457LL, 3000000LL}) {
      double loop = x0;
      for (long long i = 0; i < n; ++i) loop += kLoopDt_s;
      EXPECT_EQ(add_repeatedly(x0, kLoopDt_s, n), loop) << x0 << " + " << n << " steps";
    }
}

TEST(GuidedPenalty, SkippedCruiseMatchesTheFullIntegration) {
  // Told to return after proc_s on a long leg: out, brake, back; against the same motion
  // stepped at 400 Hz all the way.
  const FlightParams p;
  for (double proc_s : {30.0, 200.0, 900.0}) {
    GuidedMotion m(p, {0, 0, 10});
    m.set_position_target({20000, 0, 10});
    while (m.time_s() < proc_s - 0.5 * kLoopDt_s) m.step(kLoopDt_s);
    const double turn_s = m.time_s();
    m.set_position_target({0, 0, 10});
    while (!m.arrived()) m.step(kLoopDt_s);
    EXPECT_EQ(guided_penalty_time_s(p, 20000, proc_s), m.time_s() - turn_s) << proc_s;
  }
}

TEST(GuidedMotion, SkipHappensOnlyInSteadyCruiseAndKeepsTheBrakingAhead) {
  const FlightParams p;
  GuidedMotion m(p, {0, 0, 10});
  m.set_position_target({20000, 0, 10});
  m.step(kLoopDt_s);
  EXPECT_EQ(m.skip_steady_cruise(60.0), 0);  // still accelerating
  for (int i = 0; i < 400 * 60; ++i) m.step(kLoopDt_s);
  const double before_m = m.vehicle().pos_m.x();
  const long long skipped = m.skip_steady_cruise(60.0);
  ASSERT_GT(skipped, 0);
  // Moved on by exactly the skipped steps at the cruise speed, and 60 s of cruise plus the
  // braking distance are left: v^2 / a = 6.4 m, plus the shaper's linear zone
  // 0.5 a / (j / 2a)^2 = 1.25 m, plus less than one step.
  EXPECT_NEAR(m.vehicle().pos_m.x() - before_m, skipped * kLoopDt_s * p.wpnav_speed_mps, 1e-6);
  const double left_m = 20000 - m.target().pos_m.x();
  EXPECT_GE(left_m, 60.0 * 4.0 + 6.4 + 1.25 - 1e-6);
  EXPECT_LT(left_m, 60.0 * 4.0 + 6.4 + 1.25 + 4.0 * kLoopDt_s);
  EXPECT_EQ(m.skip_steady_cruise(60.0), 0);  // nothing more to skip
}

TEST(GuidedMotion, LegCostDoesNotGrowWithLength) {
  // 10 000 km: 2.5e6 s of flight, a billion loop steps if integrated; the closed form gives
  // distance / speed plus the same acceleration and braking as a 10 km leg.
  const FlightParams p;
  const double a = guided_leg_time_s(p, 10000.0);
  const double b = guided_leg_time_s(p, 1e5);
  EXPECT_NEAR(b - a, (1e5 - 10000.0) / p.wpnav_speed_mps, 2 * kLoopDt_s);
}

}  // namespace

// ---- The third decision: go slowly until the result is in (MAV_CMD_DO_CHANGE_SPEED) ----

TEST(SlowGo, AtCruiseSpeedItIsThePlainLegAndPenalty) {
  const FlightParams p;
  for (const double leg_m : {25.0, 50.0, 100.0}) {
    for (const double proc_s : {2.0, 6.0, 10.0, 14.0, 40.0}) {
      SCOPED_TRACE(::testing::Message() << leg_m << " m, procT " << proc_s);
      const auto guided = guided_slow_go_times(p, leg_m, proc_s, p.wpnav_speed_mps);
      EXPECT_EQ(guided.return_s, guided_penalty_time_s(p, leg_m, proc_s));
      EXPECT_NEAR(guided.arrival_s, std::max(guided_leg_time_s(p, leg_m), 0.0), 1e-9);
      const auto automatic = auto_slow_go_times(p, leg_m, proc_s, p.wpnav_speed_mps);
      EXPECT_EQ(automatic.return_s, auto_penalty_time_s(p, leg_m, proc_s));
      EXPECT_NEAR(automatic.arrival_s, auto_leg_time_s(p, leg_m), 1e-9);
    }
  }
}

TEST(SlowGo, SlowerIsCloserToComeBackAndLaterToArrive) {
  // Against the plain kinematics: a slower first part leaves the vehicle nearer wp_i at the
  // result (a shorter way back) and farther from wp_{i+1} (a later arrival), in both profiles,
  // and the arrival is at least the slow part plus the rest at cruise speed.
  const FlightParams p;
  const double leg_m = 50;
  for (const double proc_s : {4.0, 8.0, 12.0}) {
    double last_back = 0;
    double last_arrival = 1e9;
    for (const double v : {0.5, 1.0, 2.0, 3.0, 4.0}) {
      SCOPED_TRACE(::testing::Message() << "procT " << proc_s << ", v " << v);
      const auto g = guided_slow_go_times(p, leg_m, proc_s, v);
      const auto a = auto_slow_go_times(p, leg_m, proc_s, v);
      EXPECT_GT(g.return_s, last_back);
      EXPECT_LT(g.arrival_s, last_arrival);
      EXPECT_GE(g.arrival_s, std::max(proc_s, (leg_m - v * proc_s) / p.wpnav_speed_mps));
      EXPECT_GE(a.arrival_s, std::max(proc_s, (leg_m - v * proc_s) / p.wpnav_speed_mps));
      last_back = g.return_s;
      last_arrival = g.arrival_s;
    }
  }
}

TEST(SCurve, FromSpeedEndsAtRestAtItsDistance) {
  const FlightParams p;
  const SCurveLimits lim = SCurveLimits::from(p);
  for (const double v0 : {0.5, 2.0, 3.9}) {
    for (const double d : {10.0, 30.0, 200.0}) {
      SCOPED_TRACE(::testing::Message() << v0 << " m/s, " << d << " m");
      const SCurve s = SCurve::from_speed(lim, v0, d);
      EXPECT_DOUBLE_EQ(s.state_at(0).vel_mps, v0);
      const auto end = s.state_at(s.duration_s());
      EXPECT_NEAR(end.vel_mps, 0.0, 1e-6);
      EXPECT_NEAR(end.pos_m, d, 1e-6);
      EXPECT_LE(s.peak_speed_mps(), lim.speed_mps + 1e-9);
      // Speed never above the peak, acceleration within the limit, along the whole curve.
      for (double t = 0; t < s.duration_s(); t += 0.05) {
        const auto st = s.state_at(t);
        EXPECT_LE(st.vel_mps, s.peak_speed_mps() + 1e-9);
        EXPECT_LE(std::fabs(st.accel_mps2), lim.accel_mps2 + 1e-9);
      }
    }
  }
}
