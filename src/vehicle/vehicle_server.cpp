// VehicleServer: the vehicle on one or more links, routed as ArduPilot routes them.
#include "vehicle/emulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace staygo::vehicle {

using namespace staygo::mavlink;  // NOLINT(google-build-using-namespace): the emulator speaks it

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

}  // namespace staygo::vehicle
