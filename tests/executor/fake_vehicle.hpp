#pragma once
// An emulated ArduCopter served from a thread of the test, on 127.0.0.1 with an ephemeral
// port. It polls the link far more often than `staygo vehicle` does, so telemetry is dense
// even at a high speedup. `deny` makes it refuse chosen commands (COMMAND_ACK DENIED) without
// passing them to the vehicle: the denied-command tests.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mavlink/transport.hpp"
#include "vehicle/emulator.hpp"

namespace staygo::testing {

class FakeVehicle {
 public:
  // deny(command, param) -> true refuses a COMMAND_LONG (param: param1 / custom mode).
  using Deny = std::function<bool(uint16_t command, float param)>;

  explicit FakeVehicle(double speedup, Deny deny = {}) : clock_(speedup), deny_(std::move(deny)) {
    auto link = mavlink::open_link("tcp:127.0.0.1:0", mavlink::LinkMode::listen);
    if (!link) throw std::runtime_error(link.error().message);
    port_ = (*link)->local_port();
    connection_ = std::make_unique<mavlink::Connection>(std::move(*link), 1, 1);
    vehicle_ = std::make_unique<mavlink::Vehicle>(mavlink::VehicleConfig{}, clock_);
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
          if (const auto* c = std::get_if<mavlink::CommandLong>(&*m)) {
            const float param = c->command == mavlink::cmd::do_set_mode ? c->param2 : c->param1;
            log_.push_back(std::to_string(c->command) + ":" + std::to_string(int(param)));
            if (deny_ && deny_(c->command, param)) {
              mavlink::CommandAck a;
              a.command = c->command;
              a.result = static_cast<uint8_t>(mavlink::MavResult::denied);
              out.emplace_back(a);
              continue;
            }
          }
          vehicle_->handle(*m, (*f)->sysid, out);
        }
        vehicle_->update(out);
      }
      if (!silent_)
        for (const auto& m : out) (void)connection_->send(m);
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }

  mavlink::ScaledClock clock_;
  Deny deny_;
  uint16_t port_ = 0;
  std::unique_ptr<mavlink::Connection> connection_;
  std::unique_ptr<mavlink::Vehicle> vehicle_;
  std::mutex mutex_;
  std::vector<std::string> log_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> silent_{false};
  std::thread thread_;
};

}  // namespace staygo::testing
