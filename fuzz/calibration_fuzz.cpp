// libFuzzer target for the calibration CSV: an error naming the file, or a table whose checks
// refuse what it does not cover and whose answers are finite times, never anything else.
#include <cmath>
#include <string>

#include "flight/flight_model.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace staygo;
  auto in = fuzz::as_stream(data, size);
  const auto table = flight::parse_calibration_table(in, "fuzz-input");
  fuzz::require_good_error(table);
  if (!table) return 0;
  const auto& model = **table;
  // Each time is asked only after its check passes (as MissionSetup::make does); then it must
  // be finite and >= 0. A failed check must say why in one line naming the table.
  const auto finite_if_checked = [](const Status& check, auto&& time) {
    if (!check) {
      fuzz::require(
          !check.error().message.empty() && check.error().message.find('\n') == std::string::npos,
          "a check's message empty or over lines");
      return;
    }
    const double t = time();
    fuzz::require(std::isfinite(t) && t >= 0.0, "a time not finite and >= 0");
  };
  finite_if_checked(model.check_takeoff(), [&] { return model.takeoff_time_s(); });
  finite_if_checked(model.check_land(), [&] { return model.land_time_s(); });
  for (double leg : {0.0, 25.0, 50.0, 75.0, 1000.0})
    for (double proc : {0.0, 2.0, 10.0, 100.0}) {
      finite_if_checked(model.check_leg(leg), [&] { return model.leg_time_s(leg); });
      finite_if_checked(model.check_penalty(leg, proc),
                        [&] { return model.penalty_time_s(leg, proc); });
    }
  return 0;
}
