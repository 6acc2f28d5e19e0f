// libFuzzer target for the calibration CSV: an error naming the file, or a table whose answers
// are finite times or std::out_of_range (outside its measured range), never anything else.
#include <cmath>
#include <stdexcept>

#include "flight/flight_model.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace staygo;
  auto in = fuzz::as_stream(data, size);
  const auto table = flight::parse_calibration_table(in, "fuzz-input");
  fuzz::require_good_error(table);
  if (!table) return 0;
  const auto& model = **table;
  const auto finite_or_outside = [](auto&& f) {
    try {
      const double t = f();
      fuzz::require(std::isfinite(t) && t >= 0.0, "a time not finite and >= 0");
    } catch (const std::out_of_range&) {
    }
  };
  finite_or_outside([&] { return model.takeoff_time_s(); });
  finite_or_outside([&] { return model.land_time_s(); });
  for (double leg : {0.0, 25.0, 50.0, 75.0, 1000.0})
    for (double proc : {0.0, 2.0, 10.0, 100.0}) {
      finite_or_outside([&] { return model.leg_time_s(leg); });
      finite_or_outside([&] { return model.penalty_time_s(leg, proc); });
    }
  return 0;
}
