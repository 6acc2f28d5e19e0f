#include "executor/vehicle_params.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace staygo::executor {

Expected<ParamsFrom> parse_params_from(std::string_view text) {
  if (text == "check") return ParamsFrom::check;
  if (text == "vehicle") return ParamsFrom::vehicle;
  if (text == "file") return ParamsFrom::file;
  return Error{ErrorCode::invalid_input,
               fmt::format("--params-from {}: expected check, vehicle or file", text)};
}

std::string_view to_string(ParamsFrom from) {
  switch (from) {
    case ParamsFrom::check:
      return "check";
    case ParamsFrom::vehicle:
      return "vehicle";
    case ParamsFrom::file:
      return "file";
  }
  return "check";
}

namespace {

// The vehicle sends a float: a file's 0.15 and the vehicle's float(0.15) are the same value.
bool same_value(double file_value, float vehicle_value) {
  const double v = vehicle_value;
  return std::abs(file_value - v) <= 1e-6 * std::max({1.0, std::abs(file_value), std::abs(v)});
}

std::string where(const FileParams& file, const std::string& name) {
  return fmt::format("{}:{}", file.path, file.lines.at(name));
}

}  // namespace

Expected<VehicleFlightParams> read_flight_params(VehicleLink& link, flight::Profile profile,
                                                 const FileParams& file, ParamsFrom from) {
  const auto wanted = flight::vehicle_params_used(profile);
  std::vector<std::string> names;
  names.reserve(wanted.size());
  for (const auto& p : wanted) names.emplace_back(p.name);
  auto read = link.read_params(names);
  if (!read) return read.error();

  VehicleFlightParams out;
  out.params = file.params;
  std::vector<std::string> unanswered;
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    const auto& param = wanted[i];
    const bool in_file = file.lines.count(param.name) > 0;
    const double file_value = param.get(file.params);
    const auto& got = (*read)[i];
    if (!got) {
      if (from == ParamsFrom::file && in_file) {
        out.used.push_back({param.name, param.unit, file_value, where(file, param.name)});
        out.warnings.push_back(fmt::format("the vehicle did not answer for {}: {:g} {} from {}",
                                           param.name, file_value, param.unit,
                                           where(file, param.name)));
      } else {
        unanswered.push_back(param.name);
      }
      continue;
    }
    // A float on the wire: where it is the value the run already has (0.15 as float(0.15)),
    // keep the run's double, so a vehicle that agrees gives the very model `simulate` builds.
    const double vehicle_value = same_value(file_value, *got) ? file_value : double{*got};
    if (!std::isfinite(vehicle_value) || !(vehicle_value >= param.min) ||
        !(vehicle_value <= param.max))
      return Error{
          ErrorCode::invalid_input,
          fmt::format("the vehicle's {} = {:g} {} is outside the flight model's range "
                      "[{:g}, {:g}] {}",
                      param.name, vehicle_value, param.unit, param.min, param.max, param.unit)};
    if (in_file && vehicle_value != file_value) {
      out.disagreements.push_back(
          {param.name, param.unit, file_value, where(file, param.name), vehicle_value});
    }
    if (from == ParamsFrom::file && in_file) {
      out.used.push_back({param.name, param.unit, file_value, where(file, param.name)});
    } else {
      if (auto s = param.set(out.params, vehicle_value); !s) return s.error();
      out.used.push_back({param.name, param.unit, vehicle_value, "vehicle"});
    }
  }
  if (!unanswered.empty()) {
    std::string list;
    for (const auto& name : unanswered) list += (list.empty() ? "" : ", ") + name;
    const auto& o = link.options();
    return Error{
        ErrorCode::link_timeout,
        fmt::format("the vehicle did not answer PARAM_REQUEST_READ for {} ({} requests {:g} s "
                    "apart); does its firmware name it so? Give it in --params with "
                    "--params-from file to fly with the file's value",
                    list, o.param_retries + 1, o.param_timeout_s)};
  }
  std::string conflicts;
  for (const auto& d : out.disagreements) {
    conflicts +=
        fmt::format("{}{} {:g} {} ({}) vs {:g} {} (vehicle)", conflicts.empty() ? "" : "; ", d.name,
                    d.file_value, d.unit, d.file_source, d.vehicle_value, d.unit);
  }
  if (!conflicts.empty()) {
    if (from == ParamsFrom::check)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{} disagrees with the vehicle: {}; choose with --params-from "
                               "vehicle or --params-from file",
                               file.path, conflicts)};
    out.warnings.push_back(fmt::format("{} disagrees with the vehicle: {}; using the {}'s",
                                       file.path, conflicts,
                                       from == ParamsFrom::file ? "file" : "vehicle"));
  }
  return out;
}

std::string describe(const std::vector<UsedParam>& used) {
  std::string text;
  for (const auto& p : used)
    text += fmt::format("{}{} {:g} {} ({})", text.empty() ? "" : ", ", p.name, p.value, p.unit,
                        p.source);
  return text;
}

}  // namespace staygo::executor
