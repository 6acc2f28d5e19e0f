#pragma once
// Emulated ArduCopters for the executor's tests. `deny` makes one refuse chosen commands
// (COMMAND_ACK DENIED) without passing them to the vehicle: the denied-command tests.
//  - SimulatedVehicle: the emulator behind an in-memory link in simulated time
//    (vehicle::EmulatedLink); the executor reads the same clock, so a flight's timeline is
//    the same however loaded the machine is. The timeline and calibration tests use it.
//  - FakeVehicle: served from a thread on 127.0.0.1 (an ephemeral port) in real time times a
//    speedup, for what needs a socket (a CLI run against it, link limits). It polls the link
//    far more often than `staygo vehicle` does, so telemetry is dense even at a high speedup.
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mavlink/transport.hpp"
#include "vehicle/emulated_link.hpp"
#include "vehicle/emulator.hpp"

namespace staygo::testing {

// deny(command, param) -> true refuses a COMMAND_LONG (param: param1 / custom mode).
using Deny = std::function<bool(uint16_t command, float param)>;

// Logs a COMMAND_LONG ("command:param") and answers DENIED if `deny` says so; logs a
// PARAM_REQUEST_READ ("param:NAME") and drops it if NAME is `unanswered` (a parameter the
// firmware does not have: ArduPilot sends nothing); true when the message is to be handed to
// the vehicle.
inline bool screen(const mavlink::Message& m, const Deny& deny, std::vector<std::string>& log,
                   std::vector<mavlink::Message>& out, const std::string& unanswered = {}) {
  if (const auto* r = std::get_if<mavlink::ParamRequestRead>(&m)) {
    const std::string name = mavlink::param_id_string(r->param_id);
    log.push_back("param:" + name);
    return name != unanswered;
  }
  const auto* c = std::get_if<mavlink::CommandLong>(&m);
  if (!c) return true;
  const float param = c->command == mavlink::cmd::do_set_mode ? c->param2 : c->param1;
  log.push_back(std::to_string(c->command) + ":" + std::to_string(int(param)));
  if (!deny || !deny(c->command, param)) return true;
  mavlink::CommandAck a;
  a.command = c->command;
  a.result = static_cast<uint8_t>(mavlink::MavResult::denied);
  out.emplace_back(a);
  return false;
}

class SimulatedVehicle {
 public:
  explicit SimulatedVehicle(Deny deny = {}, const vehicle::VehicleConfig& config = {},
                            std::string unanswered_param = {}) {
    auto link = std::make_unique<Link>(std::move(deny), config, std::move(unanswered_param));
    link_ = link.get();
    connection_ = std::make_unique<mavlink::Connection>(std::move(link), 255,
                                                        mavlink::component::onboard_computer);
  }
  // The GCS side of the link, and the clock its VehicleLink must read.
  mavlink::Connection& connection() { return *connection_; }
  const Clock& clock() const { return link_->clock(); }
  std::vector<std::string> log() const { return link_->log; }
  uint32_t mode() const { return link_->vehicle().mode(); }
  bool armed() const { return link_->vehicle().armed(); }
  const vehicle::Vehicle& vehicle() const { return link_->vehicle(); }
  // Messages from the vehicle for which `drop` holds never arrive (a lossy link).
  void drop(std::function<bool(const mavlink::Message&)> drop) { link_->drop = std::move(drop); }
  // The STATUSTEXTs staygo sent the operator, oldest first.
  const std::vector<mavlink::StatusText>& texts() const { return link_->texts; }
  // From simulated time t_s on, nothing the vehicle sends arrives (a lost link).
  void silent_from(double t_s) { link_->silent_from_s = t_s; }
  // At simulated time t_s a second GCS (system 254: the pilot's radio or QGroundControl)
  // sends DO_SET_MODE `mode` to the vehicle, as a pilot switching to LOITER does.
  void pilot_sets_mode_at(double t_s, uint32_t mode) {
    link_->pilot_at_s = t_s;
    link_->pilot_mode = mode;
  }
  // When the pilot's command reached the vehicle (NaN: not yet).
  double pilot_switched_s() const { return link_->pilot_switched_s; }

 private:
  class Link final : public vehicle::EmulatedLink {
   public:
    Link(Deny deny, const vehicle::VehicleConfig& config, std::string unanswered)
        : EmulatedLink(config), deny(std::move(deny)), unanswered(std::move(unanswered)) {}
    Deny deny;
    std::string unanswered;
    std::function<bool(const mavlink::Message&)> drop;
    std::vector<std::string> log;
    std::vector<mavlink::StatusText> texts;
    double silent_from_s = std::numeric_limits<double>::infinity();
    double pilot_at_s = std::numeric_limits<double>::infinity();
    uint32_t pilot_mode = 0;
    double pilot_switched_s = std::numeric_limits<double>::quiet_NaN();

   protected:
    void from_gcs(const mavlink::Message& m, uint8_t sysid, uint8_t compid,
                  std::vector<mavlink::Message>& replies) override {
      if (const auto* t = std::get_if<mavlink::StatusText>(&m)) texts.push_back(*t);
      if (screen(m, deny, log, replies, unanswered))
        EmulatedLink::from_gcs(m, sysid, compid, replies);
    }
    // Called for every message the vehicle sends (at its telemetry rate): the pilot's command
    // goes in at the first one from pilot_at_s on; its acknowledgement goes to the pilot.
    bool reaches_gcs(const mavlink::Message& m) override {
      if (drop && drop(m)) return false;
      if (clock().now_s() >= pilot_at_s && std::isnan(pilot_switched_s)) {
        pilot_switched_s = clock().now_s();
        mavlink::CommandLong c;
        c.command = mavlink::cmd::do_set_mode;
        c.param1 = 1;  // MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
        c.param2 = static_cast<float>(pilot_mode);
        std::vector<mavlink::Message> to_the_pilot;
        EmulatedLink::from_gcs(c, 254, mavlink::component::missionplanner, to_the_pilot);
      }
      return clock().now_s() < silent_from_s;
    }
  };
  Link* link_ = nullptr;
  std::unique_ptr<mavlink::Connection> connection_;
};

class FakeVehicle {
 public:
  explicit FakeVehicle(double speedup, Deny deny = {}, vehicle::VehicleConfig config = {})
      : clock_(speedup), deny_(std::move(deny)) {
    auto link = mavlink::open_link("tcp:127.0.0.1:0", mavlink::LinkMode::listen);
    if (!link) throw std::runtime_error(link.error().message);
    port_ = (*link)->local_port();
    connection_ = std::make_unique<mavlink::Connection>(std::move(*link), 1, 1);
    vehicle_ = std::make_unique<vehicle::Vehicle>(config, clock_);
    thread_ = std::thread([this] { serve(); });
  }
  ~FakeVehicle() {
    stop_ = true;
    thread_.join();
  }
  std::string url() const { return "tcp:127.0.0.1:" + std::to_string(port_); }
  // Commands and modes seen, in order (for the safe-action checks).
  std::vector<std::string> log() {
    std::lock_guard lock(mutex_);
    return log_;
  }
  uint32_t mode() {
    std::lock_guard lock(mutex_);
    return vehicle_->mode();
  }
  bool armed() {
    std::lock_guard lock(mutex_);
    return vehicle_->armed();
  }
  void set_silent(bool silent) { silent_ = silent; }

 private:
  void serve() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!stop_ && std::chrono::steady_clock::now() < deadline) {
      std::vector<mavlink::Message> out;
      {
        std::lock_guard lock(mutex_);
        for (;;) {
          auto f = connection_->receive(0);
          if (!f || !*f) break;
          auto m = mavlink::decode(**f);
          if (!m) continue;
          if (screen(*m, deny_, log_, out)) vehicle_->handle(*m, (*f)->sysid, (*f)->compid, out);
        }
        vehicle_->update(out);
      }
      if (!silent_)
        for (const auto& m : out) (void)connection_->send(m);
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }

  SteadyClock clock_;
  Deny deny_;
  uint16_t port_ = 0;
  std::unique_ptr<mavlink::Connection> connection_;
  std::unique_ptr<vehicle::Vehicle> vehicle_;
  std::mutex mutex_;
  std::vector<std::string> log_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> silent_{false};
  std::thread thread_;
};

}  // namespace staygo::testing
