#include "mavlink/routing.hpp"

#include <algorithm>
#include <variant>

namespace staygo::mavlink {

Targets targets_of(const Message& message) {
  return std::visit(
      [](const auto& m) {
        Targets t;
        if constexpr (requires { m.target_system; }) t.system = m.target_system;
        if constexpr (requires { m.target_component; }) t.component = m.target_component;
        return t;
      },
      message);
}

bool RoutingTable::seen(uint8_t sysid, uint8_t compid, std::size_t link) const {
  return std::any_of(routes_.begin(), routes_.end(), [&](const Route& r) {
    return r.sysid == sysid && r.compid == compid && r.link == link;
  });
}

void RoutingTable::learn(std::size_t link, uint8_t sysid, uint8_t compid) {
  if (sysid == 0 || seen(sysid, compid, link) || routes_.size() >= kMaxRoutes) return;
  routes_.push_back({sysid, compid, link});
}

RoutingTable::Routed RoutingTable::route(std::size_t in_link, std::size_t link_count, uint8_t sysid,
                                         uint8_t compid, const Message& message) {
  Routed out;
  const auto add = [&](std::size_t link) {
    if (link == in_link || link >= link_count) return;
    if (std::find(out.forward_to.begin(), out.forward_to.end(), link) == out.forward_to.end())
      out.forward_to.push_back(link);
  };
  if (sysid == sysid_ && compid == compid_) {  // our own frame looped back: never forwarded
    out.process_locally = true;
    return out;
  }
  learn(in_link, sysid, compid);
  if (std::holds_alternative<Heartbeat>(message)) {
    // Every other link hears it, except the links the sender is on: so each side learns the
    // other's routes.
    for (std::size_t link = 0; link < link_count; ++link)
      if (!seen(sysid, compid, link)) add(link);
    out.process_locally = true;
    return out;
  }
  const Targets t = targets_of(message);
  const bool any_system = !t.system || *t.system == 0;
  const bool any_component = !t.component || *t.component == 0;
  const bool our_system = any_system || *t.system == sysid_;
  out.process_locally = our_system && (any_component || *t.component == compid_);
  if (out.process_locally && !any_system && !any_component) return out;  // ours alone
  for (const Route& r : routes_) {
    const bool wanted = any_system || (*t.system == r.sysid &&
                                       (any_component || *t.component == r.compid || !our_system));
    if (wanted) add(r.link);
  }
  // For this system, but a component nobody has seen: this one answers (ArduPilot's rule 1e).
  if (out.forward_to.empty() && our_system) out.process_locally = true;
  return out;
}

std::vector<std::size_t> RoutingTable::links_for(const Message& message,
                                                 std::size_t link_count) const {
  std::vector<std::size_t> out;
  const Targets t = targets_of(message);
  if (t.system && *t.system != 0) {
    const bool any_component = !t.component || *t.component == 0;
    for (const Route& r : routes_)
      if (r.sysid == *t.system && r.link < link_count &&
          (any_component || *t.component == r.compid) &&
          std::find(out.begin(), out.end(), r.link) == out.end())
        out.push_back(r.link);
  }
  if (out.empty())
    for (std::size_t link = 0; link < link_count; ++link) out.push_back(link);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace staygo::mavlink
