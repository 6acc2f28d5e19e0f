// The emulated vehicle's commands and parameters: COMMAND_LONG / COMMAND_INT, SET_MODE, arming,
// position targets, PARAM_REQUEST_READ / _LIST, and handle(), which dispatches every message.
#include "vehicle/emulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "flight/ardupilot_params.hpp"
#include "mavlink/geo.hpp"
#include "vehicle/frames.hpp"

namespace staygo::vehicle {

using namespace staygo::mavlink;  // NOLINT(google-build-using-namespace): the emulator speaks it
namespace geo = staygo::mavlink::geo;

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
    delay_ends_at_s_.reset();
    do_queue_.clear();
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
      start_nav(current_seq_, out);
      return MavResult::accepted;
    } else if (m != copter_mode::guided) {
      motion_.set_position_target(here);  // BRAKE / LOITER / STABILIZE: stop and hold
    }
  }
  text(Severity::info, fmt::format("Mode {}", copter_mode_name(m)), out);
  return MavResult::accepted;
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
    const double north = geo::north_m(g->lat_degE7, config_.home_lat_deg * 1e7);
    const double east = geo::east_m(g->lon_degE7, config_.home_lon_deg * 1e7,
                                    geo::longitude_scale(config_.home_lat_deg));
    set_target_ned({north, east, -up_m});
  }
}

}  // namespace staygo::vehicle
