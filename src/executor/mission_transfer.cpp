#include "executor/mission_transfer.hpp"

#include <fmt/format.h>

#include <optional>
#include <string>
#include <utility>

namespace staygo::executor {

namespace ml = staygo::mavlink;

namespace {

// Sends one message and waits for its answer, resending it on every timeout: `answer` looks at
// each mission message from the vehicle and returns true once the one awaited has come (or
// sets `failed` for an error). Ok, or the error after options.retries resends.
class Exchange {
 public:
  Exchange(VehicleLink& link, const MissionTransferOptions& options, std::string operation)
      : link_(link), options_(options), operation_(std::move(operation)) {}

  template <class Answer>
  Status run(const ml::Message& request, double timeout_s, const std::string& awaited,
             Answer&& answer) {
    for (int sent = 0; sent <= options_.retries; ++sent) {
      if (auto s = link_.send_message(request); !s) return prefixed(s.error());
      const double deadline = link_.local_now_s() + timeout_s;
      while (link_.local_now_s() <= deadline) {
        while (auto m = link_.take_mission_message()) {
          if (const auto* a = std::get_if<ml::MissionAck>(&*m);
              a && a->mission_type == ml::kMissionTypeMission &&
              a->type != static_cast<uint8_t>(ml::MissionResult::accepted)) {
            return Error{ErrorCode::vehicle_refused,
                         fmt::format("{} refused by the vehicle: {} ({})", operation_,
                                     ml::mission_result_name(a->type), awaited)};
          }
          if (answer(*m)) return Ok{};
        }
        if (auto s = link_.pump(2); !s) return prefixed(s.error());
      }
    }
    return Error{ErrorCode::link_timeout,
                 fmt::format("{}: no {} from the vehicle within {:g} s, sent {} times", operation_,
                             awaited, timeout_s, options_.retries + 1)};
  }

 private:
  Error prefixed(const Error& e) const { return e.prefixed(operation_); }

  VehicleLink& link_;
  const MissionTransferOptions& options_;
  std::string operation_;
};

}  // namespace

Status upload_mission(VehicleLink& link, std::vector<ml::MissionItemInt> items,
                      const MissionTransferOptions& options) {
  if (items.size() > 65535)
    return Error{ErrorCode::invalid_input,
                 fmt::format("mission upload: {} items, at most 65535", items.size())};
  const auto count = static_cast<uint16_t>(items.size());
  for (uint16_t i = 0; i < count; ++i) {
    items[i].target_system = link.target_system();
    items[i].target_component = link.target_component();
    items[i].seq = i;
    items[i].mission_type = ml::kMissionTypeMission;
  }
  link.clear_mission_messages();
  Exchange exchange(link, options, "mission upload");
  ml::MissionCount c;
  c.target_system = link.target_system();
  c.target_component = link.target_component();
  c.count = count;
  // What the vehicle asks for next: each MISSION_ITEM_INT is the answer to the request before
  // it and itself awaits the next request (or, after the last, the ACK).
  std::optional<uint16_t> asked;
  bool done = false;
  const auto on_message = [&](const ml::Message& m) {
    uint16_t seq = 0;
    if (const auto* r = std::get_if<ml::MissionRequestInt>(&m)) {
      if (r->mission_type != ml::kMissionTypeMission) return false;
      seq = r->seq;
    } else if (const auto* r0 = std::get_if<ml::MissionRequest>(&m)) {
      if (r0->mission_type != ml::kMissionTypeMission) return false;
      seq = r0->seq;
    } else if (const auto* a = std::get_if<ml::MissionAck>(&m)) {
      // ACCEPTED (errors are refused by Exchange): complete once every item has been asked for.
      if (a->mission_type != ml::kMissionTypeMission) return false;
      if (count == 0 || (asked && *asked + 1 == count)) {
        done = true;
        return true;
      }
      return false;
    } else {
      return false;
    }
    if (seq >= count) return false;
    asked = seq;
    return true;
  };
  if (auto s = exchange.run(
          c, options.reply_timeout_s,
          count == 0 ? std::string("MISSION_ACK") : std::string("MISSION_REQUEST_INT for item 0"),
          on_message);
      !s)
    return s;
  while (!done) {
    const uint16_t seq = *asked;
    const std::string awaited =
        seq + 1 == count ? fmt::format("MISSION_ACK after the last item ({} of {})", seq, count)
                         : fmt::format("MISSION_REQUEST_INT for item {} of {}", seq + 1, count);
    // Another request for the same item (the vehicle's retry) is answered by resending it.
    if (auto s = exchange.run(items[seq], options.reply_timeout_s, awaited,
                              [&](const ml::Message& m) {
                                const std::optional<uint16_t> before = asked;
                                if (!on_message(m)) return false;
                                if (done || *asked != *before) return true;
                                (void)link.send_message(items[seq]);  // asked again: resend
                                return false;
                              });
        !s)
      return s;
  }
  return Ok{};
}

Expected<std::vector<ml::MissionItemInt>> download_mission(VehicleLink& link,
                                                           const MissionTransferOptions& options) {
  link.clear_mission_messages();
  Exchange exchange(link, options, "mission download");
  ml::MissionRequestList list;
  list.target_system = link.target_system();
  list.target_component = link.target_component();
  uint16_t count = 0;
  if (auto s = exchange.run(list, options.reply_timeout_s, "MISSION_COUNT",
                            [&](const ml::Message& m) {
                              const auto* c = std::get_if<ml::MissionCount>(&m);
                              if (!c || c->mission_type != ml::kMissionTypeMission) return false;
                              count = c->count;
                              return true;
                            });
      !s)
    return s.error();
  std::vector<ml::MissionItemInt> items;
  items.reserve(count);
  for (uint16_t seq = 0; seq < count; ++seq) {
    ml::MissionRequestInt r;
    r.target_system = link.target_system();
    r.target_component = link.target_component();
    r.seq = seq;
    // An item out of sequence is dropped; the one asked for is asked again.
    if (auto s = exchange.run(
            r, options.item_timeout_s, fmt::format("MISSION_ITEM_INT {} of {}", seq, count),
            [&](const ml::Message& m) {
              const auto* it = std::get_if<ml::MissionItemInt>(&m);
              if (!it || it->seq != seq || it->mission_type != ml::kMissionTypeMission)
                return false;
              items.push_back(*it);
              return true;
            });
        !s)
      return s.error();
  }
  ml::MissionAck ack;
  ack.target_system = link.target_system();
  ack.target_component = link.target_component();
  ack.type = static_cast<uint8_t>(ml::MissionResult::accepted);
  if (auto s = link.send_message(ack); !s) return s.error().prefixed("mission download");
  return items;
}

Expected<double> set_mission_current(VehicleLink& link, uint16_t seq) {
  return link.command(ml::cmd::do_set_mission_current, {static_cast<float>(seq), 0, 0, 0, 0, 0, 0});
}

}  // namespace staygo::executor
