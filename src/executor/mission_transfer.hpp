#pragma once
// The MAVLink mission protocol, the GCS side (mavlink.io "Mission Protocol"): upload a mission
// to the vehicle and download the one it holds, over a VehicleLink.
//
//   upload:   MISSION_COUNT -> (MISSION_REQUEST_INT k -> MISSION_ITEM_INT k)* -> MISSION_ACK
//   download: MISSION_REQUEST_LIST -> MISSION_COUNT -> (MISSION_REQUEST_INT k ->
//             MISSION_ITEM_INT k)* -> our MISSION_ACK ACCEPTED
//
// Timeouts and retries are the protocol's recommended ones: 1.5 s for a reply (a request, the
// count, the final ACK), 250 ms for an item during a download, each message resent at most 5
// times. A legacy MISSION_REQUEST is answered with MISSION_ITEM_INT, as the protocol says. An
// item asked for again (the vehicle's own retry) is sent again. Errors, each a value a caller
// can branch on:
//   - a MISSION_ACK with an error (NO_SPACE, UNSUPPORTED, DENIED, ...): ErrorCode::vehicle_refused,
//     naming the MAV_MISSION_RESULT and the item;
//   - no reply after the retries: ErrorCode::link_timeout, naming what was not answered;
//   - the link lost meanwhile (no HEARTBEAT): ErrorCode::link_lost.
// Times are the link's local clock (simulated for the built-in emulator).
#include <vector>

#include "core/expected.hpp"
#include "executor/vehicle_link.hpp"
#include "mavlink/messages.hpp"

namespace staygo::executor {

struct MissionTransferOptions {
  double reply_timeout_s = 1.5;  // MISSION_COUNT / MISSION_REQUEST_LIST / an item uploaded
  double item_timeout_s = 0.25;  // an item asked for during a download
  int retries = 5;               // resends of one message before giving up
};

// Uploads `items` (seq 0 is home on ArduPilot; seq is set from the position in the vector,
// the target from the link). Ok once the vehicle's MISSION_ACK says ACCEPTED.
Status upload_mission(VehicleLink& link, std::vector<mavlink::MissionItemInt> items,
                      const MissionTransferOptions& options = {});
// Downloads the vehicle's mission, item 0 (home on ArduPilot) first.
Expected<std::vector<mavlink::MissionItemInt>> download_mission(
    VehicleLink& link, const MissionTransferOptions& options = {});

// MAV_CMD_DO_SET_MISSION_CURRENT (param1 = seq), acknowledged; the vehicle time it was sent.
Expected<double> set_mission_current(VehicleLink& link, uint16_t seq);

}  // namespace staygo::executor
