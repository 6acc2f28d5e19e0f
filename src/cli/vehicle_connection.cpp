#include "cli/vehicle_connection.hpp"

#include <fmt/format.h>

#include "vehicle/emulated_link.hpp"

namespace staygo::cli {

Status check_connect(const std::string& url) {
  if (url == kEmulatorUrl) return Ok{};
  auto endpoint = mavlink::parse_endpoint(url);
  if (!endpoint) return Error{"--connect " + endpoint.error().message};
  return Ok{};
}

Expected<VehicleSession> connect_vehicle(const std::string& url, uint8_t sysid,
                                         const executor::LinkOptions& options,
                                         const flight::FlightParams& params,
                                         const executor::Logger& log) {
  VehicleSession session;
  const Clock* clock = &steady_clock();
  if (url == kEmulatorUrl) {
    mavlink::VehicleConfig config;
    config.params = params;
    auto emulated = std::make_unique<mavlink::EmulatedLink>(config);
    clock = &emulated->clock();
    session.connection = std::make_unique<mavlink::Connection>(std::move(emulated), sysid, 190);
  } else {
    auto endpoint = mavlink::parse_endpoint(url);
    if (!endpoint) return Error{"--connect " + endpoint.error().message};
    auto link = mavlink::open_link(*endpoint, mavlink::LinkMode::connect);
    if (!link) return link.error();
    session.connection = std::make_unique<mavlink::Connection>(std::move(*link), sysid, 190);
  }
  session.link = std::make_unique<executor::VehicleLink>(*session.connection, options, log, *clock);
  log(fmt::format("waiting up to {:g} s for the vehicle's HEARTBEAT on {}",
                  options.connect_timeout_s, session.connection->link().describe()));
  if (auto s = session.link->wait_heartbeat(); !s) return s.error();
  return session;
}

}  // namespace staygo::cli
