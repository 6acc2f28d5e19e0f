#pragma once
// ArduPilot's local flat-earth conversion (AP_Common/Location.cpp: LOCATION_SCALING_FACTOR,
// longitude_scale, Location::offset / get_distance_NE): positions in 1e-7 degrees (MAVLink's
// degE7) to metres north and east of an origin and back, the longitude shrunk by the cosine of
// the origin's latitude (at least 0.01, as ArduPilot clamps it). The one place staygo converts
// between a mission's items and the local frame: the executor placing and reading AUTO items,
// the emulated vehicle flying them and reporting its position.
#include <algorithm>
#include <cmath>

namespace staygo::mavlink::geo {

// Metres per 1e-7 degree of latitude (LOCATION_SCALING_FACTOR).
inline constexpr double kMetresPerDegE7 = 0.011131884502145034;
inline constexpr double kPi = 3.14159265358979323846;

// cos(latitude), at least 0.01: east metres per 1e-7 degree of longitude over kMetresPerDegE7.
inline double longitude_scale(double lat_deg) {
  return std::max(std::cos(lat_deg * kPi / 180), 0.01);
}

// Metres north / east of the origin of a point, all in 1e-7 degrees; `scale` is
// longitude_scale(origin latitude).
inline double north_m(double lat_e7, double origin_lat_e7) {
  return (lat_e7 - origin_lat_e7) * kMetresPerDegE7;
}
inline double east_m(double lon_e7, double origin_lon_e7, double scale) {
  return (lon_e7 - origin_lon_e7) * kMetresPerDegE7 * scale;
}
// The point that far north / east of the origin, in 1e-7 degrees (not rounded).
inline double lat_e7_at(double origin_lat_e7, double north_m) {
  return origin_lat_e7 + north_m / kMetresPerDegE7;
}
inline double lon_e7_at(double origin_lon_e7, double east_m, double scale) {
  return origin_lon_e7 + east_m / (kMetresPerDegE7 * scale);
}

}  // namespace staygo::mavlink::geo
