#pragma once
// Typed MAVLink messages for a GUIDED mission, transcribed from mavlink/mavlink
// message_definitions/v1.0/minimal.xml (HEARTBEAT) and common.xml. Each struct lists its
// fields in XML declaration order (kFields, members()); the wire order, payload lengths and
// CRC_EXTRA are computed from that list by mavlink/layout.hpp, as MAVLink's generator does.
// Units are MAVLink's own (degE7, mm, cm/s, ms), named in the members where it helps.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <variant>

namespace staygo::mavlink {

// One field as declared in the XML. `type` is the XML type without the array suffix
// ("uint8_t_mavlink_version" keeps its name: the CRC_EXTRA uses "uint8_t" for it).
struct FieldDef {
  const char* name;
  const char* type;
  int array_len;  // 0: scalar
  bool extension;
};

// ---- enums (values from common.xml / minimal.xml; ArduCopter modes from ArduCopter/mode.h) ----

namespace mode_flag {  // MAV_MODE_FLAG
inline constexpr uint8_t custom_mode_enabled = 1;
inline constexpr uint8_t test_enabled = 2;
inline constexpr uint8_t auto_enabled = 4;
inline constexpr uint8_t guided_enabled = 8;
inline constexpr uint8_t stabilize_enabled = 16;
inline constexpr uint8_t hil_enabled = 32;
inline constexpr uint8_t manual_input_enabled = 64;
inline constexpr uint8_t safety_armed = 128;
}  // namespace mode_flag

enum class MavState : uint8_t {
  uninit = 0,
  boot = 1,
  calibrating = 2,
  standby = 3,
  active = 4,
  critical = 5,
  emergency = 6,
  poweroff = 7,
  flight_termination = 8,
};
enum class MavType : uint8_t {
  generic = 0,
  fixed_wing = 1,
  quadrotor = 2,
  gcs = 6,
  onboard_controller = 18,
};
// MAV_COMPONENT ids staygo uses: the autopilot's, a ground station's (Mission Planner's), and the
// one staygo is by default on the vehicle (MAV_COMP_ID_ONBOARD_COMPUTER).
namespace component {
inline constexpr uint8_t autopilot1 = 1;
inline constexpr uint8_t missionplanner = 190;
inline constexpr uint8_t onboard_computer = 191;
}  // namespace component
enum class MavAutopilot : uint8_t { generic = 0, ardupilotmega = 3, invalid = 8, px4 = 12 };
enum class MavResult : uint8_t {
  accepted = 0,
  temporarily_rejected = 1,
  denied = 2,
  unsupported = 3,
  failed = 4,
  in_progress = 5,
  cancelled = 6,
};
namespace cmd {  // MAV_CMD
inline constexpr uint16_t nav_waypoint = 16;
inline constexpr uint16_t nav_return_to_launch = 20;
inline constexpr uint16_t nav_land = 21;
inline constexpr uint16_t nav_takeoff = 22;
inline constexpr uint16_t nav_delay = 93;
inline constexpr uint16_t nav_last = 95;  // MAV_CMD_NAV_LAST: ids up to it are NAV commands
inline constexpr uint16_t condition_delay = 112;
inline constexpr uint16_t do_set_mode = 176;
inline constexpr uint16_t do_change_speed = 178;
inline constexpr uint16_t do_pause_continue = 193;
inline constexpr uint16_t do_set_roi_location = 195;
inline constexpr uint16_t do_set_roi_none = 197;
inline constexpr uint16_t do_set_roi = 201;
inline constexpr uint16_t do_digicam_control = 203;
inline constexpr uint16_t do_mount_control = 205;
inline constexpr uint16_t do_set_cam_trigg_dist = 206;
inline constexpr uint16_t do_set_mission_current = 224;
inline constexpr uint16_t image_start_capture = 2000;
inline constexpr uint16_t image_stop_capture = 2001;
// A NAV command moves the vehicle (or holds it, NAV_DELAY); DO and CONDITION commands run beside
// the NAV command they follow (ArduPilot's AP_Mission::is_nav_cmd).
constexpr bool is_nav(uint16_t command) { return command <= nav_last; }
// The camera, gimbal and ROI commands: they point or trigger a payload and take no flight time.
constexpr bool is_payload(uint16_t command) {
  return command == do_set_roi_location || command == do_set_roi_none || command == do_set_roi ||
         command == do_digicam_control || command == do_mount_control ||
         command == do_set_cam_trigg_dist || command == image_start_capture ||
         command == image_stop_capture;
}
inline constexpr uint16_t component_arm_disarm = 400;
inline constexpr uint16_t set_message_interval = 511;
inline constexpr uint16_t request_message = 512;
}  // namespace cmd
namespace frame {  // MAV_FRAME
inline constexpr uint8_t global = 0;
inline constexpr uint8_t local_ned = 1;
inline constexpr uint8_t mission = 2;
inline constexpr uint8_t global_relative_alt = 3;
inline constexpr uint8_t global_int = 5;
inline constexpr uint8_t global_relative_alt_int = 6;
inline constexpr uint8_t local_offset_ned = 7;
inline constexpr uint8_t body_ned = 8;
inline constexpr uint8_t body_offset_ned = 9;
}  // namespace frame
// MAV_PARAM_TYPE: the real type of a parameter sent in PARAM_VALUE's float. ArduPilot sends
// AP_Int8/16/32 as INT8/INT16/INT32 and AP_Float as REAL32, every value C-cast to float
// (GCS_Param.cpp: cast_to_float; MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST).
enum class MavParamType : uint8_t {
  uint8 = 1,
  int8 = 2,
  uint16 = 3,
  int16 = 4,
  uint32 = 5,
  int32 = 6,
  uint64 = 7,
  int64 = 8,
  real32 = 9,
  real64 = 10,
};
enum class LandedState : uint8_t {
  undefined = 0,
  on_ground = 1,
  in_air = 2,
  takeoff = 3,
  landing = 4
};
enum class Severity : uint8_t {
  emergency = 0,
  alert = 1,
  critical = 2,
  error = 3,
  warning = 4,
  notice = 5,
  info = 6,
  debug = 7,
};
namespace copter_mode {  // ArduCopter custom_mode numbers
inline constexpr uint32_t stabilize = 0;
inline constexpr uint32_t auto_mission = 3;  // AUTO
inline constexpr uint32_t guided = 4;
inline constexpr uint32_t loiter = 5;
inline constexpr uint32_t rtl = 6;
inline constexpr uint32_t land = 9;
inline constexpr uint32_t brake = 17;
}  // namespace copter_mode
std::string_view copter_mode_name(uint32_t custom_mode);  // "GUIDED", ... or "" if unknown
// "MAV_CMD_NAV_TAKEOFF", ... for the commands named in cmd::, else "MAV_CMD 183".
std::string command_name(uint16_t command);

// MAV_MISSION_RESULT (MISSION_ACK.type).
enum class MissionResult : uint8_t {
  accepted = 0,
  error = 1,
  unsupported_frame = 2,
  unsupported = 3,
  no_space = 4,
  invalid = 5,
  invalid_param1 = 6,
  invalid_param2 = 7,
  invalid_param3 = 8,
  invalid_param4 = 9,
  invalid_param5_x = 10,
  invalid_param6_y = 11,
  invalid_param7 = 12,
  invalid_sequence = 13,
  denied = 14,
  operation_cancelled = 15,
};
std::string_view mission_result_name(uint8_t type);  // "MAV_MISSION_NO_SPACE", ...
inline constexpr uint8_t kMissionTypeMission = 0;    // MAV_MISSION_TYPE_MISSION
// MISSION_STATE (MISSION_CURRENT.mission_state).
enum class MissionState : uint8_t {
  unknown = 0,
  no_mission = 1,
  not_started = 2,
  active = 3,
  paused = 4,
  complete = 5,
};

// POSITION_TARGET_TYPEMASK bits: a set bit means "ignore this field".
namespace typemask {
inline constexpr uint16_t x_ignore = 1, y_ignore = 2, z_ignore = 4;
inline constexpr uint16_t vx_ignore = 8, vy_ignore = 16, vz_ignore = 32;
inline constexpr uint16_t ax_ignore = 64, ay_ignore = 128, az_ignore = 256;
inline constexpr uint16_t force_set = 512, yaw_ignore = 1024, yaw_rate_ignore = 2048;
// Position only: velocity, acceleration, yaw and yaw rate ignored (0x0DF8).
inline constexpr uint16_t position_only = 0x0DF8;
}  // namespace typemask

// ---- messages ----

struct Heartbeat {
  static constexpr uint32_t kId = 0;
  static constexpr const char* kName = "HEARTBEAT";
  static constexpr std::array kFields{
      FieldDef{"type", "uint8_t", 0, false},
      FieldDef{"autopilot", "uint8_t", 0, false},
      FieldDef{"base_mode", "uint8_t", 0, false},
      FieldDef{"custom_mode", "uint32_t", 0, false},
      FieldDef{"system_status", "uint8_t", 0, false},
      FieldDef{"mavlink_version", "uint8_t_mavlink_version", 0, false},
  };
  uint8_t type = 0;
  uint8_t autopilot = 0;
  uint8_t base_mode = 0;
  uint32_t custom_mode = 0;
  uint8_t system_status = 0;
  uint8_t mavlink_version = 3;
  auto members() {
    return std::tie(type, autopilot, base_mode, custom_mode, system_status, mavlink_version);
  }
};

struct SysStatus {
  static constexpr uint32_t kId = 1;
  static constexpr const char* kName = "SYS_STATUS";
  static constexpr std::array kFields{
      FieldDef{"onboard_control_sensors_present", "uint32_t", 0, false},
      FieldDef{"onboard_control_sensors_enabled", "uint32_t", 0, false},
      FieldDef{"onboard_control_sensors_health", "uint32_t", 0, false},
      FieldDef{"load", "uint16_t", 0, false},
      FieldDef{"voltage_battery", "uint16_t", 0, false},
      FieldDef{"current_battery", "int16_t", 0, false},
      FieldDef{"battery_remaining", "int8_t", 0, false},
      FieldDef{"drop_rate_comm", "uint16_t", 0, false},
      FieldDef{"errors_comm", "uint16_t", 0, false},
      FieldDef{"errors_count1", "uint16_t", 0, false},
      FieldDef{"errors_count2", "uint16_t", 0, false},
      FieldDef{"errors_count3", "uint16_t", 0, false},
      FieldDef{"errors_count4", "uint16_t", 0, false},
      FieldDef{"onboard_control_sensors_present_extended", "uint32_t", 0, true},
      FieldDef{"onboard_control_sensors_enabled_extended", "uint32_t", 0, true},
      FieldDef{"onboard_control_sensors_health_extended", "uint32_t", 0, true},
  };
  uint32_t onboard_control_sensors_present = 0;
  uint32_t onboard_control_sensors_enabled = 0;
  uint32_t onboard_control_sensors_health = 0;
  uint16_t load_dpercent = 0;  // d%
  uint16_t voltage_battery_mv = 0;
  int16_t current_battery_ca = 0;
  int8_t battery_remaining_pct = 0;
  uint16_t drop_rate_comm_cpercent = 0;
  uint16_t errors_comm = 0;
  uint16_t errors_count1 = 0;
  uint16_t errors_count2 = 0;
  uint16_t errors_count3 = 0;
  uint16_t errors_count4 = 0;
  uint32_t onboard_control_sensors_present_extended = 0;
  uint32_t onboard_control_sensors_enabled_extended = 0;
  uint32_t onboard_control_sensors_health_extended = 0;
  auto members() {
    return std::tie(
        onboard_control_sensors_present, onboard_control_sensors_enabled,
        onboard_control_sensors_health, load_dpercent, voltage_battery_mv, current_battery_ca,
        battery_remaining_pct, drop_rate_comm_cpercent, errors_comm, errors_count1, errors_count2,
        errors_count3, errors_count4, onboard_control_sensors_present_extended,
        onboard_control_sensors_enabled_extended, onboard_control_sensors_health_extended);
  }
};

struct SetMode {
  static constexpr uint32_t kId = 11;
  static constexpr const char* kName = "SET_MODE";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"base_mode", "uint8_t", 0, false},
      FieldDef{"custom_mode", "uint32_t", 0, false},
  };
  uint8_t target_system = 0;
  uint8_t base_mode = 0;
  uint32_t custom_mode = 0;
  auto members() { return std::tie(target_system, base_mode, custom_mode); }
};

// A parameter id: 16 chars, NUL-terminated only when shorter (an id of exactly 16 chars has no
// NUL; mavlink.io "Parameter Protocol", Parameter Encoding).
using ParamId = std::array<char, 16>;
std::string param_id_string(const ParamId& id);  // up to the first NUL, at most 16 chars
ParamId make_param_id(std::string_view name);    // truncated to 16 chars, NUL-padded

struct ParamRequestRead {
  static constexpr uint32_t kId = 20;
  static constexpr const char* kName = "PARAM_REQUEST_READ";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"param_id", "char", 16, false},
      FieldDef{"param_index", "int16_t", 0, false},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  ParamId param_id{};
  int16_t param_index = -1;  // -1: look the parameter up by param_id
  auto members() { return std::tie(target_system, target_component, param_id, param_index); }
};

struct ParamRequestList {
  static constexpr uint32_t kId = 21;
  static constexpr const char* kName = "PARAM_REQUEST_LIST";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  auto members() { return std::tie(target_system, target_component); }
};

struct ParamValue {
  static constexpr uint32_t kId = 22;
  static constexpr const char* kName = "PARAM_VALUE";
  static constexpr std::array kFields{
      FieldDef{"param_id", "char", 16, false},       FieldDef{"param_value", "float", 0, false},
      FieldDef{"param_type", "uint8_t", 0, false},   FieldDef{"param_count", "uint16_t", 0, false},
      FieldDef{"param_index", "uint16_t", 0, false},
  };
  ParamId param_id{};
  float param_value = 0;
  uint8_t param_type = 0;  // MavParamType
  uint16_t param_count = 0;
  // The index; ArduPilot answers a read by name with 65535 (its -1 as uint16_t).
  uint16_t param_index = 0;
  auto members() { return std::tie(param_id, param_value, param_type, param_count, param_index); }
};

struct ParamSet {
  static constexpr uint32_t kId = 23;
  static constexpr const char* kName = "PARAM_SET";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"param_id", "char", 16, false},
      FieldDef{"param_value", "float", 0, false},
      FieldDef{"param_type", "uint8_t", 0, false},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  ParamId param_id{};
  float param_value = 0;
  uint8_t param_type = 0;  // MavParamType
  auto members() {
    return std::tie(target_system, target_component, param_id, param_value, param_type);
  }
};

struct LocalPositionNed {
  static constexpr uint32_t kId = 32;
  static constexpr const char* kName = "LOCAL_POSITION_NED";
  static constexpr std::array kFields{
      FieldDef{"time_boot_ms", "uint32_t", 0, false},
      FieldDef{"x", "float", 0, false},
      FieldDef{"y", "float", 0, false},
      FieldDef{"z", "float", 0, false},
      FieldDef{"vx", "float", 0, false},
      FieldDef{"vy", "float", 0, false},
      FieldDef{"vz", "float", 0, false},
  };
  uint32_t time_boot_ms = 0;
  float x_m = 0, y_m = 0, z_m = 0;
  float vx_mps = 0, vy_mps = 0, vz_mps = 0;
  auto members() { return std::tie(time_boot_ms, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps); }
};

struct GlobalPositionInt {
  static constexpr uint32_t kId = 33;
  static constexpr const char* kName = "GLOBAL_POSITION_INT";
  static constexpr std::array kFields{
      FieldDef{"time_boot_ms", "uint32_t", 0, false},
      FieldDef{"lat", "int32_t", 0, false},
      FieldDef{"lon", "int32_t", 0, false},
      FieldDef{"alt", "int32_t", 0, false},
      FieldDef{"relative_alt", "int32_t", 0, false},
      FieldDef{"vx", "int16_t", 0, false},
      FieldDef{"vy", "int16_t", 0, false},
      FieldDef{"vz", "int16_t", 0, false},
      FieldDef{"hdg", "uint16_t", 0, false},
  };
  uint32_t time_boot_ms = 0;
  int32_t lat_degE7 = 0;
  int32_t lon_degE7 = 0;
  int32_t alt_mm = 0;  // MSL
  int32_t relative_alt_mm = 0;
  int16_t vx_cmps = 0, vy_cmps = 0, vz_cmps = 0;
  uint16_t hdg_cdeg = 0;
  auto members() {
    return std::tie(time_boot_ms, lat_degE7, lon_degE7, alt_mm, relative_alt_mm, vx_cmps, vy_cmps,
                    vz_cmps, hdg_cdeg);
  }
};

struct MissionRequest {  // deprecated: answered with MISSION_ITEM_INT, as the protocol says
  static constexpr uint32_t kId = 40;
  static constexpr const char* kName = "MISSION_REQUEST";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"seq", "uint16_t", 0, false},
      FieldDef{"mission_type", "uint8_t", 0, true},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint16_t seq = 0;
  uint8_t mission_type = 0;
  auto members() { return std::tie(target_system, target_component, seq, mission_type); }
};

struct MissionSetCurrent {
  static constexpr uint32_t kId = 41;
  static constexpr const char* kName = "MISSION_SET_CURRENT";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"seq", "uint16_t", 0, false},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint16_t seq = 0;
  auto members() { return std::tie(target_system, target_component, seq); }
};

struct MissionCurrent {
  static constexpr uint32_t kId = 42;
  static constexpr const char* kName = "MISSION_CURRENT";
  static constexpr std::array kFields{
      FieldDef{"seq", "uint16_t", 0, false},
      FieldDef{"total", "uint16_t", 0, true},
      FieldDef{"mission_state", "uint8_t", 0, true},
      FieldDef{"mission_mode", "uint8_t", 0, true},
      FieldDef{"mission_id", "uint32_t", 0, true},
      FieldDef{"fence_id", "uint32_t", 0, true},
      FieldDef{"rally_points_id", "uint32_t", 0, true},
  };
  uint16_t seq = 0;
  uint16_t total = 0;         // UINT16_MAX: no mission
  uint8_t mission_state = 0;  // MissionState
  uint8_t mission_mode = 0;   // 1: in a mission mode (AUTO)
  uint32_t mission_id = 0;
  uint32_t fence_id = 0;
  uint32_t rally_points_id = 0;
  auto members() {
    return std::tie(seq, total, mission_state, mission_mode, mission_id, fence_id, rally_points_id);
  }
};

struct MissionRequestList {
  static constexpr uint32_t kId = 43;
  static constexpr const char* kName = "MISSION_REQUEST_LIST";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"mission_type", "uint8_t", 0, true},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint8_t mission_type = 0;
  auto members() { return std::tie(target_system, target_component, mission_type); }
};

struct MissionCount {
  static constexpr uint32_t kId = 44;
  static constexpr const char* kName = "MISSION_COUNT";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"count", "uint16_t", 0, false},
      FieldDef{"mission_type", "uint8_t", 0, true},
      FieldDef{"opaque_id", "uint32_t", 0, true},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint16_t count = 0;
  uint8_t mission_type = 0;
  uint32_t opaque_id = 0;
  auto members() {
    return std::tie(target_system, target_component, count, mission_type, opaque_id);
  }
};

struct MissionClearAll {
  static constexpr uint32_t kId = 45;
  static constexpr const char* kName = "MISSION_CLEAR_ALL";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"mission_type", "uint8_t", 0, true},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint8_t mission_type = 0;
  auto members() { return std::tie(target_system, target_component, mission_type); }
};

struct MissionItemReached {
  static constexpr uint32_t kId = 46;
  static constexpr const char* kName = "MISSION_ITEM_REACHED";
  static constexpr std::array kFields{FieldDef{"seq", "uint16_t", 0, false}};
  uint16_t seq = 0;
  auto members() { return std::tie(seq); }
};

struct MissionAck {
  static constexpr uint32_t kId = 47;
  static constexpr const char* kName = "MISSION_ACK";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"type", "uint8_t", 0, false},
      FieldDef{"mission_type", "uint8_t", 0, true},
      FieldDef{"opaque_id", "uint32_t", 0, true},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint8_t type = 0;  // MissionResult
  uint8_t mission_type = 0;
  uint32_t opaque_id = 0;
  auto members() {
    return std::tie(target_system, target_component, type, mission_type, opaque_id);
  }
};

struct MissionRequestInt {
  static constexpr uint32_t kId = 51;
  static constexpr const char* kName = "MISSION_REQUEST_INT";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"seq", "uint16_t", 0, false},
      FieldDef{"mission_type", "uint8_t", 0, true},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint16_t seq = 0;
  uint8_t mission_type = 0;
  auto members() { return std::tie(target_system, target_component, seq, mission_type); }
};

struct MissionItemInt {
  static constexpr uint32_t kId = 73;
  static constexpr const char* kName = "MISSION_ITEM_INT";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"seq", "uint16_t", 0, false},
      FieldDef{"frame", "uint8_t", 0, false},
      FieldDef{"command", "uint16_t", 0, false},
      FieldDef{"current", "uint8_t", 0, false},
      FieldDef{"autocontinue", "uint8_t", 0, false},
      FieldDef{"param1", "float", 0, false},
      FieldDef{"param2", "float", 0, false},
      FieldDef{"param3", "float", 0, false},
      FieldDef{"param4", "float", 0, false},
      FieldDef{"x", "int32_t", 0, false},
      FieldDef{"y", "int32_t", 0, false},
      FieldDef{"z", "float", 0, false},
      FieldDef{"mission_type", "uint8_t", 0, true},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint16_t seq = 0;
  uint8_t frame = 0;
  uint16_t command = 0;
  uint8_t current = 0;
  uint8_t autocontinue = 1;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
  int32_t x = 0;  // latitude degE7 (global frames)
  int32_t y = 0;  // longitude degE7
  float z = 0;    // altitude m
  uint8_t mission_type = 0;
  auto members() {
    return std::tie(target_system, target_component, seq, frame, command, current, autocontinue,
                    param1, param2, param3, param4, x, y, z, mission_type);
  }
};

struct CommandInt {
  static constexpr uint32_t kId = 75;
  static constexpr const char* kName = "COMMAND_INT";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"frame", "uint8_t", 0, false},
      FieldDef{"command", "uint16_t", 0, false},
      FieldDef{"current", "uint8_t", 0, false},
      FieldDef{"autocontinue", "uint8_t", 0, false},
      FieldDef{"param1", "float", 0, false},
      FieldDef{"param2", "float", 0, false},
      FieldDef{"param3", "float", 0, false},
      FieldDef{"param4", "float", 0, false},
      FieldDef{"x", "int32_t", 0, false},
      FieldDef{"y", "int32_t", 0, false},
      FieldDef{"z", "float", 0, false},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint8_t frame = 0;
  uint16_t command = 0;
  uint8_t current = 0;
  uint8_t autocontinue = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
  int32_t x = 0;  // latitude degE7 or local x in m*1e4, depending on frame
  int32_t y = 0;
  float z = 0;
  auto members() {
    return std::tie(target_system, target_component, frame, command, current, autocontinue, param1,
                    param2, param3, param4, x, y, z);
  }
};

struct CommandLong {
  static constexpr uint32_t kId = 76;
  static constexpr const char* kName = "COMMAND_LONG";
  static constexpr std::array kFields{
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"command", "uint16_t", 0, false},
      FieldDef{"confirmation", "uint8_t", 0, false},
      FieldDef{"param1", "float", 0, false},
      FieldDef{"param2", "float", 0, false},
      FieldDef{"param3", "float", 0, false},
      FieldDef{"param4", "float", 0, false},
      FieldDef{"param5", "float", 0, false},
      FieldDef{"param6", "float", 0, false},
      FieldDef{"param7", "float", 0, false},
  };
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint16_t command = 0;
  uint8_t confirmation = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0, param5 = 0, param6 = 0, param7 = 0;
  auto members() {
    return std::tie(target_system, target_component, command, confirmation, param1, param2, param3,
                    param4, param5, param6, param7);
  }
};

struct CommandAck {
  static constexpr uint32_t kId = 77;
  static constexpr const char* kName = "COMMAND_ACK";
  static constexpr std::array kFields{
      FieldDef{"command", "uint16_t", 0, false},
      FieldDef{"result", "uint8_t", 0, false},
      FieldDef{"progress", "uint8_t", 0, true},
      FieldDef{"result_param2", "int32_t", 0, true},
      FieldDef{"target_system", "uint8_t", 0, true},
      FieldDef{"target_component", "uint8_t", 0, true},
  };
  uint16_t command = 0;
  uint8_t result = 0;  // MavResult
  uint8_t progress = 0;
  int32_t result_param2 = 0;
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  auto members() {
    return std::tie(command, result, progress, result_param2, target_system, target_component);
  }
};

#define STAYGO_MAVLINK_TARGET_FIELDS                                          \
  FieldDef{"vx", "float", 0, false}, FieldDef{"vy", "float", 0, false},       \
      FieldDef{"vz", "float", 0, false}, FieldDef{"afx", "float", 0, false},  \
      FieldDef{"afy", "float", 0, false}, FieldDef{"afz", "float", 0, false}, \
      FieldDef{"yaw", "float", 0, false}, FieldDef {                          \
    "yaw_rate", "float", 0, false                                             \
  }

struct SetPositionTargetLocalNed {
  static constexpr uint32_t kId = 84;
  static constexpr const char* kName = "SET_POSITION_TARGET_LOCAL_NED";
  static constexpr std::array kFields{
      FieldDef{"time_boot_ms", "uint32_t", 0, false},
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"coordinate_frame", "uint8_t", 0, false},
      FieldDef{"type_mask", "uint16_t", 0, false},
      FieldDef{"x", "float", 0, false},
      FieldDef{"y", "float", 0, false},
      FieldDef{"z", "float", 0, false},
      STAYGO_MAVLINK_TARGET_FIELDS,
  };
  uint32_t time_boot_ms = 0;
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint8_t coordinate_frame = frame::local_ned;
  uint16_t type_mask = typemask::position_only;
  float x_m = 0, y_m = 0, z_m = 0;
  float vx_mps = 0, vy_mps = 0, vz_mps = 0;
  float afx_mps2 = 0, afy_mps2 = 0, afz_mps2 = 0;
  float yaw_rad = 0, yaw_rate_radps = 0;
  auto members() {
    return std::tie(time_boot_ms, target_system, target_component, coordinate_frame, type_mask, x_m,
                    y_m, z_m, vx_mps, vy_mps, vz_mps, afx_mps2, afy_mps2, afz_mps2, yaw_rad,
                    yaw_rate_radps);
  }
};

struct PositionTargetLocalNed {
  static constexpr uint32_t kId = 85;
  static constexpr const char* kName = "POSITION_TARGET_LOCAL_NED";
  static constexpr std::array kFields{
      FieldDef{"time_boot_ms", "uint32_t", 0, false},
      FieldDef{"coordinate_frame", "uint8_t", 0, false},
      FieldDef{"type_mask", "uint16_t", 0, false},
      FieldDef{"x", "float", 0, false},
      FieldDef{"y", "float", 0, false},
      FieldDef{"z", "float", 0, false},
      STAYGO_MAVLINK_TARGET_FIELDS,
  };
  uint32_t time_boot_ms = 0;
  uint8_t coordinate_frame = frame::local_ned;
  uint16_t type_mask = 0;
  float x_m = 0, y_m = 0, z_m = 0;
  float vx_mps = 0, vy_mps = 0, vz_mps = 0;
  float afx_mps2 = 0, afy_mps2 = 0, afz_mps2 = 0;
  float yaw_rad = 0, yaw_rate_radps = 0;
  auto members() {
    return std::tie(time_boot_ms, coordinate_frame, type_mask, x_m, y_m, z_m, vx_mps, vy_mps,
                    vz_mps, afx_mps2, afy_mps2, afz_mps2, yaw_rad, yaw_rate_radps);
  }
};

struct SetPositionTargetGlobalInt {
  static constexpr uint32_t kId = 86;
  static constexpr const char* kName = "SET_POSITION_TARGET_GLOBAL_INT";
  static constexpr std::array kFields{
      FieldDef{"time_boot_ms", "uint32_t", 0, false},
      FieldDef{"target_system", "uint8_t", 0, false},
      FieldDef{"target_component", "uint8_t", 0, false},
      FieldDef{"coordinate_frame", "uint8_t", 0, false},
      FieldDef{"type_mask", "uint16_t", 0, false},
      FieldDef{"lat_int", "int32_t", 0, false},
      FieldDef{"lon_int", "int32_t", 0, false},
      FieldDef{"alt", "float", 0, false},
      STAYGO_MAVLINK_TARGET_FIELDS,
  };
  uint32_t time_boot_ms = 0;
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint8_t coordinate_frame = frame::global_relative_alt_int;
  uint16_t type_mask = typemask::position_only;
  int32_t lat_degE7 = 0;
  int32_t lon_degE7 = 0;
  float alt_m = 0;
  float vx_mps = 0, vy_mps = 0, vz_mps = 0;
  float afx_mps2 = 0, afy_mps2 = 0, afz_mps2 = 0;
  float yaw_rad = 0, yaw_rate_radps = 0;
  auto members() {
    return std::tie(time_boot_ms, target_system, target_component, coordinate_frame, type_mask,
                    lat_degE7, lon_degE7, alt_m, vx_mps, vy_mps, vz_mps, afx_mps2, afy_mps2,
                    afz_mps2, yaw_rad, yaw_rate_radps);
  }
};

struct PositionTargetGlobalInt {
  static constexpr uint32_t kId = 87;
  static constexpr const char* kName = "POSITION_TARGET_GLOBAL_INT";
  static constexpr std::array kFields{
      FieldDef{"time_boot_ms", "uint32_t", 0, false},
      FieldDef{"coordinate_frame", "uint8_t", 0, false},
      FieldDef{"type_mask", "uint16_t", 0, false},
      FieldDef{"lat_int", "int32_t", 0, false},
      FieldDef{"lon_int", "int32_t", 0, false},
      FieldDef{"alt", "float", 0, false},
      STAYGO_MAVLINK_TARGET_FIELDS,
  };
  uint32_t time_boot_ms = 0;
  uint8_t coordinate_frame = frame::global_relative_alt_int;
  uint16_t type_mask = 0;
  int32_t lat_degE7 = 0;
  int32_t lon_degE7 = 0;
  float alt_m = 0;
  float vx_mps = 0, vy_mps = 0, vz_mps = 0;
  float afx_mps2 = 0, afy_mps2 = 0, afz_mps2 = 0;
  float yaw_rad = 0, yaw_rate_radps = 0;
  auto members() {
    return std::tie(time_boot_ms, coordinate_frame, type_mask, lat_degE7, lon_degE7, alt_m, vx_mps,
                    vy_mps, vz_mps, afx_mps2, afy_mps2, afz_mps2, yaw_rad, yaw_rate_radps);
  }
};
#undef STAYGO_MAVLINK_TARGET_FIELDS

struct HomePosition {
  static constexpr uint32_t kId = 242;
  static constexpr const char* kName = "HOME_POSITION";
  static constexpr std::array kFields{
      FieldDef{"latitude", "int32_t", 0, false},  FieldDef{"longitude", "int32_t", 0, false},
      FieldDef{"altitude", "int32_t", 0, false},  FieldDef{"x", "float", 0, false},
      FieldDef{"y", "float", 0, false},           FieldDef{"z", "float", 0, false},
      FieldDef{"q", "float", 4, false},           FieldDef{"approach_x", "float", 0, false},
      FieldDef{"approach_y", "float", 0, false},  FieldDef{"approach_z", "float", 0, false},
      FieldDef{"time_usec", "uint64_t", 0, true},
  };
  int32_t latitude_degE7 = 0;
  int32_t longitude_degE7 = 0;
  int32_t altitude_mm = 0;
  float x_m = 0, y_m = 0, z_m = 0;
  std::array<float, 4> q{1, 0, 0, 0};
  float approach_x_m = 0, approach_y_m = 0, approach_z_m = 0;
  uint64_t time_usec = 0;
  auto members() {
    return std::tie(latitude_degE7, longitude_degE7, altitude_mm, x_m, y_m, z_m, q, approach_x_m,
                    approach_y_m, approach_z_m, time_usec);
  }
};

struct ExtendedSysState {
  static constexpr uint32_t kId = 245;
  static constexpr const char* kName = "EXTENDED_SYS_STATE";
  static constexpr std::array kFields{
      FieldDef{"vtol_state", "uint8_t", 0, false},
      FieldDef{"landed_state", "uint8_t", 0, false},
  };
  uint8_t vtol_state = 0;
  uint8_t landed_state = 0;  // LandedState
  auto members() { return std::tie(vtol_state, landed_state); }
};

struct StatusText {
  static constexpr uint32_t kId = 253;
  static constexpr const char* kName = "STATUSTEXT";
  static constexpr std::array kFields{
      FieldDef{"severity", "uint8_t", 0, false},
      FieldDef{"text", "char", 50, false},
      FieldDef{"id", "uint16_t", 0, true},
      FieldDef{"chunk_seq", "uint8_t", 0, true},
  };
  uint8_t severity = 0;
  std::array<char, 50> text{};  // not NUL-terminated when all 50 are used
  uint16_t id = 0;
  uint8_t chunk_seq = 0;
  auto members() { return std::tie(severity, text, id, chunk_seq); }

  std::string text_string() const;    // up to the first NUL
  void set_text(std::string_view s);  // truncated to 50 bytes
};

// A named value a ground station plots (QGroundControl's MAVLink Inspector / Analyze, Mission
// Planner's Quick and Tuning views).
struct NamedValueFloat {
  static constexpr uint32_t kId = 251;
  static constexpr const char* kName = "NAMED_VALUE_FLOAT";
  static constexpr std::array kFields{
      FieldDef{"time_boot_ms", "uint32_t", 0, false},
      FieldDef{"name", "char", 10, false},
      FieldDef{"value", "float", 0, false},
  };
  uint32_t time_boot_ms = 0;
  std::array<char, 10> name{};  // not NUL-terminated when all 10 are used
  float value = 0;
  auto members() { return std::tie(time_boot_ms, name, value); }

  std::string name_string() const;    // up to the first NUL
  void set_name(std::string_view s);  // truncated to 10 bytes
};

using Message =
    std::variant<Heartbeat, SysStatus, SetMode, ParamRequestRead, ParamRequestList, ParamValue,
                 ParamSet, LocalPositionNed, GlobalPositionInt, MissionRequest, MissionSetCurrent,
                 MissionCurrent, MissionRequestList, MissionCount, MissionClearAll,
                 MissionItemReached, MissionAck, MissionRequestInt, MissionItemInt, CommandInt,
                 CommandLong, CommandAck, SetPositionTargetLocalNed, PositionTargetLocalNed,
                 SetPositionTargetGlobalInt, PositionTargetGlobalInt, HomePosition,
                 ExtendedSysState, NamedValueFloat, StatusText>;

uint32_t message_id(const Message& m);
std::string_view message_name(const Message& m);

// COMMAND_LONG helpers for the commands a GUIDED mission sends.
CommandLong make_command(uint8_t target_system, uint8_t target_component, uint16_t command,
                         std::array<float, 7> params = {});
// MAV_CMD_SET_MESSAGE_INTERVAL: interval_us > 0 sets the period, -1 disables, 0 = default.
CommandLong make_set_message_interval(uint8_t target_system, uint8_t target_component,
                                      uint32_t message_id, float interval_us);

}  // namespace staygo::mavlink
