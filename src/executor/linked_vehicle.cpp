#include "executor/linked_vehicle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "executor/mission_items.hpp"
#include "executor/mission_transfer.hpp"

namespace staygo::executor {

namespace ml = staygo::mavlink;

// Waypoint i of the plan (0 = home) in the vehicle's LOCAL_NED frame; see the header.
Eigen::Vector3d LinkedVehicle::ned_of(int poi) const {
  const auto& plan = setup_.plan();
  mission::Point p = poi == 0 ? plan.home : plan.pois[static_cast<std::size_t>(poi - 1)];
  if (poi == 0 && vehicle_mission_) p = vehicle_mission_->home_point;  // its return home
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
  const auto is_poi = [&](uint16_t seq) {
    if (!vehicle_mission_) return seq >= 1 && seq <= poi_count;
    const auto& pois = vehicle_mission_->poi_seq;
    return std::find(pois.begin(), pois.end(), seq) != pois.end();
  };
  for (const uint16_t seq : link_.take_items_reached())
    if (expected_seq_ && seq == *expected_seq_ && is_poi(seq))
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
// The operator's mission: a go (or the way home) makes the item after the POI current, so its
// DO items run as planned before the vehicle flies on; a return (`back`) makes the POI current.
Expected<double> LinkedVehicle::send_leg(int to, bool back) {
  if (!auto_mode()) return link_.send_position_target(leg_.target);
  auto seq =
      static_cast<uint16_t>(to == 0 ? setup_.plan().poi_count() + 1 : static_cast<std::size_t>(to));
  uint16_t flown = seq;  // the NAV item the vehicle flies then (its MISSION_CURRENT)
  if (vehicle_mission_) {
    const auto& m = *vehicle_mission_;
    seq = back ? m.poi_seq[static_cast<std::size_t>(to - 1)]
               : (to == 0 ? m.home_seq : m.leg_start_seq(to - 1));
    flown = m.nav_at_or_after(seq);
  }
  Expected<double> sent = Error{ErrorCode::internal, "not sent"};
  if (!in_auto_) {
    if (auto set = set_mission_current(link_, seq); !set) return set.error();
    sent = link_.set_mode(ml::copter_mode::auto_mission);
    if (sent) in_auto_ = true;
  } else {
    sent = set_mission_current(link_, seq);
  }
  if (sent) {
    expected_seq_ = flown;
    expected_since_s_ = *sent;
  }
  return sent;
}

// The operator's mission holds a POI only param1 s: while staygo keeps the vehicle there it
// makes the POI's item current again (ArduCopter restarts the item; it is there already, so the
// hold starts again), 1 s after the arrival and then every hold/2.
void LinkedVehicle::renew_hold() {
  if (!ok() || !hold_seq_ || link_.now_s() < renew_at_s_) return;
  auto sent = set_mission_current(link_, *hold_seq_);
  if (!sent) return keep(sent.error());
  expected_since_s_ = *sent;
  renew_at_s_ = *sent + std::max(1.0, 0.5 * vehicle_mission_->items[*hold_seq_].param1);
}

double LinkedVehicle::renewal_bound(double vehicle_s) const {
  return hold_seq_ ? std::min(vehicle_s, renew_at_s_) : vehicle_s;
}

void LinkedVehicle::hold_until(double t_s) {
  const double until = vehicle_of(t_s);
  while (ok()) {
    renew_hold();
    if (!ok()) return;
    const double next = renewal_bound(until);
    keep(watched_wait(next));
    if (next >= until) return;
  }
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
  if (auto_mode() && vehicle_mission_) {
    log_(vehicle_mission_->describe());
  } else if (auto_mode()) {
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

double LinkedVehicle::command_leg(int to, bool back, double model_s, std::string what) {
  if (!ok()) return 0;
  leg_.what = std::move(what);
  leg_.to = to;
  leg_.target = ned_of(to);
  leg_.arrived_s.reset();
  hold_seq_.reset();
  auto sent = send_leg(to, back);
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
      to, false, model_s,
      to == 0 ? std::string("the arrival home") : fmt::format("the arrival at POI {}", to));
}

double LinkedVehicle::fly_back(int poi, double, double model_s) {
  if (ok()) report_.returning(poi);
  return command_leg(poi, true, model_s, fmt::format("the return to POI {}", poi));
}

void LinkedVehicle::feed_leg() {
  for (const auto& p : link_.take_samples())
    if (!leg_.arrived_s) {
      leg_.arrived_s =
          leg_.detector->feed(p.t_s, (p.pos_ned_m - leg_.target).norm(), p.vel_ned_mps.norm());
      if (leg_.arrived_s && vehicle_mission_ && leg_.to > 0) {  // holding at a POI from now
        hold_seq_ = vehicle_mission_->poi_seq[static_cast<std::size_t>(leg_.to - 1)];
        renew_at_s_ = *leg_.arrived_s + 1.0;
      }
    }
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
    renew_hold();
    if (!ok()) return {};
    // A replayed result is due at a known vehicle time: wait for exactly that.
    Status waited = Ok{};
    if (const auto due = processing_.due_s()) {
      waited = watched_wait(renewal_bound(*due), arrived);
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

}  // namespace staygo::executor
