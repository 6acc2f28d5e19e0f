#include "sim/mission_log.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <istream>
#include <ostream>

#include "core/text.hpp"

namespace staygo::sim {

namespace {
constexpr std::string_view kHeader =
    "plan,fingerprint,day,start_clock_s,end_clock_s,poi,clock_s,hour,decision,event,gain_s,"
    "penalty_s";

std::string csv_safe(std::string text) {
  for (char& c : text) {
    if (c == ',' || c == '\n' || c == '\r') c = ' ';
  }
  return text;
}
}  // namespace

void write_mission_log(std::ostream& out, const MissionLog& log) {
  fmt::print(out, "{}\n", kHeader);
  const auto plan = csv_safe(log.plan_name);
  for (const auto& v : log.visits) {
    // {} prints the shortest text that reads back to the same double.
    fmt::print(out, "{},{},{},{},{},{},{},{},{},{},{},{}\n", plan, log.fingerprint, log.day,
               log.start_clock_s, log.end_clock_s, v.poi, v.clock_s, v.hour,
               policies::to_string(v.decision), v.event ? 1 : 0, v.gain_s, v.penalty_s);
  }
}

Expected<MissionLog> parse_mission_log(std::istream& in, const std::string& source, int poi_count) {
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) {
    return Error{ErrorCode::invalid_input, fmt::format("{}:{}: {}", source, line_no, what)};
  };
  if (!std::getline(in, line)) {
    line_no = 1;
    return fail("empty file: expected the header '" + std::string(kHeader) + "'");
  }
  line_no = 1;
  if (trim(skip_bom(line)) != kHeader)
    return fail("expected the header '" + std::string(kHeader) + "'");

  MissionLog log;
  double last_clock_s = -1e300;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto f = split_csv(line);
    if (f.size() != 12) {
      return fail(fmt::format("expected 12 fields, found {} (truncated line?)", f.size()));
    }
    const auto day = parse_int(f[2]);
    const auto start = parse_double(f[3]);
    const auto end = parse_double(f[4]);
    const auto poi = parse_int(f[5]);
    const auto clock = parse_double(f[6]);
    const auto hour = parse_int(f[7]);
    const auto event = parse_int(f[9]);
    const auto gain = parse_double(f[10]);
    const auto penalty = parse_double(f[11]);
    if (!day || *day < 0 || *day > kIntMax)
      return fail(fmt::format("day is not a whole number in 0..{}", kIntMax));
    // Clocks past a few years would lose the hour of day (and any mission ends within one).
    constexpr double kMaxClock_s = 1e9;
    if (!start || !end || *start < 0 || *end < *start || *end > kMaxClock_s)
      return fail(fmt::format(
          "start_clock_s/end_clock_s are not times in [0, {:g}] s with end >= start", kMaxClock_s));
    if (!poi || *poi < 1) return fail("poi is not a whole number >= 1");
    if (!clock) return fail("clock_s is not a number");
    if (!hour || *hour < 0 || *hour > 23) return fail("hour is not 0..23");
    if (*hour != hour_of(*clock))
      return fail(fmt::format("hour {} is not the hour of clock_s {}", *hour, *clock));
    if (f[8] != "wait" && f[8] != "go") return fail("decision is not 'wait' or 'go'");
    if (f[0].size() > 200 || f[1].size() > 64) return fail("plan or fingerprint is too long");
    if (!event || (*event != 0 && *event != 1)) return fail("event is not 0 or 1");
    if (!gain || *gain < 0 || !penalty || *penalty < 0 || *gain > kMaxClock_s ||
        *penalty > kMaxClock_s)
      return fail(fmt::format("gain_s/penalty_s are not times in [0, {:g}] s", kMaxClock_s));
    if (log.visits.empty()) {
      log.plan_name = std::string(f[0]);
      log.fingerprint = std::string(f[1]);
      log.day = static_cast<int>(*day);
      log.start_clock_s = *start;
      log.end_clock_s = *end;
    } else if (f[0] != log.plan_name || f[1] != log.fingerprint || *day != log.day ||
               *start != log.start_clock_s || *end != log.end_clock_s) {
      return fail("the mission columns (plan .. end_clock_s) differ from the first row's");
    }
    if (*poi != static_cast<long long>(log.visits.size()) + 1) {
      return fail(
          fmt::format("poi {} out of visiting order: expected {}", *poi, log.visits.size() + 1));
    }
    if (poi_count > 0 && *poi > poi_count)
      return fail(fmt::format("poi {} is not in the plan (1..{})", *poi, poi_count));
    if (*clock < last_clock_s) return fail("clock_s goes backwards");
    if (*clock < log.start_clock_s || *clock > log.end_clock_s)
      return fail("clock_s is outside the mission's start..end");
    last_clock_s = *clock;
    policies::VisitOutcome v;
    v.poi = static_cast<int>(*poi);
    v.hour = static_cast<int>(*hour);
    v.clock_s = *clock;
    v.decision = f[8] == "go" ? policies::Decision::go : policies::Decision::wait;
    v.event = *event == 1;
    v.gain_s = *gain;
    v.penalty_s = *penalty;
    log.visits.push_back(v);
  }
  if (log.visits.empty()) {
    ++line_no;
    return fail("no visits after the header");
  }
  if (poi_count > 0 && static_cast<int>(log.visits.size()) != poi_count) {
    return fail(fmt::format("truncated log: {} visits, the plan has {} POIs", log.visits.size(),
                            poi_count));
  }
  return log;
}

}  // namespace staygo::sim
