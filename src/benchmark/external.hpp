#pragma once
// A policy flown outside staygo bench (a Python agent such as python/examples/dqn.py, another
// tool): its mission times per world, scenario, trace and day, read from a CSV, and scored
// against the benchmark's own oracle, so it is ranked beside the built-in policies by the same
// metrics, figures and report.
#include <map>
#include <string>
#include <tuple>

#include "core/expected.hpp"

namespace staygo::benchmark {

// One mission of the external policy, as its file gives it.
struct ExternalMission {
  double mission_time_s = 0;
  double daily_penalty_s = 0;  // optional column; 0 when absent
  int go_count = 0;            // optional column; 0 when absent
  int event_count = 0;         // optional column; 0 when absent (it depends on the timing)
  bool reset = false;          // optional column; false when absent
  int line = 0;                // in the file, for messages
};

// (world, scenario, trace, day) -> the mission.
using ExternalKey = std::tuple<std::string, std::string, int, int>;
using ExternalMissions = std::map<ExternalKey, ExternalMission>;

// Reads a CSV with a header naming at least world, scenario, trace, day and mission_time_s
// (optional: daily_penalty_s, go_count, event_count, reset; other columns are ignored, so a
// filtered bench.csv reads too). A malformed row, a number outside its range or a mission given
// twice is one error "FILE:LINE: ...".
Expected<ExternalMissions> read_external_missions(const std::string& csv_file);

}  // namespace staygo::benchmark
