#pragma once
// The MAVLink link and executor settings of fly and calibrate: [fly] in the settings registry.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/settings.hpp"
#include "executor/vehicle_link.hpp"
#include "mavlink/messages.hpp"

namespace staygo::cli {

// The link and executor settings of fly and calibrate ([fly] in the settings registry),
// declared once for both (link_settings()).
struct LinkSettings {
  int sysid = 0;  // our MAVLink system id; 0: the vehicle's (a component on board)
  int component_id = mavlink::component::onboard_computer;
  double telemetry_rate_hz = 50;   // position telemetry rate requested
  double link_timeout_s = 5;       // without a HEARTBEAT: the link is lost
  double connect_timeout_s = 15;   // for the first HEARTBEAT
  double ack_timeout_s = 1.5;      // for a COMMAND_ACK
  double retry_delay_s = 1.0;      // before the one retry of a refused command
  double param_timeout_s = 1.0;    // for a PARAM_VALUE
  int param_retries = 3;           // PARAM_REQUEST_READ resends
  double process_timeout_s = 600;  // fly: vehicle seconds one --process command may take
  std::string params_from = "check";
  // fly --mode auto without --plan: the operator's mission items that are POIs (empty: its
  // waypoints with a hold; executor/operator_mission.hpp).
  std::vector<int> pois;

  executor::LinkOptions link_options() const;
  // The ids the link takes: no system id means the vehicle's (from its HEARTBEAT).
  std::optional<std::uint8_t> own_sysid() const;
  std::uint8_t own_component_id() const { return static_cast<std::uint8_t>(component_id); }
};
const settings::Schema<LinkSettings>& link_settings();

}  // namespace staygo::cli
