#pragma once
// The operator's own AUTO mission (`fly --mode auto` without `--plan`): the mission uploaded
// from QGroundControl or Mission Planner, flown as it is. staygo downloads it, reads which items
// are POIs and what its other items do to the flight's time, and then only moves the mission on
// (MAV_CMD_DO_SET_MISSION_CURRENT): the mission on the vehicle stays the uploaded one.
#include <memory>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "flight/flight_model.hpp"
#include "flight/params.hpp"
#include "mavlink/messages.hpp"
#include "mission/plan.hpp"

namespace staygo::executor {

// POI renewals: staygo makes a POI's item current again every hold/2 while it stays there, so
// the hold needs this much (it starts when ArduCopter reaches the waypoint, which is a little
// before staygo's arrival rule holds).
inline constexpr double kMinPoiHoldS = 3.0;

struct OperatorMission {
  std::vector<mavlink::MissionItemInt> items;  // as downloaded: item 0 home
  mission::Plan plan;                          // x east, y north in metres from item 0
  std::vector<uint16_t> poi_seq;               // POI k (1-based) is item poi_seq[k - 1]
  uint16_t first_seq = 1;                      // the first leg: the item after a NAV_TAKEOFF
  uint16_t home_seq = 0;                       // after the last POI: its items, then home
  mission::Point home_point;                   // the return home waypoint (plan coordinates)
  // Leg i's horizontal speed set by the mission's DO_CHANGE_SPEED items (0: WPNAV_SPEED), and
  // the item that set it: index 0 the first leg, i the leg after POI i.
  std::vector<double> leg_speed_mps;
  std::vector<uint16_t> leg_speed_item;

  // The item made current for the leg after POI k (k = 0: the first leg): the one after the
  // POI, so the DO items planned there run again each time.
  uint16_t leg_start_seq(int after_poi) const;
  // The NAV item the vehicle flies once `seq` is made current (the first at or after it).
  uint16_t nav_at_or_after(uint16_t seq) const;
  double hold_s(int poi) const;
  // One line for the log: which items are POIs, the speeds, the other items kept.
  std::string describe() const;
};

// Reads a downloaded mission. POIs: the items `pois` lists (the setting fly.pois, --pois), or if
// it is empty the NAV_WAYPOINTs with a hold. Kept
// and flown as planned: a NAV_TAKEOFF first (staygo takes off in GUIDED and starts the mission
// after it), DO_CHANGE_SPEED (horizontal, param2 > 0 m/s, or -1: no change), CONDITION_DELAY,
// camera, gimbal and ROI items, and a last NAV_WAYPOINT within 1 m of home (the return home).
// Refused, one line naming the item and why: any other item (NAV_DELAY, RTL, LAND, a waypoint
// that is no POI, ...), a POI held less than kMinPoiHoldS, a waypoint off the mission altitude
// (mission_alt_m, STAYGO_MISSION_ALT), a speed change a CONDITION_DELAY holds back into a leg.
Expected<OperatorMission> read_operator_mission(std::vector<mavlink::MissionItemInt> items,
                                                const std::vector<int>& pois, double mission_alt_m);

// The flight model of each leg: the vehicle's (`params`) at the leg's DO_CHANGE_SPEED speed,
// for sim::MissionSetup::make's leg models (null: the setup's model). A calibration table
// (`kinematic` false) has no other speed: a speed change is then refused naming its item.
struct LegModels {
  std::vector<std::unique_ptr<flight::FlightModel>> owned;
  std::vector<const flight::FlightModel*> legs;
};
Expected<LegModels> leg_models(const OperatorMission& mission, const flight::FlightParams& params,
                               bool kinematic);

}  // namespace staygo::executor
