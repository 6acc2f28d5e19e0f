#pragma once
// The vehicle's own flight parameters (issue 15.4): at the start of a mission `fly` (and
// `calibrate`) reads every ArduPilot parameter the flight model of its profile uses
// (flight::vehicle_params_used: WPNAV_SPEED, WPNAV_ACCEL, ...) from the vehicle with
// PARAM_REQUEST_READ and builds the model from the vehicle's values, so a default ArduCopter
// (WPNAV_SPEED 1000 cm/s) is not flown with a 4 m/s model. A parameter file that sets one of
// them to another value disagrees with the vehicle: refused unless the caller chose whose
// value wins (ParamsFrom).
#include <map>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "executor/vehicle_link.hpp"
#include "flight/ardupilot_params.hpp"
#include "flight/flight_model.hpp"
#include "flight/params.hpp"

namespace staygo::executor {

enum class ParamsFrom {
  check,    // the vehicle's values; a file that disagrees is refused (invalid_input)
  vehicle,  // the vehicle's values win over the file's (each disagreement is a warning)
  file,     // the file's values win where it sets them, and stand in for unanswered ones
};
Expected<ParamsFrom> parse_params_from(std::string_view text);  // "check" | "vehicle" | "file"
std::string_view to_string(ParamsFrom from);

// The parameters the run would fly with without the vehicle: the setup's, a file over them.
struct FileParams {
  flight::FlightParams params;
  std::string path;                  // empty: no file
  std::map<std::string, int> lines;  // each parameter the file sets: its line
};

struct UsedParam {
  std::string name;
  std::string unit;
  double value = 0;    // in `unit`
  std::string source;  // "vehicle", or "FILE:LINE" when the file's value was used
};

struct Disagreement {
  std::string name;
  std::string unit;
  double file_value = 0;
  std::string file_source;  // FILE:LINE
  double vehicle_value = 0;
};

struct VehicleFlightParams {
  flight::FlightParams params;  // what the flight model is built from
  std::vector<UsedParam> used;  // every parameter read, in flight::vehicle_params() order
  std::vector<Disagreement> disagreements;  // with `from` = vehicle or file: the warnings
  std::vector<std::string> warnings;        // one line each (disagreements, stand-ins)
};

// Reads the parameters of `profile` from the vehicle and resolves them against `file`.
// Errors: a parameter the vehicle never answers (link_timeout, naming each; with
// ParamsFrom::file the file's value stands in where it sets one); a vehicle value outside the
// model's range (invalid_input); with ParamsFrom::check a file that disagrees (invalid_input,
// one line naming each parameter, both values and their sources); the link's own errors.
Expected<VehicleFlightParams> read_flight_params(VehicleLink& link, flight::Profile profile,
                                                 const FileParams& file, ParamsFrom from);

// "WPNAV_SPEED 1000 cm/s (vehicle), ..." for the user.
std::string describe(const std::vector<UsedParam>& used);

}  // namespace staygo::executor
