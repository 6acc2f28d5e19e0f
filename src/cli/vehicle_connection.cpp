#include "cli/vehicle_connection.hpp"

#include <fmt/format.h>

#include "cli/command.hpp"
#include "flight/ardupilot_params.hpp"
#include "vehicle/emulated_link.hpp"

namespace staygo::cli {

Status check_connect(const std::string& url) {
  if (url == kEmulatorUrl) return Ok{};
  auto endpoint = mavlink::parse_endpoint(url);
  if (!endpoint) return Error{ErrorCode::invalid_input, "--connect " + endpoint.error().message};
  return Ok{};
}

Expected<VehicleSession> connect_vehicle(const std::string& url, std::optional<uint8_t> sysid,
                                         uint8_t compid, executor::LinkOptions options,
                                         const flight::FlightParams& params,
                                         const executor::Logger& log) {
  VehicleSession session;
  // Until the vehicle's HEARTBEAT gives its system id nothing is sent (VehicleLink::pump).
  options.sysid_of_vehicle = !sysid.has_value();
  const uint8_t own_sysid = sysid.value_or(255);
  const Clock* clock = &steady_clock();
  if (url == kEmulatorUrl) {
    vehicle::VehicleConfig config;
    config.params = params;
    auto emulated = std::make_unique<vehicle::EmulatedLink>(config);
    clock = &emulated->clock();
    session.connection =
        std::make_unique<mavlink::Connection>(std::move(emulated), own_sysid, compid);
  } else {
    auto endpoint = mavlink::parse_endpoint(url);
    if (!endpoint) return Error{ErrorCode::invalid_input, "--connect " + endpoint.error().message};
    auto link = mavlink::open_link(*endpoint, mavlink::LinkMode::connect);
    if (!link) return link.error();
    session.connection = std::make_unique<mavlink::Connection>(std::move(*link), own_sysid, compid);
  }
  session.link = std::make_unique<executor::VehicleLink>(*session.connection, options, log, *clock);
  log(fmt::format("waiting up to {:g} s for the vehicle's HEARTBEAT on {}",
                  options.connect_timeout_s, session.connection->link().describe()));
  if (auto s = session.link->wait_heartbeat(); !s) return s.error();
  return session;
}

Expected<executor::FileParams> load_file_params(const std::string& path,
                                                const flight::FlightParams& base) {
  executor::FileParams file{base, path, {}};
  if (path.empty()) return file;
  auto parsed = flight::load_param_file_lines(path, base);
  if (!parsed) return parsed.error();
  file.params = parsed->file.params;
  file.lines = parsed->lines;
  return file;
}

Status check_params_from(const std::string& params_from, const std::string& params_file) {
  auto from = executor::parse_params_from(params_from);
  if (!from) return from.error();
  if (*from == executor::ParamsFrom::file && params_file.empty())
    return Error{ErrorCode::invalid_input,
                 "--params-from file: give the parameter file with --params"};
  return Ok{};
}

int read_vehicle_flight_params(executor::VehicleLink& link, flight::Profile profile,
                               const executor::FileParams& file, const std::string& params_from,
                               const executor::Logger& log, executor::VehicleFlightParams& out) {
  if (auto checked = check_params_from(params_from, file.path); !checked)
    return input_error(checked.error().message);
  const auto from = executor::parse_params_from(params_from);
  auto read = executor::read_flight_params(link, profile, file, *from);
  if (!read) {
    if (read.error().code == ErrorCode::invalid_input) return input_error(read.error().message);
    log(read.error().message);
    return 1;
  }
  out = std::move(*read);
  for (const auto& warning : out.warnings) log("warning: " + warning);
  log("flight parameters: " + executor::describe(out.used));
  return 0;
}

}  // namespace staygo::cli
