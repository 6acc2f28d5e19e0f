// Measured timings (SITL or flight logs) as a FlightModel: piecewise-linear interpolation.
#include <fmt/core.h>

#include <algorithm>
#include <istream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/input_file.hpp"
#include "core/limits.hpp"
#include "core/text.hpp"
#include "flight/flight_model.hpp"

namespace staygo::flight {
namespace {

using Curve = std::map<double, double>;  // x -> time_s, sorted

constexpr double kMaxTime_s = 1e6;  // 11.6 days: no flight manoeuvre takes longer

Expected<double> interpolate(const Curve& curve, double x, const std::string& what) {
  if (curve.empty()) return Error{ErrorCode::invalid_input, what + ": the table has no such rows"};
  const double lo = curve.begin()->first;
  const double hi = curve.rbegin()->first;
  if (!(x >= lo && x <= hi))
    return Error{
        ErrorCode::invalid_input,
        fmt::format("{} = {:g} is outside the table's range [{:g}, {:g}]", what, x, lo, hi)};
  const auto upper = curve.lower_bound(x);
  if (upper->first == x) return upper->second;
  const auto lower = std::prev(upper);
  const double f = (x - lower->first) / (upper->first - lower->first);
  return lower->second + f * (upper->second - lower->second);
}

// A timing the caller checked first (FlightModel's check_*): a refusal here is a bug there.
double checked(const Expected<double>& answer) {
  if (!answer) throw std::logic_error(answer.error().message + " (asked without its check)");
  return *answer;
}

Status status_of(const Expected<double>& answer) {
  if (!answer) return answer.error();
  return Ok{};
}

class CalibrationTable final : public FlightModel {
 public:
  explicit CalibrationTable(std::string source) : source_(std::move(source)) {}

  double takeoff_time_s() const override { return checked(single(takeoff_, "takeoff")); }
  double land_time_s() const override { return checked(single(land_, "land")); }
  double leg_time_s(double distance_m) const override { return checked(leg(distance_m)); }
  double penalty_time_s(double leg_m, double proc_s) const override {
    return checked(penalty(leg_m, proc_s));
  }
  std::string describe() const override { return "calibration table " + source_; }

  Status check_takeoff() const override { return status_of(single(takeoff_, "takeoff")); }
  Status check_land() const override { return status_of(single(land_, "land")); }
  Status check_leg(double distance_m) const override { return status_of(leg(distance_m)); }
  Status check_penalty(double leg_m, double proc_s) const override {
    return status_of(penalty(leg_m, proc_s));
  }

  std::optional<double> takeoff_;
  std::optional<double> land_;
  Curve legs_;
  std::map<double, Curve> penalties_;  // leg_m -> (proc_s -> time_s)

 private:
  Expected<double> leg(double distance_m) const {
    return interpolate(legs_, distance_m, "calibration table " + source_ + ": leg_m");
  }
  Expected<double> penalty(double leg_m, double proc_s) const {
    const std::string table = "calibration table " + source_;
    // Past arrival the return starts from a hover there (FlightModel's contract).
    if (!legs_.empty() && leg_m >= legs_.begin()->first && leg_m <= legs_.rbegin()->first) {
      auto flight = leg(leg_m);
      if (flight && proc_s >= *flight) return flight;
    }
    if (penalties_.empty()) return Error{ErrorCode::invalid_input, table + ": no penalty rows"};
    // Interpolate by procT on the two measured leg lengths around leg_m, then by leg_m.
    const double lo = penalties_.begin()->first;
    const double hi = penalties_.rbegin()->first;
    if (!(leg_m >= lo && leg_m <= hi)) {
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}: penalty leg_m = {:g} is outside the table's range [{:g}, {:g}]",
                               table, leg_m, lo, hi)};
    }
    auto upper = penalties_.lower_bound(leg_m);
    const auto at = [&](const auto& it) {
      return interpolate(it->second, proc_s,
                         fmt::format("{}: penalty proc_s (leg_m {:g})", table, it->first));
    };
    if (upper->first == leg_m) return at(upper);
    const auto lower = std::prev(upper);
    auto low = at(lower);  // not const: an error is moved out
    if (!low) return low;
    auto high = at(upper);
    if (!high) return high;
    const double f = (leg_m - lower->first) / (upper->first - lower->first);
    return *low + f * (*high - *low);
  }
  Expected<double> single(const std::optional<double>& value, const char* kind) const {
    if (!value)
      return Error{ErrorCode::invalid_input,
                   fmt::format("calibration table {}: no {} row", source_, kind)};
    return *value;
  }
  std::string source_;
};

}  // namespace

Expected<std::unique_ptr<FlightModel>> parse_calibration_table(std::istream& in,
                                                               const std::string& source) {
  auto table = std::make_unique<CalibrationTable>(source);
  std::string line;
  int line_no = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    const auto text = trim(line_no == 1 ? skip_bom(line) : std::string_view(line));
    if (text.empty() || text.front() == '#') continue;
    const auto where = fmt::format("{}:{}", source, line_no);
    const auto fields = split_csv(text);
    if (!header_seen) {
      if (fields.size() != 4 || trim(fields[0]) != "kind" || trim(fields[1]) != "leg_m" ||
          trim(fields[2]) != "proc_s" || trim(fields[3]) != "time_s") {
        return Error{ErrorCode::invalid_input,
                     where + ": expected the header kind,leg_m,proc_s,time_s"};
      }
      header_seen = true;
      continue;
    }
    if (fields.size() != 4) {
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}: expected 4 fields, got {}", where, fields.size())};
    }
    const auto kind = trim(fields[0]);
    // Bounds far above any flight, so a table cannot make a leg or a mission absurd.
    const auto number = [&](std::size_t i, const char* name, bool required,
                            double max) -> Expected<std::optional<double>> {
      const auto field = trim(fields[i]);
      if (field.empty()) {
        if (required)
          return Error{ErrorCode::invalid_input,
                       fmt::format("{}: {} is required for {}", where, name, kind)};
        return std::optional<double>{};
      }
      const auto v = parse_double(field);
      if (!v || *v < 0.0) {
        return Error{ErrorCode::invalid_input,
                     fmt::format("{}: {} '{}' is not a non-negative number", where, name,
                                 quote_value(field))};
      }
      if (*v > max)
        return Error{ErrorCode::invalid_input,
                     fmt::format("{}: {} {:g} is outside [0, {:g}]", where, name, *v, max)};
      return std::optional<double>{*v};
    };
    const bool is_leg = kind == "leg";
    const bool is_penalty = kind == "penalty";
    if (!is_leg && !is_penalty && kind != "takeoff" && kind != "land") {
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}: kind '{}' is not takeoff, land, leg or penalty", where,
                               quote_value(kind))};
    }
    auto leg = number(1, "leg_m", is_leg || is_penalty, 2.0 * limits::kMaxMissionRadius_m);
    if (!leg) return leg.error();
    auto proc = number(2, "proc_s", is_penalty, kMaxTime_s);
    if (!proc) return proc.error();
    auto time = number(3, "time_s", true, kMaxTime_s);
    if (!time) return time.error();
    const double t = **time;
    const auto duplicate = [&]() {
      return Error{ErrorCode::invalid_input, fmt::format("{}: duplicate {} row", where, kind)};
    };
    if (kind == "takeoff") {
      if (table->takeoff_) return duplicate();
      table->takeoff_ = t;
    } else if (kind == "land") {
      if (table->land_) return duplicate();
      table->land_ = t;
    } else if (is_leg) {
      if (!table->legs_.emplace(**leg, t).second) return duplicate();
    } else {
      if (!table->penalties_[**leg].emplace(**proc, t).second) return duplicate();
    }
  }
  if (!header_seen)
    return Error{ErrorCode::invalid_input,
                 source + ": empty file, expected the header kind,leg_m,proc_s,time_s"};
  return std::unique_ptr<FlightModel>(std::move(table));
}

Expected<std::unique_ptr<FlightModel>> load_calibration_table(const std::string& path) {
  auto text = read_input_file(path, "calibration");
  if (!text) return text.error();
  std::istringstream in(*text);
  return parse_calibration_table(in, path);
}

}  // namespace staygo::flight
