#pragma once
// The MAVLink link and executor settings of fly and calibrate: [fly] in the settings registry.
#include <string>

#include "core/settings.hpp"
#include "executor/vehicle_link.hpp"

namespace staygo::cli {

// The link and executor settings of fly and calibrate ([fly] in the settings registry),
// declared once for both (link_settings()).
struct LinkSettings {
  int sysid = 255;                 // our MAVLink system id (a GCS: 255)
  double telemetry_rate_hz = 50;   // position telemetry rate requested
  double link_timeout_s = 5;       // without a HEARTBEAT: the link is lost
  double connect_timeout_s = 15;   // for the first HEARTBEAT
  double ack_timeout_s = 1.5;      // for a COMMAND_ACK
  double retry_delay_s = 1.0;      // before the one retry of a refused command
  double param_timeout_s = 1.0;    // for a PARAM_VALUE
  int param_retries = 3;           // PARAM_REQUEST_READ resends
  double process_timeout_s = 600;  // fly: vehicle seconds one --process command may take
  std::string params_from = "check";

  executor::LinkOptions link_options() const;
};
const settings::Schema<LinkSettings>& link_settings();

}  // namespace staygo::cli
