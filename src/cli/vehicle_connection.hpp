#pragma once
// --connect of fly and calibrate: a MAVLink link in real time (tcp:, udp:, serial:), or
// `emulator`: the built-in emulated ArduCopter (the one `staygo vehicle` serves) behind an
// in-memory link in simulated time, which rehearses the whole MAVLink path as fast as the CPU
// allows and gives the same timeline however loaded the machine is.
#include <memory>
#include <string>

#include "core/expected.hpp"
#include "executor/vehicle_link.hpp"
#include "flight/params.hpp"
#include "mavlink/transport.hpp"

namespace staygo::cli {

inline constexpr const char* kEmulatorUrl = "emulator";

// The --connect value is usable (an error says why not, for input_error).
Status check_connect(const std::string& url);

struct VehicleSession {
  std::unique_ptr<mavlink::Connection> connection;
  std::unique_ptr<executor::VehicleLink> link;
};

// Opens the link and waits for the vehicle's first HEARTBEAT (`params`: the emulator's flight
// parameters). A failure is an error to log (exit status 1).
Expected<VehicleSession> connect_vehicle(const std::string& url, uint8_t sysid,
                                         const executor::LinkOptions& options,
                                         const flight::FlightParams& params,
                                         const executor::Logger& log);

}  // namespace staygo::cli
