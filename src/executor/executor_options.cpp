#include "executor/executor_options.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "core/text.hpp"
#include "executor/vehicle_link.hpp"

namespace staygo::executor {

std::string_view to_string(FlightMode mode) {
  return mode == FlightMode::guided ? "guided" : "auto";
}

Expected<FlightMode> parse_flight_mode(std::string_view text) {
  if (text == "guided") return FlightMode::guided;
  if (text == "auto") return FlightMode::auto_mission;
  return Error{ErrorCode::invalid_input,
               fmt::format("--mode {}: expected guided or auto", quote_value(text))};
}

ExecutorOptions ExecutorOptions::from(const flight::FlightParams& params) {
  ExecutorOptions o;
  o.mission_alt_m = params.mission_alt_m;
  o.arrival_radius_m = params.arrival_radius_m;
  o.arrival_speed_mps = params.arrival_speed_mps;
  return o;
}

Status validate(const ExecutorOptions& o) {
  const std::pair<const char*, double> positive[] = {
      {"telemetry_hz", o.telemetry_hz},
      {"phase_timeout_factor", o.phase_timeout_factor},
      {"phase_timeout_margin_s", o.phase_timeout_margin_s},
      {"process_timeout_s", o.process_timeout_s}};
  for (const auto& [name, value] : positive)
    if (!std::isfinite(value) || value <= 0 || value > kMaxTimeoutS)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{} = {} must be in (0, {:g}]", name, value, kMaxTimeoutS)};
  // NAV_WAYPOINT's hold is a whole number of seconds up to 65535 on ArduPilot (AP_Mission).
  if (!std::isfinite(o.auto_hold_s) || o.auto_hold_s < 1 || o.auto_hold_s > 65535)
    return Error{ErrorCode::invalid_input,
                 fmt::format("auto_hold_s = {} must be in [1, 65535]", o.auto_hold_s)};
  return Ok{};
}

}  // namespace staygo::executor
