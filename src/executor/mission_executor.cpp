#include "executor/mission_executor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/text.hpp"
#include "mission/plan.hpp"
#include "sim/mission_flow.hpp"

namespace staygo::executor {

namespace ml = staygo::mavlink;

namespace {
// ArduPilot's flat-earth conversion (AP_Common/Location.cpp LOCATION_SCALING_FACTOR): metres per
// 1e-7 degree of latitude.
constexpr double kMetresPerE7 = 0.011131884502145034;
constexpr double kPi = 3.14159265358979323846;
double lon_scale(int32_t lat_degE7) {
  return std::max(std::cos(lat_degE7 * 1e-7 * kPi / 180), 0.01);
}
}  // namespace

std::string_view to_string(FlightMode mode) {
  return mode == FlightMode::guided ? "guided" : "auto";
}

Expected<FlightMode> parse_flight_mode(std::string_view text) {
  if (text == "guided") return FlightMode::guided;
  if (text == "auto") return FlightMode::auto_mission;
  return Error{ErrorCode::invalid_input,
               fmt::format("--mode {}: expected guided or auto", quote_value(text))};
}

std::vector<ml::MissionItemInt> mission_items(const mission::Plan& plan, const GlobalSample& ground,
                                              const ExecutorOptions& options) {
  const auto at = [&](const mission::Point& p, float hold_s) {
    ml::MissionItemInt it;
    it.command = ml::cmd::nav_waypoint;
    it.frame = ml::frame::global_relative_alt_int;
    it.autocontinue = 1;
    it.param1 = hold_s;
    const double north = p.y_m - plan.home.y_m, east = p.x_m - plan.home.x_m;
    it.x = static_cast<int32_t>(std::lround(ground.lat_degE7 + north / kMetresPerE7));
    it.y = static_cast<int32_t>(
        std::lround(ground.lon_degE7 + east / (kMetresPerE7 * lon_scale(ground.lat_degE7))));
    it.z = static_cast<float>(options.mission_alt_m);
    return it;
  };
  std::vector<ml::MissionItemInt> items;
  items.reserve(plan.pois.size() + 2);
  ml::MissionItemInt home = at(plan.home, 0);
  home.frame = ml::frame::global_int;  // item 0: home (ArduPilot keeps its own)
  home.z = static_cast<float>(ground.alt_msl_m);
  items.push_back(home);
  for (const auto& poi : plan.pois)
    items.push_back(at(poi, static_cast<float>(options.auto_hold_s)));
  items.push_back(at(plan.home, 0));
  return items;
}

Expected<GlobalSample> wait_global_position(VehicleLink& link) {
  const double until = link.local_now_s() + 10.0;
  while (!link.last_global()) {
    if (link.local_now_s() > until)
      return Error{ErrorCode::no_position,
                   "no GLOBAL_POSITION_INT from the vehicle: an AUTO mission needs its "
                   "position on the Earth"};
    if (auto s = link.pump(20); !s) return s.error();
  }
  return *link.last_global();
}

Expected<mission::Plan> plan_from_mission(const std::vector<ml::MissionItemInt>& items) {
  if (items.size() < 2)
    return Error{ErrorCode::invalid_input, "the vehicle holds no mission (no item after home)"};
  const ml::MissionItemInt& home = items[0];
  mission::Plan plan;
  plan.name = fmt::format("vehicle mission ({} items)", items.size());
  plan.home = {0, 0};
  const auto local = [&](const ml::MissionItemInt& it) {
    return mission::Point{(it.y - home.y) * kMetresPerE7 * lon_scale(home.x),
                          (it.x - home.x) * kMetresPerE7};
  };
  for (std::size_t i = 1; i < items.size(); ++i) {
    const auto& it = items[i];
    const bool global = it.frame == ml::frame::global_int ||
                        it.frame == ml::frame::global_relative_alt_int ||
                        it.frame == ml::frame::global || it.frame == ml::frame::global_relative_alt;
    if (it.command != ml::cmd::nav_waypoint || !global)
      return Error{ErrorCode::invalid_input,
                   fmt::format("the vehicle's mission item {} is MAV_CMD {} in frame {}: staygo "
                               "flies missions of NAV_WAYPOINTs (16) in a global frame",
                               i, it.command, it.frame)};
    const mission::Point p = local(it);
    if (i + 1 == items.size() && std::hypot(p.x_m, p.y_m) < 1.0) break;  // the return home
    plan.pois.push_back(p);
  }
  if (plan.pois.empty())
    return Error{ErrorCode::invalid_input, "the vehicle's mission has no POI (only home)"};
  return plan;
}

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
      return Error{ErrorCode::invalid_input,
                   fmt::format("{} = {} must be in (0, {:g}]", name, value, kMaxTimeoutS)};
  // NAV_WAYPOINT's hold is a whole number of seconds up to 65535 on ArduPilot (AP_Mission).
  if (!std::isfinite(o.auto_hold_s) || o.auto_hold_s < 1 || o.auto_hold_s > 65535)
    return Error{ErrorCode::invalid_input,
                 fmt::format("auto_hold_s = {} must be in [1, 65535]", o.auto_hold_s)};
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

// The vehicle must still be in `mode` (the one staygo set) and armed; another mode is the
// pilot's or another GCS's choice (pilot_override), which staygo must not fight.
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

namespace {

// The vehicle of sim::MissionFlow (mission_flow.hpp says what each step is): every step flown
// over the link and timed on the vehicle clock. The flow's times are mission clock seconds:
// the clock at takeoff plus vehicle time since the accepted NAV_TAKEOFF. The first failure is
// kept (status()); every later step then does nothing and the flow stops.
class LinkedVehicle {
 public:
  LinkedVehicle(VehicleLink& link, const sim::MissionSetup& setup, const ExecutorOptions& options,
                const Logger& log, Processing& processing, double start_clock_s)
      : link_(link),
        setup_(setup),
        options_(options),
        log_(log),
        processing_(processing),
        start_clock_s_(start_clock_s) {}

  bool ok() const { return status_.has_value(); }
  // The mission clock now (the start clock before the takeoff command was accepted).
  double clock_now() const { return took_off_ ? clock_of(link_.now_s()) : start_clock_s_; }
  const Status& status() const { return status_; }
  bool airborne() const { return airborne_; }

  double take_off(double command_clock_s);
  double fly_to(int to, double depart_s, double model_s);
  double fly_back(int poi, double depart_s, double model_s);
  double arrival();
  void hold_until(double t_s) {
    if (ok()) keep(watched_wait(vehicle_of(t_s)));
  }
  void start_processing(int poi, int hour, double clock_s, double start_s) {
    if (ok()) keep(processing_.start(poi, hour, clock_s, vehicle_of(start_s)));
  }
  sim::ResultSeen await_result(const sim::LegCost* flying);
  std::pair<double, double> land(double not_before_s);

 private:
  // The leg being flown: its target, when it was commanded, and (once seen) its arrival.
  struct Leg {
    std::string what;  // "the arrival at POI 2", for a timeout
    Eigen::Vector3d target;
    std::optional<ThresholdDetector> detector;
    double deadline_s = 0;
    std::optional<double> arrived_s;
  };

  double clock_of(double vehicle_s) const { return start_clock_s_ + (vehicle_s - v0_); }
  double vehicle_of(double clock_s) const { return v0_ + (clock_s - start_clock_s_); }
  void keep(const Status& s) {
    if (!s && ok()) status_ = s;
  }
  Eigen::Vector3d ned_of(int poi) const;
  bool auto_mode() const { return options_.mode == FlightMode::auto_mission; }
  Status in_flight_check();
  Status mission_check();
  Expected<double> send_leg(int to);
  Status watched_wait(double vehicle_s, const std::function<bool()>& stop = {});
  double command_leg(int to, double model_s, std::string what);
  void feed_leg();

  VehicleLink& link_;
  const sim::MissionSetup& setup_;
  const ExecutorOptions& options_;
  const Logger& log_;
  Processing& processing_;
  double start_clock_s_;
  Status status_ = Ok{};
  bool airborne_ = false;
  bool took_off_ = false;
  double v0_ = 0;  // vehicle time of the takeoff command
  Eigen::Vector3d ground_ = Eigen::Vector3d::Zero();
  Leg leg_;
  // AUTO: the vehicle is in AUTO (from the first leg on); the item staygo made current, since.
  bool in_auto_ = false;
  std::optional<uint16_t> expected_seq_;
  double expected_since_s_ = 0;
};

// Waypoint i of the plan (0 = home) in the vehicle's LOCAL_NED frame; see the header.
Eigen::Vector3d LinkedVehicle::ned_of(int poi) const {
  const auto& plan = setup_.plan();
  const mission::Point p = poi == 0 ? plan.home : plan.pois[static_cast<std::size_t>(poi - 1)];
  return {ground_.x() + (p.y_m - plan.home.y_m), ground_.y() + (p.x_m - plan.home.x_m),
          ground_.z() - options_.mission_alt_m};
}

// In flight staygo only ever sets GUIDED, or AUTO from the first leg of an AUTO mission on
// (BRAKE, RTL and LAND come after it stops).
Status LinkedVehicle::in_flight_check() {
  if (!in_auto_) return still_in(link_, ml::copter_mode::guided);
  if (auto s = still_in(link_, ml::copter_mode::auto_mission); !s) return s;
  return mission_check();
}

// AUTO: the vehicle flies the item staygo made current. MISSION_ITEM_REACHED for a POI means its
// hold ran out (ArduCopter sends it when an item completes); a MISSION_CURRENT other than
// staygo's, seen 2 s after staygo set its own, was set by someone else.
Status LinkedVehicle::mission_check() {
  const auto poi_count = static_cast<uint16_t>(setup_.plan().poi_count());
  for (const uint16_t seq : link_.take_items_reached())
    if (expected_seq_ && seq == *expected_seq_ && seq >= 1 && seq <= poi_count)
      return Error{ErrorCode::vehicle_refused,
                   fmt::format("the vehicle ended its hold at POI {} on its own "
                               "(MISSION_ITEM_REACHED {}) at vehicle time {:.1f} s",
                               seq, seq, link_.now_s())};
  const auto current = link_.mission_current();
  if (current && expected_seq_ && *current != *expected_seq_ &&
      link_.now_s() - expected_since_s_ > 2.0)
    return Error{ErrorCode::pilot_override,
                 fmt::format("the vehicle's current mission item became {} (staygo set {}; "
                             "changed by the pilot or another GCS) at vehicle time {:.1f} s",
                             *current, *expected_seq_, link_.now_s())};
  return Ok{};
}

// A leg's command: GUIDED a position target; AUTO the leg's item made current
// (DO_SET_MISSION_CURRENT), the first one with the switch to AUTO. The vehicle time it was sent.
Expected<double> LinkedVehicle::send_leg(int to) {
  if (!auto_mode()) return link_.send_position_target(leg_.target);
  const auto seq =
      static_cast<uint16_t>(to == 0 ? setup_.plan().poi_count() + 1 : static_cast<std::size_t>(to));
  Expected<double> sent = Error{ErrorCode::internal, "not sent"};
  if (!in_auto_) {
    if (auto set = set_mission_current(link_, seq); !set) return set.error();
    sent = link_.set_mode(ml::copter_mode::auto_mission);
    if (sent) in_auto_ = true;
  } else {
    sent = set_mission_current(link_, seq);
  }
  if (sent) {
    expected_seq_ = seq;
    expected_since_s_ = *sent;
  }
  return sent;
}

// Waits until vehicle time `vehicle_s` (or `stop`) watching the vehicle on every message it
// sends: a mode change or a disarm ends the wait when it is seen (a lost link already ends
// every pump), never only when the wait is over, however long the sensing, processing or
// action takes.
Status LinkedVehicle::watched_wait(double vehicle_s, const std::function<bool()>& stop) {
  Status seen = Ok{};
  auto waited = link_.wait_until(vehicle_s, [&] {
    if (airborne_) seen = in_flight_check();
    return !seen || (stop && stop());
  });
  if (!waited) return waited;
  return seen;
}

double LinkedVehicle::take_off(double command_clock_s) {
  std::function<Status(const TakeoffTimes&)> upload;
  if (auto_mode()) {
    // The mission goes up on the ground, before arming: a refused upload flies nothing.
    upload = [this](const TakeoffTimes&) -> Status {
      auto ground = wait_global_position(link_);
      if (!ground) return ground.error();
      const auto items = mission_items(setup_.plan(), *ground, options_);
      log_(
          fmt::format("uploading the AUTO mission: {} items (home, {} POIs held {:g} s each, "
                      "home)",
                      items.size(), setup_.plan().poi_count(), options_.auto_hold_s));
      return upload_mission(link_, items, options_.transfer);
    };
  }
  auto takeoff = prepare_and_take_off(
      link_, options_,
      options_.phase_timeout_factor * setup_.takeoff_s() + options_.phase_timeout_margin_s, log_,
      upload);
  if (!takeoff) {
    keep(takeoff.error());
    return command_clock_s;
  }
  airborne_ = true;
  took_off_ = true;
  v0_ = takeoff->command_s;
  ground_ = takeoff->ground_ned_m;
  return clock_of(takeoff->at_altitude_s);
}

double LinkedVehicle::command_leg(int to, double model_s, std::string what) {
  if (!ok()) return 0;
  leg_.what = std::move(what);
  leg_.target = ned_of(to);
  leg_.arrived_s.reset();
  auto sent = send_leg(to);
  if (!sent) {
    keep(sent.error());
    return 0;
  }
  leg_.detector.emplace(options_.arrival_radius_m, options_.arrival_speed_mps, *sent);
  leg_.deadline_s =
      *sent + options_.phase_timeout_factor * model_s + options_.phase_timeout_margin_s;
  return clock_of(*sent);
}

// Sent now (the vehicle clock is at depart_s: the flow held until then).
double LinkedVehicle::fly_to(int to, double, double model_s) {
  return command_leg(
      to, model_s,
      to == 0 ? std::string("the arrival home") : fmt::format("the arrival at POI {}", to));
}

double LinkedVehicle::fly_back(int poi, double, double model_s) {
  return command_leg(poi, model_s, fmt::format("the return to POI {}", poi));
}

void LinkedVehicle::feed_leg() {
  for (const auto& p : link_.take_samples())
    if (!leg_.arrived_s)
      leg_.arrived_s =
          leg_.detector->feed(p.t_s, (p.pos_ned_m - leg_.target).norm(), p.vel_ned_mps.norm());
}

double LinkedVehicle::arrival() {
  if (!ok()) return 0;
  if (!leg_.arrived_s) {
    keep(wait_for(
        link_,
        [&]() -> Expected<bool> {
          feed_leg();
          return leg_.arrived_s.has_value();
        },
        leg_.deadline_s, leg_.what, [&] { return in_flight_check(); }));
    if (!ok()) return 0;
  }
  return clock_of(*leg_.arrived_s);
}

sim::ResultSeen LinkedVehicle::await_result(const sim::LegCost* flying) {
  if (!ok()) return {};
  const double deadline = processing_.due_s().value_or(link_.now_s() + options_.process_timeout_s);
  // Flying on while processing: the arrival at the next waypoint may come first.
  const auto arrived = [&] {
    if (!flying || leg_.arrived_s) return false;
    feed_leg();
    return leg_.arrived_s.has_value();
  };
  for (;;) {
    auto r = processing_.poll(link_.now_s());
    if (!r) {
      keep(r.error());
      return {};
    }
    if (*r) return {(*r)->event, clock_of((*r)->at_s), flying && leg_.arrived_s.has_value()};
    arrived();
    if (link_.now_s() > deadline + 5.0) {
      keep(Error{ErrorCode::process_timeout, "timeout: no processing result in time"});
      return {};
    }
    if (auto s = in_flight_check(); !s) {
      keep(s);
      return {};
    }
    // A replayed result is due at a known vehicle time: wait for exactly that.
    Status waited = Ok{};
    if (const auto due = processing_.due_s()) {
      waited = watched_wait(*due, arrived);
    } else {
      waited = link_.pump(2);
    }
    if (!waited) {
      keep(waited);
      return {};
    }
  }
}

std::pair<double, double> LinkedVehicle::land(double not_before_s) {
  hold_until(not_before_s);
  if (!ok()) return {};
  auto landed = executor::land(
      link_, options_.phase_timeout_factor * setup_.land_s() + options_.phase_timeout_margin_s);
  if (!landed) {
    keep(landed.error());
    return {};
  }
  airborne_ = false;
  return {clock_of(landed->first), clock_of(landed->second)};
}

}  // namespace

MissionExecutor::MissionExecutor(VehicleLink& link, const sim::MissionSetup& setup,
                                 ExecutorOptions options, Logger log)
    : link_(link), setup_(setup), options_(options), log_(std::move(log)) {}

Expected<sim::MissionResult> MissionExecutor::fly(policies::Policy& policy, Processing& processing,
                                                  const FlightRequest& request) {
  stopped_clock_s_ = request.start_clock_s;
  if (auto valid = validate(options_); !valid) return valid.error();
  const sim::MissionRequest mission{request.start_clock_s, request.day, request.stream, true};
  policy.begin_mission(sim::mission_context(setup_, mission));
  LinkedVehicle vehicle(link_, setup_, options_, log_, processing, request.start_clock_s);
  sim::MissionResult result;
  // The simulator's own state machine (sim::fly_mission flies the same loop).
  sim::MissionFlow<LinkedVehicle&> flow(setup_, vehicle, mission, result);
  const auto observe = [&](const policies::VisitOutcome& visit) { policy.observe(visit); };
  while (!flow.done()) flow.apply(policy.decide(flow.visit()), observe);
  stopped_clock_s_ = vehicle.clock_now();
  if (const Status& s = vehicle.status(); !s) {
    processing.cancel();
    if (s.error().code == ErrorCode::pilot_override) {
      // The pilot's choice stands: no BRAKE, no RTL over it; the mission is abandoned.
      log_(fmt::format("mission abandoned: {}; staygo stopped commanding the vehicle",
                       s.error().message));
      return s.error();
    }
    log_(fmt::format("mission aborted: {}", s.error().message));
    // A lost link may still carry commands one way; the autopilot's failsafe does the rest.
    safe_action(link_, vehicle.airborne() || !link_.on_ground(), log_);
    return s.error();
  }
  return result;
}

}  // namespace staygo::executor
