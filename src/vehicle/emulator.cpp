// The emulated vehicle's physics and telemetry: its state, the 400 Hz loop (GUIDED, LAND, RTL,
// AUTO via emulator_mission.cpp), HEARTBEAT and the telemetry streams.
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
  const double scale = geo::longitude_scale(config_.home_lat_deg);
  const double lat_e7 = geo::lat_e7_at(config_.home_lat_deg * 1e7, pos.x());
  const double lon_e7 = geo::lon_e7_at(config_.home_lon_deg * 1e7, pos.y(), scale);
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
          static_cast<int32_t>(std::lround(geo::lat_e7_at(config_.home_lat_deg * 1e7, d.x())));
      t.lon_degE7 = static_cast<int32_t>(
          std::lround(geo::lon_e7_at(config_.home_lon_deg * 1e7, d.y(), scale)));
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

}  // namespace staygo::vehicle
