#include "executor/operator_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace staygo::executor {

namespace ml = staygo::mavlink;

namespace {
std::string fitted(std::string line) {
  if (line.size() > kStatusTextChars) line.resize(kStatusTextChars);
  return line;
}
}  // namespace

std::string decision_text(int poi, policies::Decision decision, std::optional<double> p) {
  const std::string estimate =
      p && std::isfinite(*p) ? fmt::format("p={:.2f}", *p) : std::string("p=?");
  return fitted(fmt::format("staygo POI {}: {} {}", poi, policies::to_string(decision), estimate));
}

std::string result_text(int poi, bool event) {
  return fitted(fmt::format("staygo POI {}: {}", poi, event ? "event" : "no event"));
}

std::string return_text(int poi) { return fitted(fmt::format("staygo POI {}: return", poi)); }

std::string done_text(double mission_time_s) {
  return fitted(fmt::format("staygo: mission done {:.1f} s", mission_time_s));
}

std::string stopped_text(const Error& why) {
  if (why.code == ErrorCode::pilot_override) return "staygo: pilot override, stopped";
  return fitted(fmt::format("staygo abort: {}", to_string(why.code)));
}

void OperatorReport::text(ml::Severity severity, const std::string& line) {
  ml::StatusText t;
  t.severity = static_cast<uint8_t>(severity);
  t.set_text(line);
  (void)link_.send_message(t);
}

void OperatorReport::value(std::string_view name, double value) {
  ml::NamedValueFloat v;
  v.time_boot_ms = static_cast<uint32_t>(std::max(0.0, std::floor(link_.now_s() * 1e3)));
  v.set_name(name);
  v.value = static_cast<float>(value);
  (void)link_.send_message(v);
}

void OperatorReport::decision(int poi, policies::Decision decision, std::optional<double> p) {
  text(ml::Severity::info, decision_text(poi, decision, p));
  if (p && std::isfinite(*p)) value(kValueP, *p);
  value(kValueGo, decision == policies::Decision::go ? 1.0 : 0.0);
}

void OperatorReport::result(int poi, bool event) {
  text(ml::Severity::info, result_text(poi, event));
}

void OperatorReport::returning(int poi) { text(ml::Severity::info, return_text(poi)); }

void OperatorReport::done(double mission_time_s) {
  text(ml::Severity::info, done_text(mission_time_s));
}

void OperatorReport::stopped(const Error& why) { text(ml::Severity::warning, stopped_text(why)); }

}  // namespace staygo::executor
