#pragma once
// An AUTO mission's items: the plan placed on the Earth for the vehicle (ArduPilot's flat-earth
// conversion, mavlink/geo.hpp). The operator's own mission is read by operator_mission.hpp.
#include <vector>

#include "core/expected.hpp"
#include "executor/executor_options.hpp"
#include "executor/vehicle_link.hpp"
#include "mavlink/messages.hpp"
#include "mission/plan.hpp"

namespace staygo::executor {

// The AUTO mission of a plan, for a vehicle on the ground at `ground`: item 0 home, items
// 1..N a NAV_WAYPOINT per POI (GLOBAL_RELATIVE_ALT_INT, the mission altitude, hold
// options.auto_hold_s), item N+1 a NAV_WAYPOINT at home (no hold). Positions: the plan's offsets
// from its home (x east, y north) by ArduPilot's flat-earth conversion (Location::offset).
std::vector<mavlink::MissionItemInt> mission_items(const mission::Plan& plan,
                                                   const GlobalSample& ground,
                                                   const ExecutorOptions& options);
// The vehicle's GLOBAL_POSITION_INT (pumping the link up to 10 s for the first one): where an
// AUTO mission's items are placed.
Expected<GlobalSample> wait_global_position(VehicleLink& link);

}  // namespace staygo::executor
