// staygo calibrate: flies the paper's V1 manoeuvres on a vehicle over MAVLink and writes the
// calibration table that --calibration reads (kind,leg_m,proc_s,time_s).
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/checks.hpp"
#include "cli/command.hpp"
#include "cli/settings_options.hpp"
#include "cli/settings_registry.hpp"
#include "cli/setup_options.hpp"
#include "cli/vehicle_connection.hpp"
#include "core/output_file.hpp"
#include "core/text.hpp"
#include "executor/calibrate.hpp"
#include "flight/params.hpp"

namespace staygo::cli {
namespace {

struct CalibrateOptions : ParamFileOption {
  std::string connect;
  std::string out = "-";
  std::string legs = "25,50,100";
  std::string procs;  // default by mode: kGuidedProcs / kAutoProcs
  std::string mode = "guided";
  LinkSettings link;
  std::shared_ptr<CommandSettings> settings;
};

Expected<std::vector<double>> parse_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  for (auto field : split_csv(text)) {
    const auto v = parse_double(trim(field));
    // Bounds: a leg within the mission radius, a procT under a day.
    if (!v || !(*v > 0) || *v > 1e5)
      return Error{ErrorCode::invalid_input, fmt::format("{}: '{}' is not a number in (0, 100000]",
                                                         option, quote_value(field))};
    if (out.size() >= 100)
      return Error{ErrorCode::invalid_input, fmt::format("{}: more than 100 values", option)};
    out.push_back(*v);
  }
  if (out.empty()) return Error{ErrorCode::invalid_input, fmt::format("{}: empty list", option)};
  return out;
}

// The SITL tables' procT: every 2 s in GUIDED, 4 / 8 / 12 s in AUTO (config/calibration).
constexpr const char* kGuidedProcs = "2,4,6,8,10,12,14";
constexpr const char* kAutoProcs = "4,8,12";

int run_calibrate(const CalibrateOptions& o) {
  executor::CalibrationPlan plan;
  auto mode = executor::parse_flight_mode(o.mode);
  if (!mode) return input_error(mode.error().message);
  plan.mode = *mode;
  const bool auto_mode = *mode == executor::FlightMode::auto_mission;
  auto legs = parse_list(o.legs, "--legs");
  if (!legs) return input_error(legs.error().message);
  auto procs =
      parse_list(o.procs.empty() ? std::string(auto_mode ? kAutoProcs : kGuidedProcs) : o.procs,
                 "--proc-times");
  if (!procs) return input_error(procs.error().message);
  plan.legs_m = *legs;
  plan.procs_s = *procs;
  auto file = load_file_params(o.params_file, flight::FlightParams{});
  if (!file) return input_error(file.error().message);
  if (auto from = check_params_from(o.link.params_from, file->path); !from)
    return input_error(from.error().message);
  const flight::FlightParams& params = file->params;
  if (auto c = check_connect(o.connect); !c) return input_error(c.error().message);
  // Before the flights: a folder that cannot take the table fails now, not after them.
  if (o.out != "-") {
    if (auto writable = probe_output_file(o.out); !writable) {
      return output_error(writable.error().message);
    }
  }
  const executor::Logger log = [](const std::string& line) {
    fmt::print(stderr, "staygo calibrate: {}\n", line);
  };
  auto session = connect_vehicle(o.connect, o.link.own_sysid(), o.link.own_component_id(),
                                 o.link.link_options(), params, log);
  if (!session) {
    log(session.error().message);
    return 1;
  }
  executor::VehicleLink& vehicle = *session->link;
  // The vehicle's own parameters, read and checked as `fly` does: the table is measured at
  // them (the log names them), and a --params that disagrees is refused before takeoff.
  executor::VehicleFlightParams read;
  const auto profile = auto_mode ? flight::Profile::auto_mission : flight::Profile::guided;
  if (int rc = read_vehicle_flight_params(vehicle, profile, *file, o.link.params_from, log, read))
    return rc;
  auto options = executor::ExecutorOptions::from(params);
  options.telemetry_hz = o.link.telemetry_rate_hz;
  auto rows = executor::calibrate(vehicle, options, plan, log);
  if (!rows) return 1;
  std::ostringstream csv;
  executor::write_calibration_csv(csv, *rows);
  return write_output(o.out, csv.str());
}

const Registration registration{
    "calibrate", "Fly the V1 manoeuvres on a vehicle over MAVLink and write a calibration table",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<CalibrateOptions>();
      app.add_option("--connect", o->connect,
                     "Vehicle link: tcp:HOST:PORT, udp:HOST:PORT, serial:/dev/ttyX:BAUD, or "
                     "'emulator' (the built-in emulated ArduCopter, in simulated time)")
          ->required();
      app.add_option("--out", o->out, "Calibration CSV to write ('-': stdout)")
          ->capture_default_str();
      app.add_option("--legs", o->legs, "Leg lengths to time, m (comma-separated)")
          ->capture_default_str();
      app.add_option("--proc-times", o->procs,
                     "procT values for the penalty on a 50 m leg, s (comma-separated; default "
                     "2,4,...,14 in GUIDED, 4,8,12 in AUTO)");
      app.add_option("--mode", o->mode,
                     "guided: GUIDED position targets; auto: the legs and aborts flown as an "
                     "uploaded AUTO mission (mode AUTO, aborts by DO_SET_MISSION_CURRENT), "
                     "procT counted from the AUTO command as in a mission, at the vehicle's "
                     "WPNAV_SPEED (src/executor/README.md)")
          ->capture_default_str();
      o->settings = std::make_shared<CommandSettings>("calibrate", settings_registry());
      o->settings->bind("flight", params_file_settings(), static_cast<ParamFileOption&>(*o));
      o->settings->bind("fly", link_settings(), o->link);
      o->settings->add_to(app);
      return [o] { return run_calibrate(*o); };
    },
    86};

}  // namespace
}  // namespace staygo::cli
