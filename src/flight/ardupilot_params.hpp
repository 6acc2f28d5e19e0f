#pragma once
// The ArduPilot parameters among the flight parameters (params.hpp): the ones a vehicle has,
// which `staygo fly` reads from it (PARAM_REQUEST_READ) instead of trusting a file, declared
// once in params.cpp with ArduCopter's own defaults; and a parameter file read with the line
// of each parameter it sets (to name it when the vehicle disagrees).
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/expected.hpp"
#include "flight/params.hpp"

namespace staygo::flight {

enum class Profile;  // flight_model.hpp

// An ArduPilot parameter of FlightParams (firmware default, not the paper's: WPNAV_SPEED
// 1000 cm/s).
struct VehicleParam {
  const char* name;           // ArduPilot's name
  const char* unit;           // ArduPilot's unit: the parameter file's and the wire's
  double to_si;               // from `unit` to FlightParams' SI
  double min, max;            // ArduPilot's @Range, in `unit`
  double arducopter_default;  // in `unit`
  bool integer;               // AP_Int16 on ArduCopter (MAV_PARAM_TYPE_INT16), else AP_Float
  bool guided;                // the GUIDED profile uses it (the AUTO profile uses every one)
  double FlightParams::*field;
  double get(const FlightParams& params) const;  // in `unit`
  // Sets from a value in `unit`; out of @Range is an error naming the parameter.
  Status set(FlightParams& params, double value) const;
};
// Every ArduPilot parameter of FlightParams (the STAYGO_* ones are staygo's own).
const std::vector<VehicleParam>& vehicle_params();
// Those the flight model of `profile` uses: what `fly` reads from the vehicle.
std::vector<VehicleParam> vehicle_params_used(Profile profile);
const VehicleParam* find_vehicle_param(std::string_view name);  // nullptr if not one
// FlightParams{} (the paper's vehicle) with every vehicle parameter at ArduCopter's default:
// the emulator's parameters when it is given no file.
FlightParams arducopter_defaults();

// parse_param_file / load_param_file, with the line of each parameter the file sets (the
// last one if it sets it twice).
struct ParamFileLines {
  ParamFileResult file;
  std::map<std::string, int> lines;
};
Expected<ParamFileLines> parse_param_file_lines(std::istream& in, const std::string& source,
                                                const FlightParams& defaults = {});
Expected<ParamFileLines> load_param_file_lines(const std::string& path,
                                               const FlightParams& defaults = {});

}  // namespace staygo::flight
