#pragma once
// MAVLink routing between several links, as ArduPilot's GCS_MAVLink/MAVLink_routing.cpp does it
// (and the MAVLink guide's "Routing"): a system with more than one link learns, from every frame
// it receives, on which link each (system, component) is; then
//  - a HEARTBEAT goes on to every other link, except links the sender is known on;
//  - a message without a target, or with target_system 0, goes on to every other link on which
//    someone has been seen (and is processed locally);
//  - a message for another system goes to the links where that system was seen;
//  - a message for this system and another component goes to the links where that component was
//    seen, and is processed locally only when nobody answers to it elsewhere;
//  - a message for this system and component (or any component) is processed locally.
// Routes are kept for the first kMaxRoutes (system, component, link) triples, as ArduPilot's
// table of MAVLINK_MAX_ROUTES. A message this codec cannot decode is not forwarded (it cannot be
// checked, see codec.hpp).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "mavlink/messages.hpp"

namespace staygo::mavlink {

// A message's target_system and target_component fields (nullopt: it has no such field).
struct Targets {
  std::optional<uint8_t> system;
  std::optional<uint8_t> component;
};
Targets targets_of(const Message& message);

class RoutingTable {
 public:
  static constexpr std::size_t kMaxRoutes = 20;
  RoutingTable(uint8_t own_sysid, uint8_t own_compid) : sysid_(own_sysid), compid_(own_compid) {}

  struct Routed {
    bool process_locally = false;
    std::vector<std::size_t> forward_to;  // other links, each once
  };
  // A frame from (sysid, compid) arrived on link `in_link` of `link_count`: learns the route,
  // says where it goes on and whether it is for this system's own component.
  Routed route(std::size_t in_link, std::size_t link_count, uint8_t sysid, uint8_t compid,
               const Message& message);
  // Where a message this component sends goes: to the links its target was seen on (every
  // link when the target was never seen), a broadcast to every link.
  std::vector<std::size_t> links_for(const Message& message, std::size_t link_count) const;
  // Whether (sysid, compid) has been seen on `link`.
  bool seen(uint8_t sysid, uint8_t compid, std::size_t link) const;

 private:
  struct Route {
    uint8_t sysid = 0;
    uint8_t compid = 0;
    std::size_t link = 0;
  };
  void learn(std::size_t link, uint8_t sysid, uint8_t compid);

  uint8_t sysid_, compid_;
  std::vector<Route> routes_;
};

}  // namespace staygo::mavlink
