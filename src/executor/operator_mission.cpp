#include "executor/operator_mission.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "mavlink/geo.hpp"

namespace staygo::executor {

namespace ml = staygo::mavlink;
namespace geo = staygo::mavlink::geo;
namespace {

Error refused(std::size_t seq, uint16_t command, std::string_view why) {
  return Error{ErrorCode::invalid_input, fmt::format("the vehicle's mission item {} ({}): {}", seq,
                                                     ml::command_name(command), why)};
}

bool global_frame(uint8_t f) {
  return f == ml::frame::global_int || f == ml::frame::global_relative_alt_int ||
         f == ml::frame::global || f == ml::frame::global_relative_alt;
}

}  // namespace

uint16_t OperatorMission::leg_start_seq(int after_poi) const {
  if (after_poi <= 0) return first_seq;
  if (static_cast<std::size_t>(after_poi) >= poi_seq.size()) return home_seq;
  return static_cast<uint16_t>(poi_seq[static_cast<std::size_t>(after_poi - 1)] + 1);
}

uint16_t OperatorMission::nav_at_or_after(uint16_t seq) const {
  std::size_t i = std::max<std::size_t>(seq, 1);
  while (i < items.size() && !ml::cmd::is_nav(items[i].command)) ++i;
  return static_cast<uint16_t>(std::min(i, items.size() - 1));
}

double OperatorMission::hold_s(int poi) const {
  return items[poi_seq[static_cast<std::size_t>(poi - 1)]].param1;
}

std::string OperatorMission::describe() const {
  std::string pois;
  for (const uint16_t s : poi_seq) pois += fmt::format("{}{}", pois.empty() ? "" : ", ", s);
  std::string others;
  for (std::size_t i = 1; i < items.size(); ++i)
    if (!ml::cmd::is_nav(items[i].command))
      others +=
          fmt::format("{}{} {}", others.empty() ? "" : ", ", i, ml::command_name(items[i].command));
  return fmt::format(
      "the vehicle's mission ({} items) flown as uploaded: POIs are items {}; home "
      "after item {}; kept: {}",
      items.size(), pois, home_seq, others.empty() ? "nothing else" : others);
}

Expected<OperatorMission> read_operator_mission(std::vector<ml::MissionItemInt> items,
                                                const std::vector<int>& pois,
                                                double mission_alt_m) {
  if (items.size() < 2)
    return Error{ErrorCode::invalid_input, "the vehicle holds no mission (no item after home)"};
  for (const int s : pois)
    if (s < 1 || static_cast<std::size_t>(s) >= items.size() ||
        items[static_cast<std::size_t>(s)].command != ml::cmd::nav_waypoint)
      return Error{ErrorCode::invalid_input,
                   fmt::format("--pois {}: the vehicle's mission has no NAV_WAYPOINT item {} "
                               "(items 1..{})",
                               s, s, items.size() - 1)};
  OperatorMission m;
  m.items = std::move(items);
  const auto& all = m.items;
  const ml::MissionItemInt& home = all[0];
  m.plan.name = fmt::format("vehicle mission ({} items)", all.size());
  m.plan.home = {0, 0};
  const double scale = geo::longitude_scale(home.x * 1e-7);
  std::size_t last_nav = 0;
  for (std::size_t i = 1; i < all.size(); ++i)
    if (ml::cmd::is_nav(all[i].command)) last_nav = i;

  double speed = 0;  // WPNAV_SPEED until a DO_CHANGE_SPEED
  uint16_t speed_item = 0;
  bool delayed = false;  // a CONDITION_DELAY in this leg's DO items so far
  bool home_reached = false;
  const auto close_leg = [&] {
    m.leg_speed_mps.push_back(speed);
    m.leg_speed_item.push_back(speed_item);
    delayed = false;
  };
  for (std::size_t i = 1; i < all.size(); ++i) {
    const ml::MissionItemInt& it = all[i];
    const uint16_t c = it.command;
    if (home_reached) return refused(i, c, "an item after the return home");
    if (c == ml::cmd::nav_takeoff) {
      if (i != 1) return refused(i, c, "a takeoff that is not the first item");
      m.first_seq = 2;  // staygo takes off in GUIDED; the mission starts after it
      continue;
    }
    if (c == ml::cmd::nav_waypoint) {
      if (!global_frame(it.frame))
        return refused(i, c,
                       fmt::format("frame {}: staygo reads waypoints in a global frame", it.frame));
      const bool relative = it.frame == ml::frame::global_relative_alt_int ||
                            it.frame == ml::frame::global_relative_alt;
      const double alt_m = relative ? it.z : it.z - home.z;
      const mission::Point p{geo::east_m(it.y, home.y, scale), geo::north_m(it.x, home.x)};
      const bool poi = pois.empty()
                           ? it.param1 > 0
                           : std::find(pois.begin(), pois.end(), static_cast<int>(i)) != pois.end();
      const bool is_home = !poi && i == last_nav && std::hypot(p.x_m, p.y_m) < 1.0;
      if (!poi && !is_home)
        return refused(i, c,
                       pois.empty()
                           ? "a waypoint without a hold (param1 = 0) that is not the return home: "
                             "ArduCopter flies on through it, which the flight model does not "
                             "model (give it a hold to make it a POI)"
                           : "a waypoint not listed in --pois that is not the return home (the "
                             "flight model's legs go from POI to POI)");
      if (std::abs(alt_m - mission_alt_m) > 0.5)
        return refused(i, c,
                       fmt::format("at {:.1f} m above home, but staygo flies at the mission "
                                   "altitude {:g} m (STAYGO_MISSION_ALT)",
                                   alt_m, mission_alt_m));
      if (is_home) {
        m.home_seq = static_cast<uint16_t>(m.poi_seq.empty() ? m.first_seq : m.poi_seq.back() + 1);
        m.home_point = p;
        home_reached = true;
        continue;
      }
      if (it.param1 < kMinPoiHoldS)
        return refused(i, c,
                       fmt::format("a POI held {:g} s: staygo keeps the vehicle at a POI by making "
                                   "it current again every hold/2, which needs a hold of at "
                                   "least {:g} s (param1)",
                                   it.param1, kMinPoiHoldS));
      close_leg();  // the leg to this POI is complete
      m.poi_seq.push_back(static_cast<uint16_t>(i));
      m.plan.pois.push_back(p);
      continue;
    }
    if (c == ml::cmd::do_change_speed) {
      if (it.param1 == 2.0f || it.param1 == 3.0f)
        return refused(i, c,
                       "a climb or descent speed (param1 2 or 3): the flight model does not "
                       "read it");
      if (it.param1 != 0.0f && it.param1 != 1.0f)
        return refused(i, c,
                       fmt::format("speed type {:g} (param1): SPEED_TYPE is 0 (air) or 1 "
                                   "(ground) for the legs' speed",
                                   it.param1));
      if (it.param2 == -1.0f) continue;  // no change
      if (!(it.param2 >= 0.1f && it.param2 <= 20.0f))
        return refused(i, c,
                       fmt::format("speed {:g} m/s (param2): the flight model reads 0.1..20 m/s "
                                   "(WPNAV_SPEED's range) or -1 (no change)",
                                   it.param2));
      if (delayed)
        return refused(i, c,
                       "after a CONDITION_DELAY in the same leg: the speed would change during "
                       "the leg, which the flight model does not model");
      speed = it.param2;
      speed_item = static_cast<uint16_t>(i);
      continue;
    }
    if (c == ml::cmd::condition_delay) {
      delayed = true;  // holds back the DO items after it; the flight does not wait
      continue;
    }
    if (ml::cmd::is_payload(c)) continue;  // run as planned; no flight time
    if (c == ml::cmd::nav_delay)
      return refused(i, c,
                     "a wait the flight model does not model (it would change the leg's time "
                     "and the cost of a wrong go)");
    if (c == ml::cmd::nav_return_to_launch || c == ml::cmd::nav_land)
      return refused(i, c,
                     "staygo lands at home itself after the last POI (end the mission with a "
                     "NAV_WAYPOINT at home instead)");
    return refused(i, c, "a command whose timing the flight model does not read");
  }
  if (m.poi_seq.empty())
    return Error{ErrorCode::invalid_input,
                 pois.empty()
                     ? "the vehicle's mission has no POI (no NAV_WAYPOINT with a hold; or list "
                       "its POIs with --pois)"
                     : "the vehicle's mission has no POI"};
  if (!home_reached)
    return Error{ErrorCode::invalid_input,
                 "the vehicle's mission does not end with a NAV_WAYPOINT at home (within 1 m): "
                 "staygo flies home and lands after the last POI"};
  close_leg();  // the leg home
  return m;
}

Expected<LegModels> leg_models(const OperatorMission& mission, const flight::FlightParams& params,
                               bool kinematic) {
  LegModels out;
  std::map<double, const flight::FlightModel*> by_speed;
  for (std::size_t i = 0; i < mission.leg_speed_mps.size(); ++i) {
    const double v = mission.leg_speed_mps[i];
    if (v <= 0 || v == params.wpnav_speed_mps) {
      out.legs.push_back(nullptr);
      continue;
    }
    if (!kinematic)
      return refused(mission.leg_speed_item[i], ml::cmd::do_change_speed,
                     "a speed change, and the calibration table was measured at one speed");
    auto [it, fresh] = by_speed.try_emplace(v, nullptr);
    if (fresh) {
      flight::FlightParams p = params;
      p.wpnav_speed_mps = v;
      out.owned.push_back(flight::make_kinematic_model(p, flight::Profile::auto_mission));
      it->second = out.owned.back().get();
    }
    out.legs.push_back(it->second);
  }
  return out;
}

}  // namespace staygo::executor
