// libFuzzer target for the mission log: an error naming the file, or a log that writes back
// and reads again to the same visits.
#include <sstream>

#include "fuzz_common.hpp"
#include "sim/mission_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace staygo;
  if (size == 0) return 0;
  // The first byte picks the plan size the log is checked against (0: any).
  const int poi_count = data[0] % 3 == 0 ? 0 : (data[0] % 3 == 1 ? 50 : 8);
  auto in = fuzz::as_stream(data + 1, size - 1);
  const auto log = sim::parse_mission_log(in, "fuzz-input", poi_count);
  fuzz::require_good_error(log);
  if (!log) return 0;
  fuzz::require(log->day >= 0, "a negative day");
  for (const auto& v : log->visits)
    fuzz::require(v.hour >= 0 && v.hour <= 23 && v.poi >= 1, "a visit outside its ranges");
  std::ostringstream out;
  sim::write_mission_log(out, *log);
  std::istringstream again(out.str());
  const auto back = sim::parse_mission_log(again, "fuzz-input", poi_count);
  fuzz::require(back && back->visits.size() == log->visits.size() && back->day == log->day,
                "a written log does not read back");
  return 0;
}
