#include "vehicle/emulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "flight/vehicle_params.hpp"

namespace staygo::mavlink {

namespace {

// ArduPilot's flat-earth conversion (AP_Common/Location.cpp): metres per 1e-7 degree.
constexpr double kLocationScaling = 0.011131884502145034;
constexpr float kForceArmDisarm = 21196.0f;
constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& ned) { return {ned.y(), ned.x(), -ned.z()}; }
Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& enu) { return {enu.y(), enu.x(), -enu.z()}; }

bool known_mode(uint32_t m) { return !copter_mode_name(m).empty(); }

}  // namespace

Vehicle::Vehicle(const VehicleConfig& config, const Clock& clock)
    : config_(config), clock_(clock), motion_(config.params, Eigen::Vector3d::Zero()) {
  sim_time_s_ = clock_.now_s();
  next_due_s_[Heartbeat::kId] = sim_time_s_;
  interval_s_[Heartbeat::kId] = 1.0;
}

uint32_t Vehicle::time_boot_ms() const {
  return static_cast<uint32_t>(std::floor(sim_time_s_ * 1000.0));
}

const flight::KinematicState& Vehicle::state() const {
  return auto_ ? auto_->vehicle() : motion_.vehicle();
}

Eigen::Vector3d Vehicle::destination_enu() const {
  if (!auto_) return motion_.destination_m();
  return auto_->destination_m();
}

Eigen::Vector3d Vehicle::position_ned_m() const {
  Eigen::Vector3d enu = state().pos_m;
  if (land_) enu.z() = land_->alt_m();
  return enu_to_ned(enu);
}
Eigen::Vector3d Vehicle::velocity_ned_mps() const {
  Eigen::Vector3d enu = state().vel_mps;
  if (land_) enu.z() = land_->climb_rate_mps();
  return enu_to_ned(enu);
}

void Vehicle::text(Severity s, const std::string& msg, std::vector<Message>& out) {
  StatusText t;
  t.severity = static_cast<uint8_t>(s);
  t.set_text(msg);
  out.emplace_back(t);
}

Heartbeat Vehicle::heartbeat() const {
  Heartbeat hb;
  hb.type = static_cast<uint8_t>(MavType::quadrotor);
  hb.autopilot = static_cast<uint8_t>(MavAutopilot::ardupilotmega);
  uint8_t base = mode_flag::stabilize_enabled | mode_flag::manual_input_enabled |
                 mode_flag::custom_mode_enabled;
  if (mode_ == copter_mode::guided || mode_ == copter_mode::rtl || mode_ == copter_mode::loiter ||
      mode_ == copter_mode::brake || mode_ == copter_mode::auto_mission)
    base |= mode_flag::guided_enabled;
  if (armed_) base |= mode_flag::safety_armed;
  hb.base_mode = base;
  hb.custom_mode = mode_;
  hb.system_status =
      static_cast<uint8_t>(landed_ ? MavState::standby : MavState::active);  // land_complete
  hb.mavlink_version = 3;
  return hb;
}

MavResult Vehicle::arm(bool on, bool force, std::vector<Message>& out) {
  if (on) {
    if (armed_) return MavResult::accepted;
    // Mode::allows_arming(): LAND, RTL and BRAKE refuse arming from a GCS.
    if (mode_ == copter_mode::land || mode_ == copter_mode::rtl || mode_ == copter_mode::brake) {
      text(Severity::critical, fmt::format("Arm: Mode not armable"), out);
      return MavResult::failed;
    }
    armed_ = true;
    armed_at_s_ = sim_time_s_;
    text(Severity::info, "Arming motors", out);
    return MavResult::accepted;
  }
  if (!armed_) return MavResult::accepted;
  if (!landed_ && !force) {
    text(Severity::critical, "Disarm: vehicle is flying (force required)", out);
    return MavResult::failed;
  }
  armed_ = false;
  climb_starts_at_s_.reset();
  text(Severity::info, "Disarming motors", out);
  return MavResult::accepted;
}

MavResult Vehicle::set_mode(uint32_t m, std::vector<Message>& out) {
  if (!known_mode(m)) return MavResult::unsupported;
  if (m == mode_) return MavResult::accepted;
  if (m == copter_mode::auto_mission) {
    // ModeAuto::init: no takeoff item is flown here, so AUTO needs the vehicle in the air, and
    // a mission beyond its home item.
    if (landed_ || climb_starts_at_s_ || land_) {
      text(Severity::critical, "Auto: vehicle on the ground (takeoff in GUIDED first)", out);
      return MavResult::failed;
    }
    if (mission_.size() < 2) {
      text(Severity::critical, "Auto: no mission", out);
      return MavResult::failed;
    }
  }
  if (auto_) {
    // Leaving AUTO: the position controller takes over where the vehicle is.
    motion_ = flight::GuidedMotion(config_.params, auto_->vehicle().pos_m);
    auto_.reset();
    hold_ends_at_s_.reset();
  }
  mode_ = m;
  rtl_returning_ = false;
  const Eigen::Vector3d here = motion_.vehicle().pos_m;
  if (!landed_) {
    if (land_ && m != copter_mode::land) {
      // Leaving LAND mid-descent: the position controller takes over at the current height.
      motion_ = flight::GuidedMotion(config_.params, {here.x(), here.y(), land_->alt_m()});
      land_.reset();
    }
    if (m == copter_mode::land) {
      motion_.set_position_target(here);
      land_.emplace(config_.params, here.z());
    } else if (m == copter_mode::rtl) {
      rtl_returning_ = true;
      motion_.set_position_target({here.x(), here.y(), std::max(here.z(), config_.rtl_alt_m)});
    } else if (m == copter_mode::auto_mission) {
      // From a hover (the executor enters AUTO hovering after its takeoff).
      auto_.emplace(config_.params, here);
      if (current_seq_ == 0 || current_seq_ >= mission_.size()) current_seq_ = 1;
      mission_done_ = false;
      text(Severity::info, fmt::format("Mode {}", copter_mode_name(m)), out);
      start_item(out);
      return MavResult::accepted;
    } else if (m != copter_mode::guided) {
      motion_.set_position_target(here);  // BRAKE / LOITER / STABILIZE: stop and hold
    }
  }
  text(Severity::info, fmt::format("Mode {}", copter_mode_name(m)), out);
  return MavResult::accepted;
}

// ArduPilot's flat-earth conversion of an item's position to the local frame of home (ENU).
Eigen::Vector3d Vehicle::item_enu(const MissionItemInt& item) const {
  const double home_lat_e7 = config_.home_lat_deg * 1e7, home_lon_e7 = config_.home_lon_deg * 1e7;
  const double north = (item.x - home_lat_e7) * kLocationScaling;
  const double east =
      (item.y - home_lon_e7) * kLocationScaling * std::cos(config_.home_lat_deg * kPi / 180);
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

// The current item starts (AUTO): flight::AutoNavigator starts a waypoint from a hover after the
// start delay, from a moving vehicle at once (replanned from the stopping point); LAND / RTL
// items switch mode.
void Vehicle::start_item(std::vector<Message>& out) {
  hold_ends_at_s_.reset();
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
  if (item.command == cmd::nav_takeoff) dest = auto_->vehicle().pos_m;  // already in the air
  auto_->set_current_item(dest);
}

MavResult Vehicle::set_mission_current(uint32_t seq, std::vector<Message>& out) {
  if (seq == 0 || seq >= mission_.size()) {
    text(Severity::warning, fmt::format("Mission: no item {}", seq), out);
    return MavResult::failed;
  }
  current_seq_ = static_cast<uint16_t>(seq);
  mission_done_ = false;
  if (mode_ == copter_mode::auto_mission && auto_)
    start_item(out);
  else
    out.emplace_back(mission_current_message());
  return MavResult::accepted;
}

void Vehicle::step_auto(std::vector<Message>& out) {
  auto_->step(flight::kLoopDt_s);
  if (mission_done_ || !auto_->reached_destination()) return;
  if (!hold_ends_at_s_)
    hold_ends_at_s_ = sim_time_s_ + std::max(0.0f, mission_[current_seq_].param1);
  if (sim_time_s_ + 1e-9 < *hold_ends_at_s_) return;
  MissionItemReached reached;
  reached.seq = current_seq_;
  out.emplace_back(reached);
  if (current_seq_ + 1u < mission_.size()) {
    ++current_seq_;
    start_item(out);
  } else {
    mission_done_ = true;  // the last item done: hold there, still in AUTO
    hold_ends_at_s_.reset();
    out.emplace_back(mission_current_message());
  }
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
        nav || item->command == cmd::nav_land || item->command == cmd::nav_return_to_launch;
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

void Vehicle::set_target_ned(const Eigen::Vector3d& ned_m) {
  motion_.set_position_target(ned_to_enu(ned_m));
}

MavResult Vehicle::command(uint16_t c, const std::array<float, 7>& p, std::vector<Message>& out) {
  switch (c) {
    case cmd::component_arm_disarm:
      if (p[0] == 1.0f) return arm(true, p[1] == kForceArmDisarm, out);
      if (p[0] == 0.0f) return arm(false, p[1] == kForceArmDisarm, out);
      return MavResult::unsupported;
    case cmd::do_set_mode:
      if (!(static_cast<uint32_t>(p[0]) & mode_flag::custom_mode_enabled))
        return MavResult::unsupported;
      return set_mode(static_cast<uint32_t>(p[1]), out);
    case cmd::nav_takeoff: {
      // Mode::do_user_takeoff(): armed, on the ground, a mode with user takeoff, above home.
      const double alt_m = p[6];
      if (!armed_ || !landed_ || climb_starts_at_s_ || mode_ != copter_mode::guided ||
          !(alt_m > 0.0))
        return MavResult::failed;
      takeoff_alt_m_ = alt_m;
      climb_starts_at_s_ = sim_time_s_ + config_.params.takeoff_delay_s;
      return MavResult::accepted;
    }
    case cmd::do_set_mission_current:
      if (!(p[0] >= 0.0f && p[0] < 65536.0f)) return MavResult::denied;
      return set_mission_current(static_cast<uint32_t>(p[0]), out);
    case cmd::nav_land:
      return set_mode(copter_mode::land, out) == MavResult::accepted ? MavResult::accepted
                                                                     : MavResult::failed;
    case cmd::nav_return_to_launch:
      return set_mode(copter_mode::rtl, out) == MavResult::accepted ? MavResult::accepted
                                                                    : MavResult::failed;
    case cmd::set_message_interval: {
      const auto id = static_cast<uint32_t>(p[0]);
      if (id != Heartbeat::kId && !telemetry(id)) return MavResult::failed;
      if (p[1] < 0.0f) {
        interval_s_.erase(id);
      } else if (p[1] > 0.0f) {
        interval_s_[id] = p[1] * 1e-6;
        next_due_s_[id] = sim_time_s_;
      } else {
        interval_s_.erase(id);  // 0: the default rate, which is off here (HEARTBEAT: 1 Hz)
        if (id == Heartbeat::kId) interval_s_[id] = 1.0;
      }
      return MavResult::accepted;
    }
    case cmd::request_message: {
      const auto id = static_cast<uint32_t>(p[0]);
      if (id == Heartbeat::kId) {
        out.emplace_back(heartbeat());
        return MavResult::accepted;
      }
      auto m = telemetry(id);
      if (!m) return MavResult::failed;
      out.push_back(*m);
      return MavResult::accepted;
    }
    default:
      return MavResult::unsupported;
  }
}

std::optional<ParamValue> Vehicle::param_value(std::string_view name, int index) const {
  const auto& table = flight::vehicle_params();
  const flight::VehicleParam* param = nullptr;
  if (index >= 0) {
    if (static_cast<std::size_t>(index) < table.size()) param = &table[index];
  } else {
    param = flight::find_vehicle_param(name);
  }
  if (!param) return std::nullopt;  // ArduPilot does not answer an unknown parameter
  ParamValue v;
  v.param_id = make_param_id(param->name);
  v.param_value = static_cast<float>(param->get(config_.params));  // C-cast, as ArduPilot
  v.param_type = static_cast<uint8_t>(param->integer ? MavParamType::int16 : MavParamType::real32);
  v.param_count = static_cast<uint16_t>(table.size());
  v.param_index = static_cast<uint16_t>(index);  // a read by name: -1, i.e. 65535
  return v;
}

void Vehicle::handle(const Message& msg, uint8_t from_sysid, uint8_t from_compid,
                     std::vector<Message>& out) {
  const auto for_us = [&](uint8_t target) { return target == 0 || target == config_.sysid; };
  // Addressed to the sender, as ArduPilot's GCS_MAVLINK::handle_command_long does.
  auto ack = [&](uint16_t c, MavResult r) {
    CommandAck a;
    a.command = c;
    a.result = static_cast<uint8_t>(r);
    a.target_system = from_sysid;
    a.target_component = from_compid;
    out.emplace_back(a);
  };
  update(out);  // commands act on the state at their arrival time
  if (const auto* c = std::get_if<CommandLong>(&msg)) {
    if (!for_us(c->target_system)) return;
    const MavResult r =
        command(c->command,
                {c->param1, c->param2, c->param3, c->param4, c->param5, c->param6, c->param7}, out);
    ack(c->command, r);
  } else if (const auto* ci = std::get_if<CommandInt>(&msg)) {
    if (!for_us(ci->target_system)) return;
    MavResult r = MavResult::unsupported;
    if (ci->command == cmd::do_set_mode || ci->command == cmd::component_arm_disarm ||
        ci->command == cmd::nav_land || ci->command == cmd::nav_return_to_launch ||
        ci->command == cmd::set_message_interval || ci->command == cmd::request_message ||
        ci->command == cmd::do_set_mission_current)
      r = command(ci->command,
                  {ci->param1, ci->param2, ci->param3, ci->param4, static_cast<float>(ci->x),
                   static_cast<float>(ci->y), ci->z},
                  out);
    ack(ci->command, r);
  } else if (const auto* r = std::get_if<ParamRequestRead>(&msg)) {
    if (!for_us(r->target_system)) return;
    if (auto v = param_value(param_id_string(r->param_id), r->param_index)) out.emplace_back(*v);
  } else if (const auto* l = std::get_if<ParamRequestList>(&msg)) {
    if (!for_us(l->target_system)) return;
    for (int i = 0; i < static_cast<int>(flight::vehicle_params().size()); ++i)
      out.emplace_back(*param_value({}, i));
  } else if (const auto* sm = std::get_if<SetMode>(&msg)) {
    if (!for_us(sm->target_system)) return;
    const MavResult r = (sm->base_mode & mode_flag::custom_mode_enabled)
                            ? set_mode(sm->custom_mode, out)
                            : MavResult::unsupported;
    ack(SetMode::kId, r);  // ArduPilot acknowledges SET_MODE with a COMMAND_ACK
  } else if (std::holds_alternative<MissionCount>(msg) ||
             std::holds_alternative<MissionItemInt>(msg) ||
             std::holds_alternative<MissionRequestInt>(msg) ||
             std::holds_alternative<MissionRequest>(msg) ||
             std::holds_alternative<MissionRequestList>(msg) ||
             std::holds_alternative<MissionClearAll>(msg) ||
             std::holds_alternative<MissionSetCurrent>(msg)) {
    std::visit(
        [&](const auto& m) {
          if constexpr (requires { m.target_system; })
            if (for_us(m.target_system)) handle_mission(msg, from_sysid, from_compid, out);
        },
        msg);
  } else if (const auto* t = std::get_if<SetPositionTargetLocalNed>(&msg)) {
    if (!for_us(t->target_system) || mode_ != copter_mode::guided || landed_ || climb_starts_at_s_)
      return;
    if (t->type_mask & (typemask::x_ignore | typemask::y_ignore | typemask::z_ignore)) return;
    const Eigen::Vector3d p(t->x_m, t->y_m, t->z_m);
    if (t->coordinate_frame == frame::local_ned)
      set_target_ned(p);
    else if (t->coordinate_frame == frame::local_offset_ned)
      set_target_ned(position_ned_m() + p);
  } else if (const auto* g = std::get_if<SetPositionTargetGlobalInt>(&msg)) {
    if (!for_us(g->target_system) || mode_ != copter_mode::guided || landed_ || climb_starts_at_s_)
      return;
    if (g->type_mask & (typemask::x_ignore | typemask::y_ignore | typemask::z_ignore)) return;
    double up_m = g->alt_m;
    if (g->coordinate_frame == frame::global_int)
      up_m -= config_.home_alt_msl_m;
    else if (g->coordinate_frame != frame::global_relative_alt_int)
      return;
    const double home_lat_e7 = config_.home_lat_deg * 1e7, home_lon_e7 = config_.home_lon_deg * 1e7;
    const double north = (g->lat_degE7 - home_lat_e7) * kLocationScaling;
    const double east = (g->lon_degE7 - home_lon_e7) * kLocationScaling *
                        std::cos(config_.home_lat_deg * kPi / 180);
    set_target_ned({north, east, -up_m});
  }
}

void Vehicle::step_physics(std::vector<Message>& out) {
  const double dt = flight::kLoopDt_s;
  if (auto_) {
    step_auto(out);
    sim_time_s_ += dt;
    return;
  }
  if (climb_starts_at_s_ && sim_time_s_ >= *climb_starts_at_s_) {
    const Eigen::Vector3d here = motion_.vehicle().pos_m;
    motion_.set_position_target({here.x(), here.y(), takeoff_alt_m_});
    climb_starts_at_s_.reset();
    landed_ = false;
  }
  if (!landed_) motion_.step(dt);
  sim_time_s_ += dt;
  if (landed_) return;
  const auto& v = motion_.vehicle();
  if (rtl_returning_ && motion_.arrived()) {
    if (motion_.destination_m().head<2>().norm() > 1e-6) {
      motion_.set_position_target({0.0, 0.0, v.pos_m.z()});  // climbed: now fly home
    } else {
      rtl_returning_ = false;  // home: descend as LAND does
      land_.emplace(config_.params, v.pos_m.z());
    }
  }
  if (land_) {
    land_->step(dt);
    if (land_->landed()) {
      landed_ = true;
      armed_ = false;  // LAND disarms once the land detector triggers
      const Eigen::Vector3d ground{v.pos_m.x(), v.pos_m.y(), 0.0};
      motion_ = flight::GuidedMotion(config_.params, ground);
      land_.reset();
    }
  }
}

void Vehicle::update(std::vector<Message>& out) {
  const double now = clock_.now_s();
  // Bounded: a stalled caller cannot make one update run for ever.
  for (int i = 0; i < 400 * 600 && sim_time_s_ + flight::kLoopDt_s <= now; ++i) {
    const bool was_armed = armed_;
    step_physics(out);
    if (was_armed && !armed_) text(Severity::info, "Disarming motors", out);
    if (armed_ && landed_ && !climb_starts_at_s_ &&
        sim_time_s_ - armed_at_s_ >= config_.disarm_delay_s) {
      armed_ = false;  // DISARM_DELAY on the ground
      text(Severity::info, "Disarming motors", out);
    }
  }
  if (upload_ && sim_time_s_ - upload_->requested_at_s >= 1.5) {
    // The item asked for did not come: ask again, 5 times, then drop the upload.
    if (++upload_->rerequests > 5)
      upload_.reset();
    else
      request_item(out);
  }
  for (auto& [id, period] : interval_s_) {
    double& due = next_due_s_[id];
    if (sim_time_s_ + 1e-9 < due) continue;
    if (id == Heartbeat::kId)
      out.emplace_back(heartbeat());
    else if (auto m = telemetry(id))
      out.push_back(*m);
    due = std::max(due + period, sim_time_s_);
  }
}

std::optional<Message> Vehicle::telemetry(uint32_t msgid) const {
  const Eigen::Vector3d pos = position_ned_m(), vel = velocity_ned_mps();
  const double lat_e7 = config_.home_lat_deg * 1e7 + pos.x() / kLocationScaling;
  const double lon_e7 = config_.home_lon_deg * 1e7 +
                        pos.y() / (kLocationScaling * std::cos(config_.home_lat_deg * kPi / 180));
  switch (msgid) {
    case SysStatus::kId: {
      SysStatus s;
      s.voltage_battery_mv = 12600;
      s.current_battery_ca = -1;
      s.battery_remaining_pct = 100;
      s.load_dpercent = 100;
      return s;
    }
    case LocalPositionNed::kId: {
      LocalPositionNed l;
      l.time_boot_ms = time_boot_ms();
      l.x_m = static_cast<float>(pos.x());
      l.y_m = static_cast<float>(pos.y());
      l.z_m = static_cast<float>(pos.z());
      l.vx_mps = static_cast<float>(vel.x());
      l.vy_mps = static_cast<float>(vel.y());
      l.vz_mps = static_cast<float>(vel.z());
      return l;
    }
    case GlobalPositionInt::kId: {
      GlobalPositionInt g;
      g.time_boot_ms = time_boot_ms();
      g.lat_degE7 = static_cast<int32_t>(std::lround(lat_e7));
      g.lon_degE7 = static_cast<int32_t>(std::lround(lon_e7));
      g.relative_alt_mm = static_cast<int32_t>(std::lround(-pos.z() * 1000));
      g.alt_mm =
          static_cast<int32_t>(std::lround(config_.home_alt_msl_m * 1000)) + g.relative_alt_mm;
      g.vx_cmps = static_cast<int16_t>(std::lround(vel.x() * 100));
      g.vy_cmps = static_cast<int16_t>(std::lround(vel.y() * 100));
      g.vz_cmps = static_cast<int16_t>(std::lround(vel.z() * 100));
      g.hdg_cdeg = 0;
      return g;
    }
    case MissionCurrent::kId:
      return mission_current_message();
    case PositionTargetLocalNed::kId: {
      PositionTargetLocalNed t;
      const Eigen::Vector3d d = enu_to_ned(destination_enu());
      t.time_boot_ms = time_boot_ms();
      t.type_mask = typemask::position_only;
      t.x_m = static_cast<float>(d.x());
      t.y_m = static_cast<float>(d.y());
      t.z_m = static_cast<float>(d.z());
      return t;
    }
    case PositionTargetGlobalInt::kId: {
      PositionTargetGlobalInt t;
      const Eigen::Vector3d d = enu_to_ned(destination_enu());
      t.time_boot_ms = time_boot_ms();
      t.type_mask = typemask::position_only;
      t.lat_degE7 =
          static_cast<int32_t>(std::lround(config_.home_lat_deg * 1e7 + d.x() / kLocationScaling));
      t.lon_degE7 = static_cast<int32_t>(
          std::lround(config_.home_lon_deg * 1e7 +
                      d.y() / (kLocationScaling * std::cos(config_.home_lat_deg * kPi / 180))));
      t.alt_m = static_cast<float>(-d.z());
      return t;
    }
    case HomePosition::kId: {
      HomePosition h;
      h.latitude_degE7 = static_cast<int32_t>(std::lround(config_.home_lat_deg * 1e7));
      h.longitude_degE7 = static_cast<int32_t>(std::lround(config_.home_lon_deg * 1e7));
      h.altitude_mm = static_cast<int32_t>(std::lround(config_.home_alt_msl_m * 1000));
      h.time_usec = static_cast<uint64_t>(sim_time_s_ * 1e6);
      return h;
    }
    case ExtendedSysState::kId: {
      ExtendedSysState e;
      LandedState s = LandedState::in_air;
      if (landed_)
        s = climb_starts_at_s_ ? LandedState::takeoff : LandedState::on_ground;
      else if (mode_ == copter_mode::land || (mode_ == copter_mode::rtl && !rtl_returning_))
        s = LandedState::landing;
      e.landed_state = static_cast<uint8_t>(s);
      return e;
    }
    default:
      return std::nullopt;
  }
}

VehicleServer::VehicleServer(Vehicle& vehicle, std::vector<Connection*> connections, uint8_t sysid,
                             uint8_t compid)
    : vehicle_(vehicle), connections_(std::move(connections)), routes_(sysid, compid) {}

Status VehicleServer::poll(int timeout_ms) {
  std::vector<Message> out;
  const std::size_t n = connections_.size();
  // The wait shared out between the links (each at least a poll).
  const int wait_each = n > 1 ? timeout_ms / static_cast<int>(n) : timeout_ms;
  for (std::size_t in = 0; in < n; ++in) {
    for (int wait = wait_each;; wait = 0) {
      auto f = connections_[in]->receive(wait);
      if (!f) return f.error();
      if (!*f) break;
      const Frame& frame = **f;
      auto m = decode(frame);
      if (!m) continue;
      const auto routed = routes_.route(in, n, frame.sysid, frame.compid, *m);
      if (!routed.forward_to.empty()) {
        // Resent as it came: the sender's ids and sequence number, its MAVLink version.
        const auto bytes = encode(*m, frame.sysid, frame.compid, frame.seq,
                                  frame.version == 1 ? Version::v1 : Version::v2);
        for (const std::size_t link : routed.forward_to)
          if (Status s = connections_[link]->link().write(bytes); !s) return s;
      }
      if (routed.process_locally) vehicle_.handle(*m, frame.sysid, frame.compid, out);
    }
  }
  vehicle_.update(out);
  for (const Message& m : out)
    for (const std::size_t link : routes_.links_for(m, n))
      if (Status s = connections_[link]->send(m); !s) return s;
  return Ok{};
}

}  // namespace staygo::mavlink
