#include "executor/mission_executor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/text.hpp"
#include "mission/plan.hpp"

namespace staygo::executor {

namespace ml = staygo::mavlink;
using policies::Decision;
using sim::EventKind;

ExecutorOptions ExecutorOptions::from(const flight::FlightParams& params) {
  ExecutorOptions o;
  o.mission_alt_m = params.mission_alt_m;
  o.arrival_radius_m = params.arrival_radius_m;
  o.arrival_speed_mps = params.arrival_speed_mps;
  return o;
}

Status validate(const ExecutorOptions& o) {
  const std::pair<const char*, double> positive[] = {
      {"telemetry_hz", o.telemetry_hz},
      {"phase_timeout_factor", o.phase_timeout_factor},
      {"phase_timeout_margin_s", o.phase_timeout_margin_s},
      {"process_timeout_s", o.process_timeout_s}};
  for (const auto& [name, value] : positive)
    if (!std::isfinite(value) || value <= 0 || value > kMaxTimeoutS)
      return Error{fmt::format("{} = {} must be in (0, {:g}]", name, value, kMaxTimeoutS)};
  return Ok{};
}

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

namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();

// Pumps the link until `done` holds; fails at the vehicle-time deadline or when `check` fails.
Status wait_for(VehicleLink& link, const std::function<Expected<bool>()>& done, double deadline_s,
                const std::string& what, const std::function<Status()>& check = {}) {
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

}  // namespace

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

Expected<TakeoffTimes> prepare_and_take_off(VehicleLink& link, const ExecutorOptions& options,
                                            double timeout_s, const Logger& log) {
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
      return Error{"no LOCAL_POSITION_NED from the vehicle (no EKF origin yet?)"};
    if (auto s = link.pump(20); !s) return s.error();
  }
  link.take_samples();
  TakeoffTimes out;
  out.ground_ned_m = link.last_position()->pos_ned_m;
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
      *sent + timeout_s, "the takeoff");
  if (!s) return s.error();
  out.at_altitude_s = *at;
  return out;
}

Expected<std::pair<double, double>> land(VehicleLink& link, double deadline_after_s) {
  auto sent = link.set_mode(ml::copter_mode::land);
  if (!sent) return sent.error().prefixed("landing");
  const double t = *sent;
  auto s = wait_for(
      link, [&]() -> Expected<bool> { return link.on_ground_seen_s() >= t; }, t + deadline_after_s,
      "the landing");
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

namespace {

// One mission in flight: its state and the steps of MissionExecutor::fly.
class Flight {
 public:
  Flight(VehicleLink& link, const sim::MissionSetup& setup, const ExecutorOptions& options,
         const Logger& log, policies::Policy& policy, Processing& processing,
         const FlightRequest& request)
      : link_(link),
        setup_(setup),
        options_(options),
        log_(log),
        policy_(policy),
        processing_(processing),
        request_(request) {}

  Status run();
  bool airborne() const { return airborne_; }
  sim::MissionResult& result() { return result_; }

 private:
  // The leg being flown: its target, when it was commanded, and (once seen) its arrival.
  struct Leg {
    int to = 0;
    Eigen::Vector3d target;
    std::optional<ThresholdDetector> detector;
    double deadline_s = 0;
    std::optional<double> arrived_s;
  };

  double clock_of(double vehicle_s) const { return request_.start_clock_s + (vehicle_s - v0_); }
  void record(EventKind kind, int poi, double vehicle_s, std::string_view detail = {}) {
    result_.timeline.push_back({kind, poi, clock_of(vehicle_s), detail});
  }
  Eigen::Vector3d ned_of(int poi) const;
  Status in_flight_check() const;
  Status take_off();
  Expected<double> command_leg(int to, double flight_s);
  void feed_leg();
  Status wait_leg(const std::string& what);
  Status wait_result(std::optional<ProcessingResult>& out, bool also_leg);
  Status visit(int poi);
  Status return_and_land();

  VehicleLink& link_;
  const sim::MissionSetup& setup_;
  const ExecutorOptions& options_;
  const Logger& log_;
  policies::Policy& policy_;
  Processing& processing_;
  const FlightRequest& request_;
  sim::MissionResult result_;
  bool airborne_ = false;
  double v0_ = 0;  // vehicle time of the takeoff command
  Eigen::Vector3d ground_ = Eigen::Vector3d::Zero();
  Leg leg_;
  double ready_at_ = kNever;     // sensing waits for the previous result (procT >= flightT)
  bool arrival_logged_ = false;  // the arrival at this POI is already in the timeline
};

// Waypoint i of the plan (0 = home) in the vehicle's LOCAL_NED frame; see the header.
Eigen::Vector3d Flight::ned_of(int poi) const {
  const auto& plan = setup_.plan();
  const mission::Point p = poi == 0 ? plan.home : plan.pois[static_cast<std::size_t>(poi - 1)];
  return {ground_.x() + (p.y_m - plan.home.y_m), ground_.y() + (p.x_m - plan.home.x_m),
          ground_.z() - options_.mission_alt_m};
}

Status Flight::in_flight_check() const {
  if (link_.mode() != ml::copter_mode::guided)
    return Error{ErrorCode::vehicle_refused,
                 fmt::format("the vehicle left GUIDED (now mode {} {})", link_.mode(),
                             ml::copter_mode_name(link_.mode()))};
  if (!link_.armed()) return Error{ErrorCode::vehicle_refused, "the vehicle disarmed in flight"};
  return Ok{};
}

Status Flight::take_off() {
  auto takeoff = prepare_and_take_off(
      link_, options_,
      options_.phase_timeout_factor * setup_.takeoff_s() + options_.phase_timeout_margin_s, log_);
  if (!takeoff) return takeoff.error();
  airborne_ = true;
  v0_ = takeoff->command_s;
  ground_ = takeoff->ground_ned_m;
  record(EventKind::takeoff, 0, v0_);
  record(EventKind::at_altitude, 0, takeoff->at_altitude_s);
  return Ok{};
}

Expected<double> Flight::command_leg(int to, double flight_s) {
  leg_.to = to;
  leg_.target = ned_of(to);
  leg_.arrived_s.reset();
  auto sent = link_.send_position_target(leg_.target);
  if (!sent) return sent.error();
  leg_.detector.emplace(options_.arrival_radius_m, options_.arrival_speed_mps, *sent);
  leg_.deadline_s =
      *sent + options_.phase_timeout_factor * flight_s + options_.phase_timeout_margin_s;
  return sent;
}

void Flight::feed_leg() {
  for (const auto& p : link_.take_samples())
    if (!leg_.arrived_s)
      leg_.arrived_s =
          leg_.detector->feed(p.t_s, (p.pos_ned_m - leg_.target).norm(), p.vel_ned_mps.norm());
}

Status Flight::wait_leg(const std::string& what) {
  return wait_for(
      link_,
      [&]() -> Expected<bool> {
        feed_leg();
        return leg_.arrived_s.has_value();
      },
      leg_.deadline_s, what, [&] { return in_flight_check(); });
}

Status Flight::wait_result(std::optional<ProcessingResult>& out, bool also_leg) {
  const double deadline = processing_.due_s().value_or(link_.now_s() + options_.process_timeout_s);
  bool recorded = leg_.arrived_s.has_value();
  // Flying on while processing: the arrival at the next waypoint may come first.
  const auto note_arrival = [&] {
    if (!also_leg || recorded) return false;
    feed_leg();
    if (!leg_.arrived_s) return false;
    record(EventKind::arrive, leg_.to, *leg_.arrived_s);
    recorded = true;
    return true;
  };
  for (;;) {
    auto r = processing_.poll(link_.now_s());
    if (!r) return r.error();
    if (*r) {
      out = **r;
      return Ok{};
    }
    note_arrival();
    if (link_.now_s() > deadline + 5.0) return Error{"timeout: no processing result in time"};
    if (auto s = in_flight_check(); !s) return s;
    // A replayed result is due at a known vehicle time: wait for exactly that.
    if (const auto due = processing_.due_s()) {
      if (auto s = link_.wait_until(*due, note_arrival); !s) return s;
    } else if (auto s = link_.pump(2); !s) {
      return s;
    }
  }
}

// Arrive (unless already seen), sense, decide, wait or go, and whatever the result asks for,
// exactly as sim::fly_mission does; ends with the next leg commanded.
Status Flight::visit(int poi) {
  const auto& tasks = setup_.tasks();
  const sim::LegCost& cost = setup_.leg_after(poi);
  const int next = poi < static_cast<int>(setup_.plan().poi_count()) ? poi + 1 : 0;
  if (!arrival_logged_) {
    if (auto s = wait_leg(fmt::format("the arrival at POI {}", poi)); !s) return s;
    record(EventKind::arrive, poi, *leg_.arrived_s);
  }
  const double sense_start = std::max(*leg_.arrived_s, ready_at_);
  record(EventKind::sense_start, poi, sense_start);
  const double sense_end = sense_start + tasks.sense_s;
  if (auto s = link_.wait_until(sense_end); !s) return s;
  record(EventKind::sense_end, poi, sense_end);
  const double clock_s = clock_of(sense_start);
  const policies::VisitContext visit{poi, clock_s, hour_of(clock_s), cost.gain_s, cost.penalty_s};
  const Decision decision = policy_.decide(visit);
  record(EventKind::decision, poi, sense_end, policies::to_string(decision));
  if (auto s = processing_.start(poi, visit.hour, clock_s, sense_end); !s) return s;

  std::optional<ProcessingResult> res;
  if (decision == Decision::wait) {
    if (auto s = wait_result(res, false); !s) return s;
  } else {
    auto sent = command_leg(next, cost.flight_s);
    if (!sent) return sent.error();
    record(EventKind::depart, poi, *sent);
    if (auto s = wait_result(res, true); !s) return s;
  }
  record(EventKind::result, poi, res->at_s, res->event ? "event" : "none");
  result_.visits.push_back(
      {poi, visit.hour, clock_s, decision, res->event, cost.gain_s, cost.penalty_s});
  policy_.observe(result_.visits.back());

  arrival_logged_ = false;
  ready_at_ = kNever;
  if (decision == Decision::go && !res->event) {
    // Flying on (or already hovering at the next waypoint, waiting for this result).
    arrival_logged_ = leg_.arrived_s.has_value();
    if (arrival_logged_) ready_at_ = res->at_s;
    return Ok{};
  }
  double action_from = res->at_s;
  if (decision == Decision::go) {  // a wrong go: back to the POI
    record(EventKind::abort, poi, res->at_s);
    if (auto s = command_leg(poi, cost.flight_s); !s) return s.error();
    if (auto s = wait_leg(fmt::format("the return to POI {}", poi)); !s) return s;
    action_from = *leg_.arrived_s;
    record(EventKind::back, poi, action_from);
  }
  double depart_at = action_from;
  if (res->event) {
    record(EventKind::action_start, poi, action_from);
    depart_at += tasks.action_s;
    if (auto s = link_.wait_until(depart_at); !s) return s;
    record(EventKind::action_end, poi, depart_at);
  }
  auto sent = command_leg(next, cost.flight_s);
  if (!sent) return sent.error();
  record(EventKind::depart, poi, *sent);
  return Ok{};
}

Status Flight::return_and_land() {
  if (!arrival_logged_) {
    if (auto s = wait_leg("the arrival home"); !s) return s;
    record(EventKind::arrive, 0, *leg_.arrived_s);
  }
  if (auto s = link_.wait_until(std::max(*leg_.arrived_s, ready_at_)); !s) return s;
  auto landed = land(
      link_, options_.phase_timeout_factor * setup_.land_s() + options_.phase_timeout_margin_s);
  if (!landed) return landed.error();
  airborne_ = false;
  record(EventKind::land_start, 0, landed->first);
  record(EventKind::landed, 0, landed->second);
  result_.start_clock_s = request_.start_clock_s;
  result_.end_clock_s = clock_of(landed->second);
  result_.mission_time_s = result_.end_clock_s - result_.start_clock_s;
  result_.daily_penalty_s = policies::daily_penalty_s(result_.visits);
  return Ok{};
}

Status Flight::run() {
  policies::MissionContext context{&setup_.plan(), request_.day, request_.stream,
                                   request_.start_clock_s, setup_.tasks().proc_s};
  policy_.begin_mission(context);
  if (auto s = take_off(); !s) return s;
  if (auto s = command_leg(1, setup_.first_leg_s()); !s) return s.error();
  for (int poi = 1; poi <= static_cast<int>(setup_.plan().poi_count()); ++poi)
    if (auto s = visit(poi); !s) return s;
  return return_and_land();
}

}  // namespace

MissionExecutor::MissionExecutor(VehicleLink& link, const sim::MissionSetup& setup,
                                 ExecutorOptions options, Logger log)
    : link_(link), setup_(setup), options_(options), log_(std::move(log)) {}

Expected<sim::MissionResult> MissionExecutor::fly(policies::Policy& policy, Processing& processing,
                                                  const FlightRequest& request) {
  if (auto valid = validate(options_); !valid) return valid.error();
  Flight flight(link_, setup_, options_, log_, policy, processing, request);
  if (auto s = flight.run(); !s) {
    log_(fmt::format("mission aborted: {}", s.error().message));
    processing.cancel();
    // A lost link may still carry commands one way; the autopilot's failsafe does the rest.
    safe_action(link_, flight.airborne() || !link_.on_ground(), log_);
    return s.error();
  }
  return std::move(flight.result());
}

}  // namespace staygo::executor
