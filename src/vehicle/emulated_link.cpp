#include "vehicle/emulated_link.hpp"

#include <algorithm>

#include "flight/motion.hpp"

namespace staygo::vehicle {

using namespace staygo::mavlink;  // NOLINT(google-build-using-namespace)

EmulatedLink::EmulatedLink(const VehicleConfig& config)
    : config_(config), vehicle_(config_, clock_) {}

void EmulatedLink::from_gcs(const Message& message, uint8_t sysid, uint8_t compid,
                            std::vector<Message>& replies) {
  vehicle_.handle(message, sysid, compid, replies);
}

void EmulatedLink::send_to_gcs(const std::vector<Message>& messages) {
  for (const Message& m : messages) {
    if (!reaches_gcs(m)) continue;
    const auto bytes = encode(m, config_.sysid, config_.compid, seq_++);
    to_gcs_.insert(to_gcs_.end(), bytes.begin(), bytes.end());
  }
}

Status EmulatedLink::write(std::span<const uint8_t> bytes) {
  parser_.feed(bytes);
  std::vector<Message> replies;
  while (auto frame = parser_.next())
    if (auto m = decode(*frame)) from_gcs(*m, frame->sysid, frame->compid, replies);
  send_to_gcs(replies);
  return Ok{};
}

Expected<size_t> EmulatedLink::read(std::span<uint8_t> buffer, int timeout_ms) {
  const double until = clock_.now_s() + (timeout_ms > 0 ? timeout_ms * 1e-3 : kPollS);
  // Wait as a socket would, but in simulated time: step the vehicle until it says something.
  while (to_gcs_.empty()) {
    const double step = std::min(until - clock_.now_s(), flight::kLoopDt_s);
    if (step <= 0) break;
    clock_.advance(step);
    std::vector<Message> out;
    vehicle_.update(out);
    send_to_gcs(out);
  }
  const size_t n = std::min(buffer.size(), to_gcs_.size());
  std::copy_n(to_gcs_.begin(), n, buffer.begin());
  to_gcs_.erase(to_gcs_.begin(), to_gcs_.begin() + static_cast<std::ptrdiff_t>(n));
  return n;
}

}  // namespace staygo::vehicle
