// libFuzzer target for the plan readers (FUZZ_PLAN_FORMAT: 0 CSV, 1 QGC .plan, 2 QGC WPL 110).
// Any bytes: an error naming the file, or a plan within the limits (finite coordinates, every
// POI within the mission radius of home, at most limits::kMaxPois POIs).
#include <cmath>

#include "core/limits.hpp"
#include "fuzz_common.hpp"
#include "mission/plan_io.hpp"

#ifndef FUZZ_PLAN_FORMAT
#error "define FUZZ_PLAN_FORMAT"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace staygo;
  auto in = fuzz::as_stream(data, size);
  const auto plan = FUZZ_PLAN_FORMAT == 0   ? mission::parse_plan_csv(in, "fuzz-input")
                    : FUZZ_PLAN_FORMAT == 1 ? mission::parse_qgc_plan(in, "fuzz-input")
                                            : mission::parse_qgc_wpl(in, "fuzz-input");
  fuzz::require_good_error(plan);
  if (!plan) return 0;
  fuzz::require(plan->poi_count() >= 1, "a plan without POIs");
  fuzz::require(plan->poi_count() <= static_cast<std::size_t>(limits::kMaxPois), "too many POIs");
  for (const auto& p : plan->pois) {
    fuzz::require(std::isfinite(p.x_m) && std::isfinite(p.y_m), "a coordinate is not finite");
    // Projected geodesic distances: the tangent plane shortens them slightly, never lengthens.
    fuzz::require(mission::distance_m(plan->home, p) <= limits::kMaxMissionRadius_m * 1.001,
                  "a POI beyond the mission radius");
  }
  return 0;
}
