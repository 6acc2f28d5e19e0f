#pragma once
// --connect of fly and calibrate: a MAVLink link in real time (tcp:, udp:, serial:), or
// `emulator`: the built-in emulated ArduCopter (the one `staygo vehicle` serves) behind an
// in-memory link in simulated time, which rehearses the whole MAVLink path as fast as the CPU
// allows and gives the same timeline however loaded the machine is.
#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>

#include "cli/link_settings.hpp"
#include "core/expected.hpp"
#include "executor/vehicle_link.hpp"
#include "executor/vehicle_params.hpp"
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
// parameters). staygo is component `compid` of the vehicle's system (or of system `sysid` when
// given). A failure is an error to log (exit status 1).
Expected<VehicleSession> connect_vehicle(const std::string& url, std::optional<uint8_t> sysid,
                                         uint8_t compid, executor::LinkOptions options,
                                         const flight::FlightParams& params,
                                         const executor::Logger& log);

// --params over `base`, with the line of each parameter it sets (an empty path: `base` alone).
// Errors name the file and line (for input_error).
Expected<executor::FileParams> load_file_params(const std::string& path,
                                                const flight::FlightParams& base);

// The --params-from value, checked with the --params file (`file` needs one).
Status check_params_from(const std::string& params_from, const std::string& params_file);

// Reads the vehicle's flight parameters for `profile` and resolves them against `file` (see
// executor/vehicle_params.hpp), logging what was read and every warning. Returns the exit
// status on failure (2: refused, a disagreement or a value out of range; 1: the vehicle did
// not answer or the link failed), 0 with `out` filled.
int read_vehicle_flight_params(executor::VehicleLink& link, flight::Profile profile,
                               const executor::FileParams& file, const std::string& params_from,
                               const executor::Logger& log, executor::VehicleFlightParams& out);

}  // namespace staygo::cli
