#include "flight/params.hpp"

#include <fmt/core.h>

#include <array>
#include <istream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "core/input_file.hpp"
#include "core/text.hpp"
#include "flight/ardupilot_params.hpp"
#include "flight/flight_model.hpp"

namespace staygo::flight {
namespace {

// One parameter: its ArduPilot (or STAYGO_) name, where it goes, the factor from the file's
// unit to SI, and ArduPilot's documented @Range in the file's unit.
struct ParamSpec {
  const char* name;
  double FlightParams::*field;
  double to_si;
  double min;
  double max;
  const char* unit;
  const char* description;
};

// The ArduPilot parameters among them, which `staygo fly` reads from the vehicle, with
// ArduCopter's own defaults (the firmware's, not the paper's), each checked in ArduPilot's
// source (libraries/AC_WPNav/AC_WPNav.cpp and .h, libraries/AC_AttitudeControl/
// AC_PosControl.cpp and .h, AC_AttitudeControl.cpp, ArduCopter/Parameters.cpp and config.h;
// ArduPilot 4.5-4.6 names, which the SITL build of config/calibration answers):
//  WPNAV_SPEED 1000 cm/s (WPNAV_WP_SPEED), WPNAV_ACCEL 250 cm/s/s (WPNAV_ACCELERATION),
//  WPNAV_JERK 1 m/s/s/s, WPNAV_SPEED_UP 250 cm/s, WPNAV_SPEED_DN 150 cm/s, WPNAV_ACCEL_Z
//  100 cm/s/s (WPNAV_WP_ACCEL_Z_DEFAULT), WPNAV_RADIUS 200 cm; PSC_JERK_XY 5 and PSC_JERK_Z 5
//  m/s/s/s (POSCONTROL_JERK_XY/_Z), PSC_POSXY_P 1, PSC_VELXY_P 2, PSC_VELXY_I 1, PSC_POSZ_P 1,
//  PSC_VELZ_P 5 (the Copter gains of AC_PosControl.cpp); ATC_INPUT_TC 0.15 s
//  (AC_ATTITUDE_CONTROL_INPUT_TC_DEFAULT for Copter); LAND_SPEED 50 cm/s and LAND_ALT_LOW
//  1000 cm (ArduCopter, both AP_Int16). Only WPNAV_SPEED differs from the paper's vehicle.
struct VehicleSpec {
  const char* name;
  double arducopter_default;  // in the parameter's unit
  bool integer;               // AP_Int16 on ArduCopter (the rest are AP_Float)
  bool guided;                // used by the GUIDED profile (AUTO uses every one)
};

constexpr std::array kVehicleSpecs{
    VehicleSpec{"WPNAV_SPEED", 1000, false, true},
    VehicleSpec{"WPNAV_ACCEL", 250, false, true},
    VehicleSpec{"WPNAV_JERK", 1, false, false},
    VehicleSpec{"PSC_JERK_XY", 5, false, true},
    VehicleSpec{"WPNAV_SPEED_UP", 250, false, true},
    VehicleSpec{"WPNAV_SPEED_DN", 150, false, true},
    VehicleSpec{"WPNAV_ACCEL_Z", 100, false, true},
    VehicleSpec{"PSC_JERK_Z", 5, false, true},
    VehicleSpec{"WPNAV_RADIUS", 200, false, false},
    VehicleSpec{"LAND_SPEED", 50, true, true},
    VehicleSpec{"LAND_ALT_LOW", 1000, true, true},
    VehicleSpec{"PSC_POSXY_P", 1, false, true},
    VehicleSpec{"PSC_VELXY_P", 2, false, true},
    VehicleSpec{"PSC_VELXY_I", 1, false, true},
    VehicleSpec{"PSC_POSZ_P", 1, false, true},
    VehicleSpec{"PSC_VELZ_P", 5, false, true},
    VehicleSpec{"ATC_INPUT_TC", 0.15, false, false},
};

constexpr std::array kSpecs{
    ParamSpec{"WPNAV_SPEED", &FlightParams::wpnav_speed_mps, 0.01, 10, 2000, "cm/s",
              "horizontal speed between waypoints"},
    ParamSpec{"WPNAV_ACCEL", &FlightParams::wpnav_accel_mps2, 0.01, 50, 500, "cm/s/s",
              "horizontal acceleration"},
    ParamSpec{"WPNAV_JERK", &FlightParams::wpnav_jerk_mps3, 1.0, 1, 20, "m/s/s/s",
              "AUTO S-curve jerk"},
    ParamSpec{"PSC_JERK_XY", &FlightParams::psc_jerk_xy_mps3, 1.0, 1, 20, "m/s/s/s",
              "GUIDED position controller horizontal jerk"},
    ParamSpec{"WPNAV_SPEED_UP", &FlightParams::wpnav_speed_up_mps, 0.01, 10, 1000, "cm/s",
              "climb speed"},
    ParamSpec{"WPNAV_SPEED_DN", &FlightParams::wpnav_speed_dn_mps, 0.01, 10, 500, "cm/s",
              "descent speed"},
    ParamSpec{"WPNAV_ACCEL_Z", &FlightParams::wpnav_accel_z_mps2, 0.01, 50, 500, "cm/s/s",
              "vertical acceleration"},
    ParamSpec{"PSC_JERK_Z", &FlightParams::psc_jerk_z_mps3, 1.0, 5, 50, "m/s/s/s",
              "position controller vertical jerk"},
    ParamSpec{"WPNAV_RADIUS", &FlightParams::wpnav_radius_m, 0.01, 5, 1000, "cm",
              "AUTO: a waypoint counts as reached within this distance"},
    ParamSpec{"LAND_SPEED", &FlightParams::land_speed_mps, 0.01, 30, 200, "cm/s",
              "final descent speed when landing"},
    ParamSpec{"LAND_ALT_LOW", &FlightParams::land_alt_low_m, 0.01, 100, 10000, "cm",
              "altitude where the final descent starts"},
    ParamSpec{"PSC_POSXY_P", &FlightParams::psc_posxy_p, 1.0, 0.5, 2.0, "1/s",
              "horizontal position gain"},
    ParamSpec{"PSC_VELXY_P", &FlightParams::psc_velxy_p, 1.0, 0.1, 6.0, "1/s",
              "horizontal velocity gain"},
    ParamSpec{"PSC_VELXY_I", &FlightParams::psc_velxy_i, 1.0, 0.02, 1.0, "1/s/s",
              "horizontal velocity integral gain"},
    ParamSpec{"PSC_POSZ_P", &FlightParams::psc_posz_p, 1.0, 1.0, 3.0, "1/s",
              "vertical position gain"},
    ParamSpec{"PSC_VELZ_P", &FlightParams::psc_velz_p, 1.0, 1.0, 8.0, "1/s",
              "vertical velocity gain"},
    ParamSpec{"ATC_INPUT_TC", &FlightParams::atc_input_tc_s, 1.0, 0.0, 1.0, "s",
              "attitude input time constant"},
    // staygo's own settings (SI units already).
    ParamSpec{"STAYGO_MISSION_ALT", &FlightParams::mission_alt_m, 1.0, 1.0, 1000.0, "m",
              "mission altitude above home"},
    ParamSpec{"STAYGO_ARRIVAL_RADIUS", &FlightParams::arrival_radius_m, 1.0, 0.05, 100.0, "m",
              "a POI is reached within this distance"},
    ParamSpec{"STAYGO_ARRIVAL_SPEED", &FlightParams::arrival_speed_mps, 1.0, 0.01, 10.0, "m/s",
              "and below this speed"},
    ParamSpec{"STAYGO_ACCEL_TC", &FlightParams::accel_tc_s, 1.0, 0.0, 2.0, "s",
              "lag from demanded to achieved acceleration"},
    ParamSpec{"STAYGO_TAKEOFF_DELAY", &FlightParams::takeoff_delay_s, 1.0, 0.0, 60.0, "s",
              "from the takeoff command until the climb starts"},
    ParamSpec{"STAYGO_LAND_DELAY", &FlightParams::land_detect_delay_s, 1.0, 0.0, 60.0, "s",
              "from touchdown until the land detector reports landed"},
    ParamSpec{"STAYGO_AUTO_START_DELAY", &FlightParams::auto_start_delay_s, 1.0, 0.0, 60.0, "s",
              "AUTO: from the mode command until the first leg starts"},
};

const std::vector<VehicleParam>& vehicle_param_table() {
  static const std::vector<VehicleParam> table = [] {
    std::vector<VehicleParam> out;
    for (const auto& v : kVehicleSpecs) {
      for (const auto& spec : kSpecs) {
        if (std::string_view(spec.name) != v.name) continue;
        out.push_back({spec.name, spec.unit, spec.to_si, spec.min, spec.max, v.arducopter_default,
                       v.integer, v.guided, spec.field});
      }
    }
    if (out.size() != kVehicleSpecs.size())
      throw std::logic_error("flight params: a vehicle parameter without its ParamSpec");
    return out;
  }();
  return table;
}

}  // namespace

const std::vector<VehicleParam>& vehicle_params() { return vehicle_param_table(); }

std::vector<VehicleParam> vehicle_params_used(Profile profile) {
  std::vector<VehicleParam> out;
  for (const auto& p : vehicle_params())
    if (profile == Profile::auto_mission || p.guided) out.push_back(p);
  return out;
}

const VehicleParam* find_vehicle_param(std::string_view name) {
  for (const auto& p : vehicle_params())
    if (name == p.name) return &p;
  return nullptr;
}

FlightParams arducopter_defaults() {
  FlightParams p;
  for (const auto& v : vehicle_params()) p.*v.field = v.arducopter_default * v.to_si;
  return p;
}

double VehicleParam::get(const FlightParams& params) const { return params.*field / to_si; }

Status VehicleParam::set(FlightParams& params, double value) const {
  if (!(value >= min && value <= max))
    return Error{ErrorCode::invalid_input, fmt::format("{} = {:g} is out of range [{:g}, {:g}] {}",
                                                       name, value, min, max, unit)};
  params.*field = value * to_si;
  return Ok{};
}

const settings::Schema<FlightParams>& flight_param_settings() {
  static const settings::Schema<FlightParams> schema = [] {
    std::vector<settings::Field<FlightParams>> fields;
    for (const auto& spec : kSpecs) {
      settings::Info info{.name = spec.name,
                          .unit = spec.unit,
                          .description = spec.description,
                          .kind = settings::Kind::number,
                          .min = spec.min,
                          .max = spec.max};
      fields.push_back({info,
                        [info, field = spec.field, to_si = spec.to_si](
                            FlightParams& p, const settings::Value& v) -> Status {
                          auto x = settings::check_number(info, v);
                          if (!x) return x.error();
                          p.*field = *x * to_si;
                          return Ok{};
                        },
                        [field = spec.field, to_si = spec.to_si](const FlightParams& p) {
                          return settings::Value(p.*field / to_si);
                        }});
    }
    return settings::Schema<FlightParams>{"flight.params", std::move(fields)};
  }();
  return schema;
}

Expected<ParamFileLines> parse_param_file_lines(std::istream& in, const std::string& source,
                                                const FlightParams& defaults) {
  ParamFileLines out{{defaults, {}}, {}};
  ParamFileResult& result = out.file;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto where = fmt::format("{}:{}", source, line_no);
    std::string_view text = line_no == 1 ? skip_bom(line) : std::string_view(line);
    if (const auto hash = text.find('#'); hash != std::string_view::npos)
      text = text.substr(0, hash);
    text = trim(text);
    if (text.empty()) continue;
    // Mission Planner writes NAME,VALUE; MAVProxy writes NAME VALUE (any run of blanks).
    const auto sep = text.find_first_of(", \t");
    if (sep == std::string_view::npos) {
      return Error{
          ErrorCode::invalid_input,
          fmt::format("{}: expected NAME,VALUE or NAME VALUE, got '{}'", where, quote_value(text))};
    }
    const auto name = std::string(trim(text.substr(0, sep)));
    auto rest = trim(text.substr(sep + 1));
    if (!rest.empty() && rest.front() == ',') rest = trim(rest.substr(1));
    const auto value = parse_double(rest);
    if (name.empty() || !value) {
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}: {}: '{}' is not a finite number", where,
                               name.empty() ? "parameter name missing" : quote_value(name),
                               quote_value(rest))};
    }
    bool known = false;
    for (const auto& spec : kSpecs) {
      if (name != spec.name) continue;
      known = true;
      if (!(*value >= spec.min && *value <= spec.max)) {
        return Error{ErrorCode::invalid_input,
                     fmt::format("{}: {} = {:g} is out of range [{:g}, {:g}] {}", where, name,
                                 *value, spec.min, spec.max, spec.unit)};
      }
      result.params.*spec.field = *value * spec.to_si;
      out.lines[spec.name] = line_no;
    }
    if (!known) result.unknown_names.push_back(quote_value(name));
  }
  return out;
}

Expected<ParamFileResult> parse_param_file(std::istream& in, const std::string& source,
                                           const FlightParams& defaults) {
  auto read = parse_param_file_lines(in, source, defaults);
  if (!read) return read.error();
  return std::move(read->file);
}

Expected<ParamFileLines> load_param_file_lines(const std::string& path,
                                               const FlightParams& defaults) {
  auto text = read_input_file(path, "parameter");
  if (!text) return text.error();
  std::istringstream in(*text);
  return parse_param_file_lines(in, path, defaults);
}

Expected<ParamFileResult> load_param_file(const std::string& path, const FlightParams& defaults) {
  auto read = load_param_file_lines(path, defaults);
  if (!read) return read.error();
  return std::move(read->file);
}

}  // namespace staygo::flight
