#pragma once
// The emulator's frames (internal to src/vehicle): the flight model moves in ENU (x east, y
// north, z up) around home, MAVLink's LOCAL_NED is x north, y east, z down.
#include <Eigen/Core>

#include <cstdint>

#include "mavlink/messages.hpp"

namespace staygo::vehicle {

inline Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& ned) {
  return {ned.y(), ned.x(), -ned.z()};
}
inline Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& enu) {
  return {enu.y(), enu.x(), -enu.z()};
}
inline bool known_mode(uint32_t m) { return !mavlink::copter_mode_name(m).empty(); }
// COMPONENT_ARM_DISARM's param2 that forces a disarm in flight (ArduPilot's magic number).
inline constexpr float kForceArmDisarm = 21196.0f;

}  // namespace staygo::vehicle
