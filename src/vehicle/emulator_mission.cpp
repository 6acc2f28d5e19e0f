// The emulated vehicle's mission protocol server (upload, download, clear, set current) and its
// AUTO mode (the current item flown by flight::AutoNavigator).
#include "vehicle/emulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mavlink/geo.hpp"
#include "vehicle/frames.hpp"

namespace staygo::vehicle {

using namespace staygo::mavlink;  // NOLINT(google-build-using-namespace): the emulator speaks it
namespace geo = staygo::mavlink::geo;

// ArduPilot's flat-earth conversion of an item's position to the local frame of home (ENU).
Eigen::Vector3d Vehicle::item_enu(const MissionItemInt& item) const {
  const double north = geo::north_m(item.x, config_.home_lat_deg * 1e7);
  const double east =
      geo::east_m(item.y, config_.home_lon_deg * 1e7, geo::longitude_scale(config_.home_lat_deg));
  double up = item.z;
  if (item.frame == frame::global_int || item.frame == frame::global) up -= config_.home_alt_msl_m;
  return {east, north, up};
}

MissionCurrent Vehicle::mission_current_message() const {
  MissionCurrent c;
  c.seq = current_seq_;
  c.total = mission_.empty() ? UINT16_MAX : static_cast<uint16_t>(mission_.size() - 1);
  MissionState st = MissionState::not_started;
  if (mission_.size() < 2)
    st = MissionState::no_mission;
  else if (mission_done_)
    st = MissionState::complete;
  else if (mode_ == copter_mode::auto_mission)
    st = MissionState::active;
  c.mission_state = static_cast<uint8_t>(st);
  c.mission_mode = mode_ == copter_mode::auto_mission ? 1 : 0;
  return c;
}

// The mission advances to the first NAV item at or after `from_seq` (AP_Mission's
// advance_current_nav_cmd): the DO / CONDITION items before it are queued to run beside it and
// the first of them run now (before its leg is planned: a DO_CHANGE_SPEED there sets the leg's
// speed); the NAV item becomes current and starts. flight::AutoNavigator starts a waypoint from a
// hover after the start delay, from a moving vehicle at once (replanned from the stopping point);
// LAND / RTL items switch mode. No NAV item left: the mission is complete, held where it is.
void Vehicle::start_nav(std::size_t from_seq, std::vector<Message>& out) {
  hold_ends_at_s_.reset();
  delay_ends_at_s_.reset();
  do_queue_.clear();
  do_blocked_until_s_.reset();
  std::size_t seq = std::max<std::size_t>(from_seq, 1);
  for (; seq < mission_.size() && !cmd::is_nav(mission_[seq].command); ++seq)
    do_queue_.push_back(static_cast<uint16_t>(seq));
  run_do_items();
  if (seq >= mission_.size()) {
    mission_done_ = true;
    if (!mission_.empty()) current_seq_ = static_cast<uint16_t>(mission_.size() - 1);
    out.emplace_back(mission_current_message());
    return;
  }
  current_seq_ = static_cast<uint16_t>(seq);
  out.emplace_back(mission_current_message());
  const MissionItemInt& item = mission_[current_seq_];
  if (item.command == cmd::nav_land) {
    set_mode(copter_mode::land, out);
    return;
  }
  if (item.command == cmd::nav_return_to_launch) {
    set_mode(copter_mode::rtl, out);
    return;
  }
  Eigen::Vector3d dest = item_enu(item);
  if (item.command == cmd::nav_delay) {
    // ModeAuto::do_nav_delay: the vehicle stays where it is for the delay (relative seconds).
    delay_ends_at_s_ = sim_time_s_ + std::max(0.0f, item.param1);
    text(Severity::info, fmt::format("Delaying {:.0f} sec", std::max(0.0f, item.param1)), out);
    dest = auto_->vehicle().pos_m;
  }
  if (item.command == cmd::nav_takeoff) dest = auto_->vehicle().pos_m;  // already in the air
  auto_->set_current_item(dest);
}

// AP_Mission::update: the queued DO items run in order; a CONDITION_DELAY holds back the ones
// after it until param1 s have passed.
void Vehicle::run_do_items() {
  while (!do_queue_.empty()) {
    if (do_blocked_until_s_) {
      if (sim_time_s_ + 1e-9 < *do_blocked_until_s_) return;
      do_blocked_until_s_.reset();
    }
    const uint16_t seq = do_queue_.front();
    do_queue_.erase(do_queue_.begin());
    const MissionItemInt& item = mission_[seq];
    items_done_.push_back({seq, item.command, sim_time_s_});
    if (item.command == cmd::condition_delay) {
      do_blocked_until_s_ = sim_time_s_ + std::max(0.0f, item.param1);
    } else if (item.command == cmd::do_change_speed) {
      // ModeAuto::do_change_speed: param1 the speed type (0 air, 1 ground: horizontal; 2 climb,
      // 3 descent), param2 the speed in m/s, ignored unless positive.
      const bool horizontal = item.param1 < 1.5f;
      if (item.param2 > 0 && horizontal && auto_) auto_->set_speed_xy(item.param2);
    }
    // Camera, gimbal and ROI items: recorded above; they take no flight time.
  }
}

MavResult Vehicle::set_mission_current(uint32_t seq, std::vector<Message>& out) {
  if (seq == 0 || seq >= mission_.size()) {
    text(Severity::warning, fmt::format("Mission: no item {}", seq), out);
    return MavResult::failed;
  }
  mission_done_ = false;
  if (mode_ == copter_mode::auto_mission && auto_) {
    if (seq == current_seq_ && hold_ends_at_s_ && mission_[seq].command == cmd::nav_waypoint) {
      // The waypoint it holds at restarts: it is there already, so its hold starts again.
      hold_ends_at_s_ = sim_time_s_ + std::max(0.0f, mission_[seq].param1);
      do_queue_.clear();
      out.emplace_back(mission_current_message());
      return MavResult::accepted;
    }
    start_nav(seq, out);
  } else {
    current_seq_ = static_cast<uint16_t>(seq);  // started (with the items after it) in AUTO
    out.emplace_back(mission_current_message());
  }
  return MavResult::accepted;
}

void Vehicle::step_auto(std::vector<Message>& out) {
  auto_->step(flight::kLoopDt_s);
  run_do_items();
  if (mission_done_) return;
  const MissionItemInt& item = mission_[current_seq_];
  if (item.command == cmd::nav_delay) {
    if (delay_ends_at_s_ && sim_time_s_ + 1e-9 < *delay_ends_at_s_) return;
  } else {
    if (!auto_->reached_destination()) return;
    if (!hold_ends_at_s_) hold_ends_at_s_ = sim_time_s_ + std::max(0.0f, item.param1);
    if (sim_time_s_ + 1e-9 < *hold_ends_at_s_) return;
  }
  MissionItemReached reached;
  reached.seq = current_seq_;
  out.emplace_back(reached);
  start_nav(current_seq_ + 1u, out);  // the DO items still waiting are dropped
}

void Vehicle::request_item(std::vector<Message>& out) {
  MissionRequestInt r;
  r.target_system = upload_->gcs_sysid;
  r.target_component = upload_->gcs_compid;
  r.seq = static_cast<uint16_t>(upload_->items.size());
  upload_->requested_at_s = sim_time_s_;
  out.emplace_back(r);
}

void Vehicle::handle_mission(const Message& msg, uint8_t from, uint8_t from_compid,
                             std::vector<Message>& out) {
  auto ack = [&](MissionResult r) {
    MissionAck a;
    a.target_system = from;
    a.target_component = from_compid;
    a.type = static_cast<uint8_t>(r);
    out.emplace_back(a);
  };
  if (const auto* c = std::get_if<MissionCount>(&msg)) {
    if (c->mission_type != kMissionTypeMission) return ack(MissionResult::unsupported);
    if (c->count > config_.max_mission_items) {
      upload_.reset();
      return ack(MissionResult::no_space);
    }
    if (c->count == 0) {  // an empty upload clears the mission
      if (mode_ == copter_mode::auto_mission) return ack(MissionResult::denied);
      mission_.clear();
      current_seq_ = 0;
      return ack(MissionResult::accepted);
    }
    upload_ = Upload{from, from_compid, c->count, {}, sim_time_s_, 0};
    return request_item(out);
  }
  if (const auto* item = std::get_if<MissionItemInt>(&msg)) {
    if (!upload_ || item->mission_type != kMissionTypeMission) return;
    if (item->seq != upload_->items.size()) return request_item(out);  // out of order: ask again
    const bool nav = item->command == cmd::nav_waypoint || item->command == cmd::nav_takeoff;
    const bool supported =
        nav || item->command == cmd::nav_land || item->command == cmd::nav_return_to_launch ||
        item->command == cmd::nav_delay || item->command == cmd::condition_delay ||
        item->command == cmd::do_change_speed || cmd::is_payload(item->command);
    const bool global = item->frame == frame::global_int ||
                        item->frame == frame::global_relative_alt_int ||
                        item->frame == frame::global || item->frame == frame::global_relative_alt;
    if (!supported || (nav && !global)) {
      upload_.reset();  // the stored mission stays as it was
      return ack(supported ? MissionResult::unsupported_frame : MissionResult::unsupported);
    }
    upload_->items.push_back(*item);
    upload_->rerequests = 0;
    if (upload_->items.size() < upload_->count) return request_item(out);
    if (mode_ == copter_mode::auto_mission) {
      upload_.reset();
      return ack(MissionResult::denied);  // not replaced under a flying mission here
    }
    mission_ = std::move(upload_->items);
    upload_.reset();
    current_seq_ = mission_.size() > 1 ? 1 : 0;
    mission_done_ = false;
    ack(MissionResult::accepted);
    out.emplace_back(mission_current_message());
    return;
  }
  const auto send_item = [&](uint16_t seq, uint8_t mission_type) {
    if (mission_type != kMissionTypeMission) return ack(MissionResult::unsupported);
    if (seq >= mission_.size()) return ack(MissionResult::invalid_sequence);
    MissionItemInt it = mission_[seq];
    if (seq == 0) {  // ArduPilot answers home as item 0
      it = MissionItemInt{};
      it.command = cmd::nav_waypoint;
      it.frame = frame::global_int;
      it.x = static_cast<int32_t>(std::lround(config_.home_lat_deg * 1e7));
      it.y = static_cast<int32_t>(std::lround(config_.home_lon_deg * 1e7));
      it.z = static_cast<float>(config_.home_alt_msl_m);
    }
    it.target_system = from;
    it.target_component = from_compid;
    it.seq = seq;
    it.current = seq == current_seq_ ? 1 : 0;
    it.mission_type = kMissionTypeMission;
    out.emplace_back(it);
  };
  if (const auto* r = std::get_if<MissionRequestInt>(&msg))
    return send_item(r->seq, r->mission_type);
  if (const auto* r = std::get_if<MissionRequest>(&msg)) return send_item(r->seq, r->mission_type);
  if (const auto* l = std::get_if<MissionRequestList>(&msg)) {
    if (l->mission_type != kMissionTypeMission) return ack(MissionResult::unsupported);
    MissionCount c;
    c.target_system = from;
    c.target_component = from_compid;
    c.count = static_cast<uint16_t>(mission_.size());
    out.emplace_back(c);
    return;
  }
  if (std::get_if<MissionClearAll>(&msg)) {
    if (mode_ == copter_mode::auto_mission) return ack(MissionResult::denied);
    mission_.clear();
    current_seq_ = 0;
    return ack(MissionResult::accepted);
  }
  if (const auto* sc = std::get_if<MissionSetCurrent>(&msg)) {
    set_mission_current(sc->seq, out);  // answered by MISSION_CURRENT or a STATUSTEXT
  }
}

}  // namespace staygo::vehicle
