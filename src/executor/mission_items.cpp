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

Expected<mission::Plan> plan_from_mission(const std::vector<ml::MissionItemInt>& items) {
  if (items.size() < 2)
    return Error{ErrorCode::invalid_input, "the vehicle holds no mission (no item after home)"};
  const ml::MissionItemInt& home = items[0];
  mission::Plan plan;
  plan.name = fmt::format("vehicle mission ({} items)", items.size());
  plan.home = {0, 0};
  const double scale = geo::longitude_scale(home.x * 1e-7);
  const auto local = [&](const ml::MissionItemInt& it) {
    return mission::Point{geo::east_m(it.y, home.y, scale), geo::north_m(it.x, home.x)};
  };
  for (std::size_t i = 1; i < items.size(); ++i) {
    const auto& it = items[i];
    const bool global = it.frame == ml::frame::global_int ||
                        it.frame == ml::frame::global_relative_alt_int ||
                        it.frame == ml::frame::global || it.frame == ml::frame::global_relative_alt;
    if (it.command != ml::cmd::nav_waypoint || !global)
      return Error{ErrorCode::invalid_input,
                   fmt::format("the vehicle's mission item {} is MAV_CMD {} in frame {}: staygo "
                               "flies missions of NAV_WAYPOINTs (16) in a global frame",
                               i, it.command, it.frame)};
    const mission::Point p = local(it);
    if (i + 1 == items.size() && std::hypot(p.x_m, p.y_m) < 1.0) break;  // the return home
    plan.pois.push_back(p);
  }
  if (plan.pois.empty())
    return Error{ErrorCode::invalid_input, "the vehicle's mission has no POI (only home)"};
  return plan;
}

}  // namespace staygo::executor
