#pragma once
// An emulated ArduCopter for GUIDED missions over MAVLink (`staygo vehicle`). It answers as
// ArduCopter 4.x does (GCS_Mavlink.cpp, mode_guided.cpp, "Copter Commands in Guided Mode"):
//  - HEARTBEAT at 1 Hz: QUADROTOR, ARDUPILOTMEGA, base_mode CUSTOM_MODE_ENABLED |
//    STABILIZE_ENABLED | MANUAL_INPUT_ENABLED (| GUIDED_ENABLED in GUIDED/RTL/LOITER/BRAKE)
//    (| SAFETY_ARMED), custom_mode = mode number, STANDBY on the ground, ACTIVE in the air.
//  - Modes STABILIZE 0, GUIDED 4, LOITER 5, RTL 6, LAND 9, BRAKE 17 by SET_MODE (acked with
//    COMMAND_ACK command=11, as ArduPilot does) or MAV_CMD_DO_SET_MODE; others UNSUPPORTED.
//  - COMPONENT_ARM_DISARM: arming FAILED in LAND/RTL/BRAKE; disarming in flight needs the
//    force value 21196. Auto-disarm after touchdown in LAND, and DISARM_DELAY (10 s) after
//    arming on the ground without taking off.
//  - NAV_TAKEOFF (param7 = altitude m): FAILED unless armed, landed, in GUIDED and above 0.
//  - SET_POSITION_TARGET_LOCAL_NED (LOCAL_NED, LOCAL_OFFSET_NED) and _GLOBAL_INT
//    (GLOBAL_RELATIVE_ALT_INT, GLOBAL_INT): positions only, in GUIDED while flying; otherwise
//    ignored silently (they are not acknowledged on ArduPilot either).
//  - NAV_LAND and NAV_RETURN_TO_LAUNCH switch to LAND / RTL.
//  - SET_MESSAGE_INTERVAL for SYS_STATUS, LOCAL_POSITION_NED, GLOBAL_POSITION_INT,
//    POSITION_TARGET_LOCAL_NED, POSITION_TARGET_GLOBAL_INT, HOME_POSITION,
//    EXTENDED_SYS_STATE (all off until asked for); REQUEST_MESSAGE sends one at once.
//  - STATUSTEXT on arming, disarming and mode changes.
//  - Parameters: the ArduPilot parameters of its flight model (flight::vehicle_params():
//    WPNAV_SPEED, WPNAV_ACCEL, ... with the values of VehicleConfig::params), as
//    GCS_Param.cpp serves them: PARAM_REQUEST_READ by name (reply param_index 65535, i.e.
//    ArduPilot's -1) or by index, PARAM_REQUEST_LIST (each with its index and the count), an
//    unknown name or index unanswered; values C-cast to float, LAND_SPEED and LAND_ALT_LOW as
//    MAV_PARAM_TYPE_INT16, the rest REAL32. PARAM_SET is not handled (ignored).
//  - The mission protocol (mavlink.io "Mission Protocol", ArduPilot's MissionItemProtocol):
//    MISSION_COUNT starts an upload, answered with MISSION_REQUEST_INT per item in order (an
//    item out of order is re-requested, a missing one re-requested every 1.5 s, 5 times, then
//    the upload is dropped), ended by MISSION_ACK: ACCEPTED, NO_SPACE beyond
//    max_mission_items, UNSUPPORTED / UNSUPPORTED_FRAME for an item it cannot fly (the old
//    mission then stays). MISSION_REQUEST_LIST / MISSION_REQUEST_INT (or the legacy
//    MISSION_REQUEST) download it as MISSION_ITEM_INT, item 0 being home as on ArduPilot.
//    MISSION_CLEAR_ALL (refused in AUTO, as ArduPilot does).
//  - AUTO (mode 3) in the air with a mission: each NAV_WAYPOINT flown by flight::AutoNavigator,
//    the same code as `--profile auto`'s timings, each leg from a hover starting
//    STAYGO_AUTO_START_DELAY after the command as the model's legs and penalties do; a waypoint is
//    reached by AutoMotion's (ArduPilot's) rule, then held param1 seconds, then
//    MISSION_ITEM_REACHED and the next item (ArduCopter sends MISSION_ITEM_REACHED when an item
//    completes, after its hold). MAV_CMD_DO_SET_MISSION_CURRENT (and MISSION_SET_CURRENT) make an
//    item current at once, replanned from the stopping point when the vehicle is moving (the
//    abort); MISSION_ CURRENT is sent on every change and at its requested rate. After the last
//    item the vehicle holds there in AUTO. NAV_LAND / NAV_RETURN_TO_LAUNCH items switch to LAND /
//    RTL. DO / CONDITION items run as AP_Mission runs them: those between two NAV items start
//    when the mission advances to the second one (a DO_SET_MISSION_CURRENT to a DO item runs it
//    and those after it up to the next NAV item, which becomes current), in order, a
//    CONDITION_DELAY holding back the ones after it for param1 s; the ones still waiting when the
//    NAV item completes are dropped. DO_CHANGE_SPEED (param1 0/1, param2 > 0 m/s) sets the
//    AUTO legs' horizontal speed (AC_WPNav::set_speed_NE via AutoNavigator::set_speed_xy; climb
//    and descent speeds, types 2/3, are stored and not flown: the legs are level); camera, gimbal
//    and ROI items are run and recorded (items_done()) and take no time. NAV_DELAY holds where
//    the vehicle is for param1 s (relative delays only). Making current the waypoint the vehicle
//    holds at restarts its hold (ArduCopter restarts the item: it is already there).
// Motion is flight::GuidedMotion (AUTO: flight::AutoMotion) stepped at ArduCopter's 400 Hz;
// time comes from a Clock
// (core/clock.hpp), so tests run on a ManualClock and `--speedup` scales real time.
#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/clock.hpp"
#include "flight/auto_motion.hpp"
#include "flight/motion.hpp"
#include "flight/params.hpp"
#include "mavlink/messages.hpp"
#include "mavlink/routing.hpp"
#include "mavlink/transport.hpp"

namespace staygo::vehicle {

struct VehicleConfig {
  // What it flies with and answers parameter reads with. `staygo vehicle` starts from
  // flight::arducopter_defaults() (WPNAV_SPEED 1000 cm/s); `--connect emulator` gets the run's.
  flight::FlightParams params;
  double home_lat_deg = 0.0;
  double home_lon_deg = 0.0;
  double home_alt_msl_m = 0.0;
  uint8_t sysid = 1;
  uint8_t compid = 1;                   // MAV_COMP_ID_AUTOPILOT1
  double disarm_delay_s = 10.0;         // DISARM_DELAY
  double rtl_alt_m = 15.0;              // RTL_ALT 1500 cm
  std::size_t max_mission_items = 700;  // storage for the mission (ArduPilot: board-dependent)
};

class Vehicle {
 public:
  Vehicle(const VehicleConfig& config, const Clock& clock);

  // Handles one message from a GCS (or another component) sent by (from_sysid, from_compid);
  // replies are appended to `out`, those for the sender addressed to it (COMMAND_ACK's and the
  // mission protocol's target_system / target_component, as ArduPilot fills them in).
  void handle(const mavlink::Message& msg, uint8_t from_sysid, uint8_t from_compid,
              std::vector<mavlink::Message>& out);
  // Advances the motion to the clock's time and appends the telemetry now due.
  void update(std::vector<mavlink::Message>& out);

  uint32_t mode() const { return mode_; }
  bool armed() const { return armed_; }
  bool landed() const { return landed_; }
  uint32_t time_boot_ms() const;
  double sim_time_s() const { return sim_time_s_; }
  // Position in the local NED frame of home, m.
  Eigen::Vector3d position_ned_m() const;
  Eigen::Vector3d velocity_ned_mps() const;
  // The stored mission (item 0 as uploaded; a download answers home there) and its current item.
  const std::vector<mavlink::MissionItemInt>& mission() const { return mission_; }
  uint16_t mission_current() const { return current_seq_; }
  // The DO items the mission has run (AUTO), in order: their item, command and time.
  struct DoneItem {
    uint16_t seq = 0;
    uint16_t command = 0;
    double at_s = 0;
  };
  const std::vector<DoneItem>& items_done() const { return items_done_; }

 private:
  // An upload in progress: the items so far, the next one asked for.
  struct Upload {
    uint8_t gcs_sysid = 0;
    uint8_t gcs_compid = 0;
    uint16_t count = 0;
    std::vector<mavlink::MissionItemInt> items;
    double requested_at_s = 0;
    int rerequests = 0;
  };
  void handle_mission(const mavlink::Message& msg, uint8_t from_sysid, uint8_t from_compid,
                      std::vector<mavlink::Message>& out);
  void request_item(std::vector<mavlink::Message>& out);
  mavlink::MavResult set_mission_current(uint32_t seq, std::vector<mavlink::Message>& out);
  void start_nav(std::size_t from_seq, std::vector<mavlink::Message>& out);
  void run_do_items();
  void step_auto(std::vector<mavlink::Message>& out);
  mavlink::MissionCurrent mission_current_message() const;
  Eigen::Vector3d item_enu(const mavlink::MissionItemInt& item) const;
  const flight::KinematicState& state() const;
  Eigen::Vector3d destination_enu() const;
  mavlink::MavResult set_mode(uint32_t custom_mode, std::vector<mavlink::Message>& out);
  mavlink::MavResult command(uint16_t command, const std::array<float, 7>& p,
                             std::vector<mavlink::Message>& out);
  mavlink::MavResult arm(bool arm, bool force, std::vector<mavlink::Message>& out);
  void set_target_ned(const Eigen::Vector3d& ned_m);
  void step_physics(std::vector<mavlink::Message>& out);
  void text(mavlink::Severity s, const std::string& msg, std::vector<mavlink::Message>& out);
  std::optional<mavlink::Message> telemetry(uint32_t msgid) const;
  mavlink::Heartbeat heartbeat() const;
  std::optional<mavlink::ParamValue> param_value(std::string_view name, int index) const;

  VehicleConfig config_;
  const Clock& clock_;
  flight::GuidedMotion motion_;
  uint32_t mode_ = mavlink::copter_mode::stabilize;
  bool armed_ = false;
  bool landed_ = true;
  double armed_at_s_ = 0.0;
  double sim_time_s_ = 0.0;
  std::optional<double> climb_starts_at_s_;  // takeoff accepted, motors spooling up
  double takeoff_alt_m_ = 0.0;
  bool rtl_returning_ = false;
  // LAND's vertical (and RTL's final descent): the flight model's LandDescent; the
  // position controller keeps the horizontal position meanwhile.
  std::optional<flight::LandDescent> land_;
  // AUTO: the mission's motion (the AUTO profile's own code).
  std::optional<flight::AutoNavigator> auto_;
  std::optional<double> hold_ends_at_s_;   // reached the current waypoint: holding until then
  std::optional<double> delay_ends_at_s_;  // the current item is a NAV_DELAY: until then
  // The DO / CONDITION items to run beside the current NAV item, in order, and the end of a
  // CONDITION_DELAY holding back those after it.
  std::vector<uint16_t> do_queue_;
  std::optional<double> do_blocked_until_s_;
  std::vector<DoneItem> items_done_;
  bool mission_done_ = false;
  std::vector<mavlink::MissionItemInt> mission_;
  uint16_t current_seq_ = 0;
  std::optional<Upload> upload_;
  std::map<uint32_t, double> interval_s_;  // msgid -> period
  std::map<uint32_t, double> next_due_s_;
};

// Serves one vehicle over one or more connections (`staygo vehicle --listen A --listen B`, as
// SITL's serial ports): poll() reads what arrived on each (waiting up to timeout_ms in all),
// routes it as ArduPilot does (mavlink/routing.hpp: what is not for the vehicle goes on to the
// link its target was seen on, a HEARTBEAT or a broadcast to every other link), hands the
// vehicle what is for it, advances the vehicle and sends its replies to the link of their
// target and its telemetry and STATUSTEXTs to every link.
class VehicleServer {
 public:
  VehicleServer(Vehicle& vehicle, std::vector<mavlink::Connection*> connections,
                uint8_t sysid = VehicleConfig{}.sysid, uint8_t compid = VehicleConfig{}.compid);
  VehicleServer(Vehicle& vehicle, mavlink::Connection& connection)
      : VehicleServer(vehicle, std::vector<mavlink::Connection*>{&connection}) {}
  Status poll(int timeout_ms);

 private:
  Vehicle& vehicle_;
  std::vector<mavlink::Connection*> connections_;
  mavlink::RoutingTable routes_;
};

}  // namespace staygo::vehicle
