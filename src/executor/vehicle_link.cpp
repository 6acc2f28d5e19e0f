#include "executor/vehicle_link.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <thread>
#include <utility>

#include "mavlink/routing.hpp"

namespace staygo::executor {

namespace ml = staygo::mavlink;

void VehicleClock::observe(double local_s, double vehicle_s) {
  if (!window_.empty() && vehicle_s < window_.back().second) window_.clear();  // rebooted
  window_.emplace_back(local_s, vehicle_s);
  // The rate over the last ~2 s: long enough to average out reception jitter, short enough
  // to follow an emulator whose host slows down.
  while (window_.size() > 2 && local_s - window_[1].first > 2.0) window_.pop_front();
  const auto& [l0, v0] = window_.front();
  if (local_s - l0 > 0.2 && vehicle_s > v0) rate_ = (vehicle_s - v0) / (local_s - l0);
}

double VehicleClock::at(double local_s) const {
  if (window_.empty()) return 0.0;
  const auto& [l, v] = window_.back();
  return v + std::max(0.0, local_s - l) * rate_;
}

Status validate(const LinkOptions& options) {
  const std::pair<const char*, double> timeouts[] = {
      {"heartbeat_timeout_s", options.heartbeat_timeout_s},
      {"connect_timeout_s", options.connect_timeout_s},
      {"ack_timeout_s", options.ack_timeout_s},
      {"retry_delay_s", options.retry_delay_s},
      {"param_timeout_s", options.param_timeout_s}};
  for (const auto& [name, value] : timeouts)
    if (!std::isfinite(value) || value <= 0 || value > kMaxTimeoutS)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{} = {} must be a time in (0, {:g}] s", name, value, kMaxTimeoutS)};
  if (options.param_retries < 0 || options.param_retries > 100)
    return Error{ErrorCode::invalid_input,
                 fmt::format("param_retries = {} must be in 0..100", options.param_retries)};
  return Ok{};
}

VehicleLink::VehicleLink(ml::Connection& connection, LinkOptions options, Logger log,
                         const Clock& local_clock)
    : connection_(connection), options_(options), log_(std::move(log)), local_clock_(local_clock) {
  // A timeout that is not a positive finite time would make every wait below endless.
  if (auto valid = validate(options_); !valid)
    throw std::invalid_argument("VehicleLink: " + valid.error().message);
  last_heartbeat_local_s_ = local_now_s();
}

double VehicleLink::now_s() const { return clock_.at(local_now_s()); }

Status VehicleLink::send(const ml::Message& message) { return connection_.send(message); }

void VehicleLink::handle(const ml::Frame& frame, const ml::Message& message) {
  const double local = local_now_s();
  if (const auto* hb = std::get_if<ml::Heartbeat>(&message)) {
    const bool autopilot = hb->autopilot != static_cast<uint8_t>(ml::MavAutopilot::invalid) &&
                           hb->type != static_cast<uint8_t>(ml::MavType::gcs);
    if (!autopilot) return;
    if (!have_target_) {
      target_system_ = frame.sysid;
      target_component_ = frame.compid;
      have_target_ = true;
      if (options_.sysid_of_vehicle) connection_.set_sysid(frame.sysid);
    }
    if (frame.sysid != target_system_ || frame.compid != target_component_) return;
    last_heartbeat_local_s_ = local;
    armed_ = (hb->base_mode & ml::mode_flag::safety_armed) != 0;
    if (armed_) was_armed_ = true;
    if (!armed_ && was_armed_ && clock_.valid()) on_ground_seen_s_ = clock_.at(local);
    mode_ = hb->custom_mode;
    return;
  }
  // The autopilot's own messages only, and of those what is for everyone or for us.
  if (!have_target_ || frame.sysid != target_system_ || frame.compid != target_component_) return;
  if (!addressed_to_us(message)) return;
  if (const auto* p = std::get_if<ml::LocalPositionNed>(&message)) {
    const double t = p->time_boot_ms * 1e-3;
    clock_.observe(local, t);
    PositionSample s{t, {p->x_m, p->y_m, p->z_m}, {p->vx_mps, p->vy_mps, p->vz_mps}};
    last_position_ = s;
    new_samples_.push_back(s);
  } else if (const auto* g = std::get_if<ml::GlobalPositionInt>(&message)) {
    clock_.observe(local, g->time_boot_ms * 1e-3);
    last_global_ = GlobalSample{g->time_boot_ms * 1e-3, g->lat_degE7, g->lon_degE7,
                                g->alt_mm * 1e-3, g->relative_alt_mm * 1e-3};
  } else if (std::holds_alternative<ml::MissionCount>(message) ||
             std::holds_alternative<ml::MissionRequestInt>(message) ||
             std::holds_alternative<ml::MissionRequest>(message) ||
             std::holds_alternative<ml::MissionItemInt>(message) ||
             std::holds_alternative<ml::MissionAck>(message)) {
    if (mission_inbox_.size() < 1000) mission_inbox_.push_back(message);  // bounded: a flood
  } else if (const auto* mc = std::get_if<ml::MissionCurrent>(&message)) {
    mission_current_ = mc->seq;
  } else if (const auto* r = std::get_if<ml::MissionItemReached>(&message)) {
    if (items_reached_.size() < 1000) items_reached_.push_back(r->seq);
  } else if (const auto* e = std::get_if<ml::ExtendedSysState>(&message)) {
    landed_state_ = e->landed_state;
    if (e->landed_state == static_cast<uint8_t>(ml::LandedState::on_ground) && clock_.valid())
      on_ground_seen_s_ = clock_.at(local);
  } else if (const auto* v = std::get_if<ml::ParamValue>(&message)) {
    param_values_[ml::param_id_string(v->param_id)] = v->param_value;
  } else if (const auto* a = std::get_if<ml::CommandAck>(&message)) {
    acks_.push_back(*a);
  } else if (const auto* t = std::get_if<ml::StatusText>(&message)) {
    if (t->severity <= static_cast<uint8_t>(ml::Severity::warning))
      log_(fmt::format("vehicle: {}", t->text_string()));
  }
}

bool VehicleLink::addressed_to_us(const ml::Message& message) const {
  const ml::Targets t = ml::targets_of(message);
  if (t.system && *t.system != 0 && *t.system != connection_.sysid()) return false;
  if (t.component && *t.component != 0 && *t.component != connection_.compid()) return false;
  return true;
}

Status VehicleLink::pump(int timeout_ms) {
  const double local = local_now_s();
  if (local - last_own_heartbeat_local_s_ >= 1.0) {
    // Our own HEARTBEAT once a second, from the moment the vehicle is known (its system id is
    // ours): a component on board (routers and ground stations list it; the autopilot's GCS
    // failsafe watches the operator's ground station, not us). The second's phase is the first
    // pump's either way.
    last_own_heartbeat_local_s_ = local;
    if (have_target_) {
      ml::Heartbeat hb;
      hb.type = static_cast<uint8_t>(ml::MavType::onboard_controller);
      hb.autopilot = static_cast<uint8_t>(ml::MavAutopilot::invalid);
      hb.system_status = static_cast<uint8_t>(ml::MavState::active);
      if (auto s = send(hb); !s) return s;
    }
  }
  // Drain what has arrived, for a bounded time: a peer flooding frames (none of them the
  // vehicle's HEARTBEAT) must not keep the caller from its deadlines.
  const double drain_until = local + std::max(timeout_ms, 0) * 1e-3 + kMaxDrainS;
  for (int wait = timeout_ms;; wait = 0) {
    auto f = connection_.receive(wait);
    if (!f) return f.error();
    if (!*f) break;
    auto m = ml::decode(**f);
    if (m) handle(**f, *m);
    if (local_now_s() > drain_until) break;
  }
  if (have_target_ && local_now_s() - last_heartbeat_local_s_ > options_.heartbeat_timeout_s)
    return Error{ErrorCode::link_lost,
                 fmt::format("link lost: no HEARTBEAT from the vehicle for {:g} s",
                             options_.heartbeat_timeout_s)};
  return Ok{};
}

Status VehicleLink::wait_heartbeat() {
  const double deadline = local_now_s() + options_.connect_timeout_s;
  while (!have_target_) {
    if (local_now_s() > deadline)
      return Error{ErrorCode::link_timeout,
                   fmt::format("no HEARTBEAT from an autopilot within {:g} s on {} "
                               "(--connect-timeout); is the vehicle on that link?",
                               options_.connect_timeout_s, connection_.link().describe())};
    if (auto s = pump(20); !s) return s;
  }
  last_heartbeat_local_s_ = local_now_s();
  return Ok{};
}

Status VehicleLink::wait_until(double t_s, const std::function<bool()>& stop) {
  for (;;) {
    if (stop && stop()) return Ok{};
    const double remaining_local_s = (t_s - now_s()) / std::max(clock_.rate(), 1e-6);
    if (remaining_local_s <= 0) return Ok{};
    // Below a millisecond poll() cannot wait precisely: spin on the link instead.
    const int ms = remaining_local_s > 2e-3
                       ? static_cast<int>(std::min(remaining_local_s * 1e3 - 1.0, 20.0))
                       : 0;
    if (auto s = pump(ms); !s) return s;
    if (ms == 0) std::this_thread::yield();
  }
}

Expected<bool> VehicleLink::await_ack(uint16_t command, double deadline_local_s, uint8_t& result) {
  for (;;) {
    while (!acks_.empty()) {
      const ml::CommandAck a = acks_.front();
      acks_.pop_front();
      if (a.command != command) continue;
      if (a.result == static_cast<uint8_t>(ml::MavResult::in_progress)) {
        deadline_local_s = local_now_s() + options_.ack_timeout_s;  // still working on it
        continue;
      }
      result = a.result;
      return true;
    }
    if (local_now_s() > deadline_local_s) return false;
    if (auto s = pump(5); !s) return s.error();
  }
}

namespace {
std::string_view result_name(uint8_t r) {
  switch (static_cast<ml::MavResult>(r)) {
    case ml::MavResult::accepted:
      return "ACCEPTED";
    case ml::MavResult::temporarily_rejected:
      return "TEMPORARILY_REJECTED";
    case ml::MavResult::denied:
      return "DENIED";
    case ml::MavResult::unsupported:
      return "UNSUPPORTED";
    case ml::MavResult::failed:
      return "FAILED";
    case ml::MavResult::in_progress:
      return "IN_PROGRESS";
    case ml::MavResult::cancelled:
      return "CANCELLED";
  }
  return "unknown result";
}

}  // namespace

Expected<double> VehicleLink::command(uint16_t command, std::array<float, 7> params) {
  std::string last;
  ErrorCode last_code = ErrorCode::link_timeout;
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (attempt > 0) {
      const double resume = local_now_s() + options_.retry_delay_s;
      while (local_now_s() < resume)
        if (auto s = pump(10); !s) return s.error();
    }
    acks_.clear();
    ml::CommandLong c = ml::make_command(target_system_, target_component_, command, params);
    c.confirmation = static_cast<uint8_t>(attempt);
    const double sent_s = now_s();
    if (auto s = send(c); !s) return s.error();
    uint8_t result = 0;
    auto got = await_ack(command, local_now_s() + options_.ack_timeout_s, result);
    if (!got) return got.error();
    if (*got && result == static_cast<uint8_t>(ml::MavResult::accepted)) {
      // Armed or disarmed from the ACK on, not from the next HEARTBEAT (up to 1 s later): the
      // in-flight checks right after the takeoff command must not see the old state.
      if (command == ml::cmd::component_arm_disarm) {
        armed_ = params[0] == 1.0F;
        if (armed_) was_armed_ = true;
      }
      return sent_s;
    }
    last = *got ? fmt::format("refused ({})", result_name(result))
                : fmt::format("not acknowledged within {:g} s", options_.ack_timeout_s);
    last_code = *got ? ErrorCode::vehicle_refused : ErrorCode::link_timeout;
  }
  return Error{last_code, fmt::format("{} {} twice", ml::command_name(command), last)};
}

Expected<std::vector<std::optional<float>>> VehicleLink::read_params(
    const std::vector<std::string>& names) {
  for (const auto& name : names) param_values_.erase(name);
  const auto missing = [&] {
    std::vector<std::string> out;
    for (const auto& name : names)
      if (!param_values_.count(name)) out.push_back(name);
    return out;
  };
  for (int attempt = 0; attempt <= options_.param_retries; ++attempt) {
    const auto wanted = missing();
    if (wanted.empty()) break;
    for (const auto& name : wanted) {
      ml::ParamRequestRead r;
      r.target_system = target_system_;
      r.target_component = target_component_;
      r.param_id = ml::make_param_id(name);
      r.param_index = -1;
      if (auto s = send(r); !s) return s.error();
    }
    const double deadline = local_now_s() + options_.param_timeout_s;
    while (!missing().empty() && local_now_s() <= deadline)
      if (auto s = pump(5); !s) return s.error();
  }
  std::vector<std::optional<float>> values;
  for (const auto& name : names) {
    const auto it = param_values_.find(name);
    values.push_back(it == param_values_.end() ? std::nullopt : std::optional<float>(it->second));
  }
  return values;
}

Expected<double> VehicleLink::set_mode(uint32_t custom_mode) {
  auto r = command(ml::cmd::do_set_mode, {static_cast<float>(ml::mode_flag::custom_mode_enabled),
                                          static_cast<float>(custom_mode), 0, 0, 0, 0, 0});
  if (!r)
    return Error{r.error().code, fmt::format("mode {} ({}): {}", ml::copter_mode_name(custom_mode),
                                             custom_mode, r.error().message)};
  // ArduPilot acknowledges DO_SET_MODE once the mode has changed, and a HEARTBEAT sent before
  // that arrives before the ACK: so the mode is ours now, not at the next HEARTBEAT (up to 1 s
  // later, when a mode check would take our own change for the pilot's).
  mode_ = custom_mode;
  return r;
}

Status VehicleLink::set_message_rate(uint32_t message_id, double rate_hz) {
  auto r =
      command(ml::cmd::set_message_interval,
              {static_cast<float>(message_id), static_cast<float>(1e6 / rate_hz), 0, 0, 0, 0, 0});
  if (!r) return r.error();
  return Ok{};
}

Expected<double> VehicleLink::send_position_target(const Eigen::Vector3d& ned_m) {
  ml::SetPositionTargetLocalNed t;
  t.time_boot_ms = static_cast<uint32_t>(local_now_s() * 1e3);
  t.target_system = target_system_;
  t.target_component = target_component_;
  t.coordinate_frame = ml::frame::local_ned;
  t.type_mask = ml::typemask::position_only;
  t.x_m = static_cast<float>(ned_m.x());
  t.y_m = static_cast<float>(ned_m.y());
  t.z_m = static_cast<float>(ned_m.z());
  const double sent_s = now_s();
  if (auto s = send(t); !s) return s.error();
  return sent_s;
}

bool VehicleLink::on_ground() const {
  if (landed_state_) return *landed_state_ == static_cast<uint8_t>(ml::LandedState::on_ground);
  return !armed_;
}

std::optional<ml::Message> VehicleLink::take_mission_message() {
  if (mission_inbox_.empty()) return std::nullopt;
  ml::Message m = mission_inbox_.front();
  mission_inbox_.pop_front();
  return m;
}

std::vector<uint16_t> VehicleLink::take_items_reached() {
  std::vector<uint16_t> out;
  out.swap(items_reached_);
  return out;
}

std::vector<PositionSample> VehicleLink::take_samples() {
  std::vector<PositionSample> out;
  out.swap(new_samples_);
  return out;
}

}  // namespace staygo::executor
