// libFuzzer target for the world TOML reader, against the paper plan: an error naming the file,
// or a world whose every probability is in [0, 1].
#include "fuzz_common.hpp"
#include "mission/plan.hpp"
#include "world/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace staygo;
  static const mission::Plan plan = mission::paper_plan();
  auto in = fuzz::as_stream(data, size);
  const auto world = world::parse_world_toml(in, "fuzz-input", plan);
  fuzz::require_good_error(world);
  if (!world) return 0;
  fuzz::require(world->day_count() >= 1, "a world without days");
  for (int day = 0; day < world->day_count(); day += 1 + world->day_count() / 7)
    for (int poi = 1; poi <= static_cast<int>(plan.poi_count()); ++poi)
      for (int hour = 0; hour < 24; ++hour) {
        const double p = world->p(day, poi, hour);
        fuzz::require(p >= 0.0 && p <= 1.0, "a probability outside [0, 1]");
      }
  return 0;
}
