#include "executor/flight_phases.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace staygo::executor {

namespace ml = staygo::mavlink;

std::optional<double> ThresholdDetector::feed(double t_s, double distance, double speed) {
  if (t_s < not_before_s_) return std::nullopt;
  const bool holds = distance < distance_max_ && speed < speed_max_;
  std::optional<double> out;
  if (holds) {
    if (!have_prev_) return t_s;
    // Where each quantity crossed its threshold (linear between the samples); the rule holds
    // from the later of the two.
    const auto crossing = [&](double before, double after, double limit) {
      if (before < limit || before <= after) return prev_t_;
      return prev_t_ + (before - limit) / (before - after) * (t_s - prev_t_);
    };
    const double t =
        std::max(crossing(prev_d_, distance, distance_max_), crossing(prev_v_, speed, speed_max_));
    out = std::clamp(t, std::max(prev_t_, not_before_s_), t_s);
  }
  have_prev_ = true;
  prev_t_ = t_s;
  prev_d_ = distance;
  prev_v_ = speed;
  return out;
}

Status still_in(const VehicleLink& link, uint32_t mode) {
  if (link.mode() != mode)
    return Error{ErrorCode::pilot_override,
                 fmt::format("the vehicle left {} (now mode {} {}, set by the pilot or "
                             "another GCS) at vehicle time {:.1f} s",
                             ml::copter_mode_name(mode), link.mode(),
                             ml::copter_mode_name(link.mode()), link.now_s())};
  if (!link.armed()) return Error{ErrorCode::vehicle_refused, "the vehicle disarmed in flight"};
  return Ok{};
}

Status wait_for(VehicleLink& link, const std::function<Expected<bool>()>& done, double deadline_s,
                const std::string& what, const std::function<Status()>& check) {
  for (;;) {
    auto d = done();
    if (!d) return d.error();
    if (*d) return Ok{};
    if (link.now_s() > deadline_s)
      return Error{ErrorCode::link_timeout,
                   fmt::format("timeout: {} did not happen in time", what)};
    if (check)
      if (auto s = check(); !s) return s;
    if (auto s = link.pump(2); !s) return s;
  }
}

Expected<double> wait_arrival(VehicleLink& link, const Eigen::Vector3d& target_ned_m,
                              const ExecutorOptions& options, double not_before_s,
                              double deadline_s, const std::string& what) {
  ThresholdDetector detector(options.arrival_radius_m, options.arrival_speed_mps, not_before_s);
  std::optional<double> at;
  auto s = wait_for(
      link,
      [&]() -> Expected<bool> {
        for (const auto& p : link.take_samples()) {
          if (!at)
            at = detector.feed(p.t_s, (p.pos_ned_m - target_ned_m).norm(), p.vel_ned_mps.norm());
        }
        return at.has_value();
      },
      deadline_s, what);
  if (!s) return s.error();
  return *at;
}

Expected<TakeoffTimes> prepare_and_take_off(
    VehicleLink& link, const ExecutorOptions& options, double timeout_s, const Logger& log,
    const std::function<Status(const TakeoffTimes&)>& before_arming) {
  // Telemetry first: the vehicle clock and the ground position come from it.
  if (auto s = link.set_message_rate(ml::LocalPositionNed::kId, options.telemetry_hz); !s)
    return s.error();
  if (auto s = link.set_message_rate(ml::GlobalPositionInt::kId, options.telemetry_hz); !s)
    log(fmt::format("warning: {} (the clock then runs on LOCAL_POSITION_NED alone)",
                    s.error().message));
  if (auto s = link.set_message_rate(ml::ExtendedSysState::kId, options.telemetry_hz); !s)
    log(fmt::format("warning: {} (landing is then detected by the disarm)", s.error().message));
  const double until = link.local_now_s() + 10.0;
  while (!link.last_position()) {
    if (link.local_now_s() > until)
      return Error{ErrorCode::no_position,
                   "no LOCAL_POSITION_NED from the vehicle (no EKF origin yet?)"};
    if (auto s = link.pump(20); !s) return s.error();
  }
  link.take_samples();
  TakeoffTimes out;
  out.ground_ned_m = link.last_position()->pos_ned_m;
  if (before_arming)
    if (auto s = before_arming(out); !s) return s.error();
  if (auto r = link.set_mode(ml::copter_mode::guided); !r) return r.error();
  if (auto r = link.command(ml::cmd::component_arm_disarm, {1, 0, 0, 0, 0, 0, 0}); !r)
    return r.error().prefixed("arming");
  auto sent = link.command(ml::cmd::nav_takeoff, {0, 0, 0, std::numeric_limits<float>::quiet_NaN(),
                                                  0, 0, static_cast<float>(options.mission_alt_m)});
  if (!sent) return sent.error().prefixed("takeoff");
  out.command_s = *sent;
  const double target_down = out.ground_ned_m.z() - options.mission_alt_m;
  ThresholdDetector detector(options.takeoff_tolerance_m, options.takeoff_speed_mps, *sent);
  std::optional<double> at;
  auto s = wait_for(
      link,
      [&]() -> Expected<bool> {
        for (const auto& p : link.take_samples())
          if (!at)
            at = detector.feed(p.t_s, std::abs(p.pos_ned_m.z() - target_down),
                               std::abs(p.vel_ned_mps.z()));
        return at.has_value();
      },
      *sent + timeout_s, "the takeoff", [&] { return still_in(link, ml::copter_mode::guided); });
  if (!s) return s.error();
  out.at_altitude_s = *at;
  return out;
}

Expected<std::pair<double, double>> land(VehicleLink& link, double deadline_after_s) {
  auto sent = link.set_mode(ml::copter_mode::land);
  if (!sent) return sent.error().prefixed("landing");
  const double t = *sent;
  // Disarmed on touchdown is a landing; another mode before it is the pilot's.
  auto s = wait_for(
      link, [&]() -> Expected<bool> { return link.on_ground_seen_s() >= t; }, t + deadline_after_s,
      "the landing",
      [&]() -> Status {
        if (link.mode() != ml::copter_mode::land) return still_in(link, ml::copter_mode::land);
        return Ok{};
      });
  if (!s) return s.error();
  return std::pair{t, link.on_ground_seen_s()};
}

void safe_action(VehicleLink& link, bool airborne, const Logger& log) {
  if (!airborne) {
    if (!link.armed()) return;
    log("safe action: disarming on the ground");
    if (auto r = link.command(ml::cmd::component_arm_disarm); !r)
      log(fmt::format("safe action failed: {}", r.error().message));
    return;
  }
  log("safe action: BRAKE, then RTL");
  if (auto r = link.set_mode(ml::copter_mode::brake); !r)
    log(fmt::format("safe action: {}", r.error().message));
  // Let it stop (bounded in local time), then hand over to the autopilot's RTL.
  const double until = link.local_now_s() + 3.0;
  while (link.local_now_s() < until) {
    if (!link.pump(10)) break;
    const auto& p = link.last_position();
    if (p && p->vel_ned_mps.norm() < 0.5) break;
  }
  if (auto r = link.set_mode(ml::copter_mode::rtl); !r)
    log(fmt::format("safe action: {}", r.error().message));
}

}  // namespace staygo::executor
