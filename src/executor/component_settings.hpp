#pragma once
// staygo as a MAVLink component on the vehicle (fly, calibrate): its component id, declared
// once (core/settings.hpp). Its system id is the vehicle's (VehicleLink takes it from the
// autopilot's HEARTBEAT) unless --sysid says otherwise.
#include "core/settings.hpp"
#include "mavlink/messages.hpp"

namespace staygo::executor {

struct ComponentSettings {
  // MAV_COMP_ID_ONBOARD_COMPUTER: what a companion computer's main program is.
  int component_id = mavlink::component::onboard_computer;
};
const settings::Schema<ComponentSettings>& component_settings();

}  // namespace staygo::executor
