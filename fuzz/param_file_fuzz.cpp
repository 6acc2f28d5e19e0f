// libFuzzer target for the ArduPilot .parm reader: an error naming the file, or parameters all
// finite and positive where ArduPilot's ranges say so.
#include <cmath>

#include "flight/params.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace staygo;
  auto in = fuzz::as_stream(data, size);
  const auto result = flight::parse_param_file(in, "fuzz-input");
  fuzz::require_good_error(result);
  if (!result) return 0;
  const auto& p = result->params;
  for (double v :
       {p.wpnav_speed_mps, p.wpnav_accel_mps2, p.wpnav_jerk_mps3, p.psc_jerk_xy_mps3,
        p.wpnav_speed_up_mps, p.wpnav_speed_dn_mps, p.wpnav_accel_z_mps2, p.psc_jerk_z_mps3,
        p.land_speed_mps, p.mission_alt_m, p.arrival_radius_m, p.arrival_speed_mps})
    fuzz::require(std::isfinite(v) && v > 0.0, "a speed, acceleration or distance not > 0");
  return 0;
}
