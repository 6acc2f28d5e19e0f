#include "mavlink/messages.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

namespace staygo::mavlink {

// Each message's fields are written three times (kFields as in the XML, the members, members()):
// the compiler checks that the three agree, field by field, in count, order, C++ type and array
// length. kFields against the XML itself is checked by the node-mavlink cross-check (its code is
// generated from the same XML: tests/mavlink/node), through CRC_EXTRA and every byte.
namespace {

template <typename T>
constexpr bool is_xml_scalar(std::string_view type) {
  if constexpr (std::is_same_v<T, char>)
    return type == "char";
  else if constexpr (std::is_same_v<T, uint8_t>)
    return type == "uint8_t" || type == "uint8_t_mavlink_version";
  else if constexpr (std::is_same_v<T, int8_t>)
    return type == "int8_t";
  else if constexpr (std::is_same_v<T, uint16_t>)
    return type == "uint16_t";
  else if constexpr (std::is_same_v<T, int16_t>)
    return type == "int16_t";
  else if constexpr (std::is_same_v<T, uint32_t>)
    return type == "uint32_t";
  else if constexpr (std::is_same_v<T, int32_t>)
    return type == "int32_t";
  else if constexpr (std::is_same_v<T, uint64_t>)
    return type == "uint64_t";
  else if constexpr (std::is_same_v<T, int64_t>)
    return type == "int64_t";
  else if constexpr (std::is_same_v<T, float>)
    return type == "float";
  else if constexpr (std::is_same_v<T, double>)
    return type == "double";
  else
    return false;
}

template <typename T>
struct ArrayOf {
  static constexpr bool is_array = false;
};
template <typename T, std::size_t N>
struct ArrayOf<std::array<T, N>> {
  static constexpr bool is_array = true;
  using element = T;
  static constexpr std::size_t size = N;
};

template <typename T>
constexpr bool member_matches(const FieldDef& field) {
  if constexpr (ArrayOf<T>::is_array) {
    return field.array_len == static_cast<int>(ArrayOf<T>::size) &&
           is_xml_scalar<typename ArrayOf<T>::element>(field.type);
  } else {
    return field.array_len == 0 && is_xml_scalar<T>(field.type);
  }
}

template <typename M>
constexpr bool members_match_fields() {
  using Members = decltype(std::declval<M&>().members());
  constexpr std::size_t n = std::tuple_size_v<Members>;
  if constexpr (n != M::kFields.size()) {
    return false;
  } else {
    return []<std::size_t... I>(std::index_sequence<I...>) {
      return (
          member_matches<std::remove_cvref_t<std::tuple_element_t<I, Members>>>(M::kFields[I]) &&
          ...);
    }
    (std::make_index_sequence<n>{});
  }
}

template <typename... M>
constexpr bool all_match(std::variant<M...>*) {
  return (members_match_fields<M>() && ...);
}
static_assert(all_match(static_cast<Message*>(nullptr)),
              "a message's members() disagree with its kFields (count, order, type or length)");

}  // namespace

std::string command_name(uint16_t command) {
  switch (command) {
    case cmd::nav_waypoint:
      return "MAV_CMD_NAV_WAYPOINT";
    case cmd::nav_return_to_launch:
      return "MAV_CMD_NAV_RETURN_TO_LAUNCH";
    case cmd::nav_land:
      return "MAV_CMD_NAV_LAND";
    case cmd::nav_takeoff:
      return "MAV_CMD_NAV_TAKEOFF";
    case cmd::nav_delay:
      return "MAV_CMD_NAV_DELAY";
    case cmd::condition_delay:
      return "MAV_CMD_CONDITION_DELAY";
    case cmd::do_set_mode:
      return "MAV_CMD_DO_SET_MODE";
    case cmd::do_change_speed:
      return "MAV_CMD_DO_CHANGE_SPEED";
    case cmd::do_pause_continue:
      return "MAV_CMD_DO_PAUSE_CONTINUE";
    case cmd::do_set_roi_location:
      return "MAV_CMD_DO_SET_ROI_LOCATION";
    case cmd::do_set_roi_none:
      return "MAV_CMD_DO_SET_ROI_NONE";
    case cmd::do_set_roi:
      return "MAV_CMD_DO_SET_ROI";
    case cmd::do_digicam_control:
      return "MAV_CMD_DO_DIGICAM_CONTROL";
    case cmd::do_mount_control:
      return "MAV_CMD_DO_MOUNT_CONTROL";
    case cmd::do_set_cam_trigg_dist:
      return "MAV_CMD_DO_SET_CAM_TRIGG_DIST";
    case cmd::do_set_mission_current:
      return "MAV_CMD_DO_SET_MISSION_CURRENT";
    case cmd::component_arm_disarm:
      return "MAV_CMD_COMPONENT_ARM_DISARM";
    case cmd::set_message_interval:
      return "MAV_CMD_SET_MESSAGE_INTERVAL";
    case cmd::request_message:
      return "MAV_CMD_REQUEST_MESSAGE";
    case cmd::image_start_capture:
      return "MAV_CMD_IMAGE_START_CAPTURE";
    case cmd::image_stop_capture:
      return "MAV_CMD_IMAGE_STOP_CAPTURE";
    default:
      return fmt::format("MAV_CMD {}", command);
  }
}

std::string_view copter_mode_name(uint32_t custom_mode) {
  switch (custom_mode) {
    case copter_mode::stabilize:
      return "STABILIZE";
    case copter_mode::auto_mission:
      return "AUTO";
    case copter_mode::guided:
      return "GUIDED";
    case copter_mode::loiter:
      return "LOITER";
    case copter_mode::rtl:
      return "RTL";
    case copter_mode::land:
      return "LAND";
    case copter_mode::brake:
      return "BRAKE";
    default:
      return "";
  }
}

std::string_view mission_result_name(uint8_t type) {
  static constexpr std::string_view names[] = {"MAV_MISSION_ACCEPTED",
                                               "MAV_MISSION_ERROR",
                                               "MAV_MISSION_UNSUPPORTED_FRAME",
                                               "MAV_MISSION_UNSUPPORTED",
                                               "MAV_MISSION_NO_SPACE",
                                               "MAV_MISSION_INVALID",
                                               "MAV_MISSION_INVALID_PARAM1",
                                               "MAV_MISSION_INVALID_PARAM2",
                                               "MAV_MISSION_INVALID_PARAM3",
                                               "MAV_MISSION_INVALID_PARAM4",
                                               "MAV_MISSION_INVALID_PARAM5_X",
                                               "MAV_MISSION_INVALID_PARAM6_Y",
                                               "MAV_MISSION_INVALID_PARAM7",
                                               "MAV_MISSION_INVALID_SEQUENCE",
                                               "MAV_MISSION_DENIED",
                                               "MAV_MISSION_OPERATION_CANCELLED"};
  if (type < std::size(names)) return names[type];
  return "unknown MAV_MISSION_RESULT";
}

uint32_t message_id(const Message& m) {
  return std::visit([](const auto& x) { return std::decay_t<decltype(x)>::kId; }, m);
}

std::string_view message_name(const Message& m) {
  return std::visit(
      [](const auto& x) { return std::string_view(std::decay_t<decltype(x)>::kName); }, m);
}

std::string StatusText::text_string() const {
  const auto end = std::find(text.begin(), text.end(), '\0');
  return std::string(text.begin(), end);
}

void StatusText::set_text(std::string_view s) {
  text.fill('\0');
  std::copy_n(s.begin(), std::min(s.size(), text.size()), text.begin());
}

std::string NamedValueFloat::name_string() const {
  const auto end = std::find(name.begin(), name.end(), '\0');
  return std::string(name.begin(), end);
}

void NamedValueFloat::set_name(std::string_view s) {
  name.fill('\0');
  std::copy_n(s.begin(), std::min(s.size(), name.size()), name.begin());
}

std::string param_id_string(const ParamId& id) {
  const auto end = std::find(id.begin(), id.end(), '\0');
  return std::string(id.begin(), end);
}

ParamId make_param_id(std::string_view name) {
  ParamId id{};
  std::copy_n(name.begin(), std::min(name.size(), id.size()), id.begin());
  return id;
}

CommandLong make_command(uint8_t target_system, uint8_t target_component, uint16_t command,
                         std::array<float, 7> params) {
  CommandLong c;
  c.target_system = target_system;
  c.target_component = target_component;
  c.command = command;
  c.param1 = params[0];
  c.param2 = params[1];
  c.param3 = params[2];
  c.param4 = params[3];
  c.param5 = params[4];
  c.param6 = params[5];
  c.param7 = params[6];
  return c;
}

CommandLong make_set_message_interval(uint8_t target_system, uint8_t target_component,
                                      uint32_t message_id, float interval_us) {
  return make_command(target_system, target_component, cmd::set_message_interval,
                      {static_cast<float>(message_id), interval_us, 0, 0, 0, 0, 0});
}

}  // namespace staygo::mavlink
