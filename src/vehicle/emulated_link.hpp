#pragma once
// The emulated ArduCopter behind an in-memory link, in simulated time: `staygo fly --connect
// emulator` and the executor's tests. What the GCS writes is handled at once, at the
// simulated time it was written; a read that finds nothing waits by stepping the vehicle
// (ArduCopter's 400 Hz loop) on the link's ManualClock until the vehicle sends something or
// the read's timeout has passed. One thread and no sockets: a mission runs as fast as the CPU
// allows and gives the same result however loaded the machine is. The GCS side reads the
// same clock (VehicleLink's local clock), so its waits and timeouts pass in simulated time.
//
//   auto emulated = std::make_unique<vehicle::EmulatedLink>(vehicle::VehicleConfig{});
//   const Clock& clock = emulated->clock();
//   mavlink::Connection connection(std::move(emulated), 255, 190);
//   executor::VehicleLink link(connection, {}, log, clock);
#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <vector>

#include "core/clock.hpp"
#include "mavlink/codec.hpp"
#include "mavlink/transport.hpp"
#include "vehicle/emulator.hpp"

namespace staygo::vehicle {

class EmulatedLink : public mavlink::Link {
 public:
  explicit EmulatedLink(const VehicleConfig& config);

  Status write(std::span<const uint8_t> bytes) override;
  Expected<size_t> read(std::span<uint8_t> buffer, int timeout_ms) override;
  bool has_peer() const override { return true; }
  std::string describe() const override { return "the emulated vehicle (simulated time)"; }

  const Clock& clock() const { return clock_; }
  const Vehicle& vehicle() const { return vehicle_; }
  // Simulated seconds an empty read without a timeout (a poll) takes: time must pass for a
  // GCS that polls in a loop.
  static constexpr double kPollS = 1e-4;

 protected:
  // One message from the GCS; the vehicle's replies go to `replies` (a test double overrides
  // this to refuse chosen commands).
  virtual void from_gcs(const mavlink::Message& message, uint8_t sysid, uint8_t compid,
                        std::vector<mavlink::Message>& replies);
  // Whether a message from the vehicle reaches the GCS (a test double cuts the link).
  virtual bool reaches_gcs(const mavlink::Message&) { return true; }

 private:
  void send_to_gcs(const std::vector<mavlink::Message>& messages);

  VehicleConfig config_;
  ManualClock clock_;
  Vehicle vehicle_;
  mavlink::Parser parser_;
  std::deque<uint8_t> to_gcs_;
  uint8_t seq_ = 0;
};

}  // namespace staygo::vehicle
