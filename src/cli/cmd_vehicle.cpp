// staygo vehicle: an emulated ArduCopter on a MAVLink link, for flying missions without SITL.
#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/checks.hpp"
#include "cli/command.hpp"
#include "cli/option_checks.hpp"
#include "core/text.hpp"
#include "flight/ardupilot_params.hpp"
#include "flight/params.hpp"
#include "mavlink/transport.hpp"
#include "vehicle/emulator.hpp"

namespace staygo::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

struct Options {
  std::vector<std::string> listen;  // one link each, as SITL's serial ports
  double speedup = 1.0;
  std::string params_file;
  std::string home = "-35.363262,149.165237";  // ArduPilot SITL's default location (CMAC)
  double home_alt_m = 584.0;
  int sysid = 1;
  std::optional<double> duration_s;  // real seconds; none: until interrupted
};

int run(const Options& o) {
  vehicle::VehicleConfig config;
  // A vehicle as it leaves the factory: ArduCopter's defaults (WPNAV_SPEED 1000 cm/s), a
  // parameter file over them.
  config.params = flight::arducopter_defaults();
  if (!o.params_file.empty()) {
    auto parsed = flight::load_param_file(o.params_file, config.params);
    if (!parsed) return input_error(parsed.error().message);
    config.params = parsed->params;
  }
  const auto fields = split_csv(o.home);
  // Read into plain doubles: GCC 12 at -O1 (the ThreadSanitizer build) warns that an optional
  // read after its check "may be used uninitialized".
  double lat = 0.0;
  double lon = 0.0;
  bool home_ok = false;
  if (fields.size() == 2) {
    const auto parsed_lat = parse_double(trim(fields[0]));
    const auto parsed_lon = parse_double(trim(fields[1]));
    if (parsed_lat && parsed_lon) {
      lat = *parsed_lat;
      lon = *parsed_lon;
      home_ok = lat >= -90 && lat <= 90 && lon >= -180 && lon <= 180;
    }
  }
  if (!home_ok) return input_error(fmt::format("--home {}: expected LAT,LON in degrees", o.home));
  if (o.sysid < 1 || o.sysid > 255) return input_error("--sysid must be 1..255");
  config.home_lat_deg = lat;
  config.home_lon_deg = lon;
  config.home_alt_msl_m = o.home_alt_m;
  config.sysid = static_cast<uint8_t>(o.sysid);

  std::vector<mavlink::Endpoint> endpoints;
  for (const std::string& listen : o.listen) {
    auto endpoint = mavlink::parse_endpoint(listen);
    if (!endpoint) return input_error("--listen " + endpoint.error().message);
    if (endpoint->kind == mavlink::Endpoint::Kind::serial)
      return input_error("--listen: the emulator listens on tcp: or udp:");
    endpoints.push_back(*endpoint);
  }
  std::vector<std::unique_ptr<mavlink::Connection>> connections;
  for (const auto& endpoint : endpoints) {
    auto link = mavlink::open_link(endpoint, mavlink::LinkMode::listen);
    if (!link) {
      fmt::print(stderr, "staygo: {}\n", link.error().message);
      return 1;
    }
    // One line per link, in the order given (a test reads the ephemeral ports from them).
    fmt::print("staygo vehicle: listening on {} (speedup {})\n", (*link)->describe(), o.speedup);
    connections.push_back(
        std::make_unique<mavlink::Connection>(std::move(*link), config.sysid, config.compid));
  }
  std::fflush(stdout);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  SteadyClock clock(o.speedup);
  vehicle::Vehicle vehicle(config, clock);
  std::vector<mavlink::Connection*> links;
  links.reserve(connections.size());
  for (auto& c : connections) links.push_back(c.get());
  vehicle::VehicleServer server(vehicle, links, config.sysid, config.compid);
  while (!g_stop && (!o.duration_s || clock.now_s() / o.speedup < *o.duration_s)) {
    Status s = server.poll(2);
    if (!s) {
      fmt::print(stderr, "staygo: {}\n", s.error().message);
      return 1;
    }
  }
  return 0;
}

Runner setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.add_option("--listen", o->listen,
                 "Link to serve: tcp:HOST:PORT (TCP server) or udp:HOST:PORT (UDP, replies to "
                 "the last sender); PORT 0 picks a free port, printed on start. Repeat it for "
                 "more links (a ground station on one, staygo on another): messages are routed "
                 "between them as ArduPilot routes its links")
      ->required()
      ->take_all()
      ->allow_extra_args(false);
  app.add_option("--speedup", o->speedup, "Simulated seconds per real second")
      ->default_val(1.0)
      ->check(finite_positive(1000, "simulated seconds per second"));
  app.add_option("--params", o->params_file,
                 "ArduPilot parameter file (NAME,VALUE or NAME VALUE) over ArduCopter's defaults "
                 "(WPNAV_SPEED 1000 cm/s, ...): what the vehicle flies with and answers "
                 "PARAM_REQUEST_READ with");
  app.add_option("--home", o->home, "Home position LAT,LON in degrees")->default_val(o->home);
  app.add_option("--home-alt", o->home_alt_m, "Home altitude above mean sea level, m")
      ->default_val(o->home_alt_m)
      ->check(finite_number(-500.0, 9000.0));
  app.add_option("--sysid", o->sysid, "MAVLink system id of the vehicle")
      ->default_val(1)
      ->check(whole_number(1, 255));
  app.add_option("--duration", o->duration_s,
                 "Stop after this many real seconds (default: run until interrupted)")
      ->check(finite_positive());
  return [o] { return run(*o); };
}

const Registration reg{"vehicle",
                       "Emulate an ArduCopter over MAVLink (GUIDED and AUTO missions, mission and "
                       "parameter protocols)",
                       setup, 80};

}  // namespace
}  // namespace staygo::cli
