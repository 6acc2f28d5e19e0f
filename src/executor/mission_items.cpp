#include "executor/mission_items.hpp"

#include <fmt/format.h>

#include <cmath>

#include "mavlink/geo.hpp"

namespace staygo::executor {

namespace ml = staygo::mavlink;
namespace geo = staygo::mavlink::geo;

std::vector<ml::MissionItemInt> mission_items(const mission::Plan& plan, const GlobalSample& ground,
                                              const ExecutorOptions& options) {
  const double scale = geo::longitude_scale(ground.lat_degE7 * 1e-7);
  const auto at = [&](const mission::Point& p, float hold_s) {
    ml::MissionItemInt it;
    it.command = ml::cmd::nav_waypoint;
    it.frame = ml::frame::global_relative_alt_int;
    it.autocontinue = 1;
    it.param1 = hold_s;
    const double north = p.y_m - plan.home.y_m, east = p.x_m - plan.home.x_m;
    it.x = static_cast<int32_t>(std::lround(geo::lat_e7_at(ground.lat_degE7, north)));
    it.y = static_cast<int32_t>(std::lround(geo::lon_e7_at(ground.lon_degE7, east, scale)));
    it.z = static_cast<float>(options.mission_alt_m);
    return it;
  };
  std::vector<ml::MissionItemInt> items;
  items.reserve(plan.pois.size() + 2);
  ml::MissionItemInt home = at(plan.home, 0);
  home.frame = ml::frame::global_int;  // item 0: home (ArduPilot keeps its own)
  home.z = static_cast<float>(ground.alt_msl_m);
  items.push_back(home);
  for (const auto& poi : plan.pois)
    items.push_back(at(poi, static_cast<float>(options.auto_hold_s)));
  items.push_back(at(plan.home, 0));
  return items;
}

Expected<GlobalSample> wait_global_position(VehicleLink& link) {
  const double until = link.local_now_s() + 10.0;
  while (!link.last_global()) {
    if (link.local_now_s() > until)
      return Error{ErrorCode::no_position,
                   "no GLOBAL_POSITION_INT from the vehicle: an AUTO mission needs its "
                   "position on the Earth"};
    if (auto s = link.pump(20); !s) return s.error();
  }
  return *link.last_global();
}

}  // namespace staygo::executor
