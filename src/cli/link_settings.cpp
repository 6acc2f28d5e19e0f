#include "cli/link_settings.hpp"

namespace staygo::cli {

executor::LinkOptions LinkSettings::link_options() const {
  executor::LinkOptions o;
  o.heartbeat_timeout_s = link_timeout_s;
  o.connect_timeout_s = connect_timeout_s;
  o.ack_timeout_s = ack_timeout_s;
  o.retry_delay_s = retry_delay_s;
  o.param_timeout_s = param_timeout_s;
  o.param_retries = param_retries;
  return o;
}

std::optional<std::uint8_t> LinkSettings::own_sysid() const {
  if (sysid == 0) return std::nullopt;
  return static_cast<std::uint8_t>(sysid);
}

const settings::Schema<LinkSettings>& link_settings() {
  namespace st = staygo::settings;
  // A wait: a finite time in (0, 1 day] (executor::validate(LinkOptions) refuses the rest).
  const auto wait = [](std::string name, std::string option, std::string description) {
    return st::Info{.name = std::move(name),
                    .option = std::move(option),
                    .unit = "s",
                    .description = std::move(description),
                    .min = 0,
                    .max = executor::kMaxTimeoutS,
                    .min_open = true};
  };
  static const st::Schema<LinkSettings> schema{
      "fly",
      {
          st::count(st::Info{.name = "sysid",
                             .option = "--sysid",
                             .description = "Our MAVLink system id (0: the vehicle's, as a "
                                            "component on board)",
                             .min = 0,
                             .max = 255},
                    &LinkSettings::sysid),
          st::count(st::Info{.name = "component_id",
                             .option = "--component-id",
                             .description = "staygo's MAVLink component id on the vehicle (its "
                                            "HEARTBEAT, STATUSTEXT and commands; 191 is "
                                            "MAV_COMP_ID_ONBOARD_COMPUTER)",
                             .min = 1,
                             .max = 255},
                    &LinkSettings::component_id),
          st::number(st::Info{.name = "telemetry_rate_hz",
                              .option = "--telemetry-rate",
                              .unit = "Hz",
                              .description = "Position telemetry rate to request",
                              .min = 0,
                              .max = 1000,
                              .min_open = true},
                     &LinkSettings::telemetry_rate_hz),
          st::number(wait("link_timeout_s", "--link-timeout",
                          "Seconds without a vehicle HEARTBEAT before the link counts as lost"),
                     &LinkSettings::link_timeout_s),
          st::number(wait("connect_timeout_s", "--connect-timeout",
                          "Seconds to wait for the vehicle's first HEARTBEAT before giving up"),
                     &LinkSettings::connect_timeout_s),
          st::number(wait("ack_timeout_s", "", "Seconds to wait for a COMMAND_ACK"),
                     &LinkSettings::ack_timeout_s),
          st::number(wait("retry_delay_s", "", "Seconds before the one retry of a refused command"),
                     &LinkSettings::retry_delay_s),
          st::number(wait("param_timeout_s", "",
                          "Seconds each PARAM_REQUEST_READ waits for its PARAM_VALUE"),
                     &LinkSettings::param_timeout_s),
          st::count(st::Info{.name = "param_retries",
                             .description = "Times a parameter read is resent before it fails",
                             .min = 0,
                             .max = 100},
                    &LinkSettings::param_retries),
          st::number(wait("process_timeout_s", "--process-timeout",
                          "Vehicle seconds one --process command may take; then it is killed "
                          "(with its process group) and the mission aborted"),
                     &LinkSettings::process_timeout_s),
          st::counts(st::Info{.name = "pois",
                              .option = "--pois",
                              .description = "The vehicle's mission items that are POIs, for "
                                             "--mode auto without --plan (item numbers; "
                                             "default: every NAV_WAYPOINT with a hold)",
                              .min = 1,
                              .max = 65535},
                     &LinkSettings::pois),
          st::choice(st::Info{.name = "params_from",
                              .option = "--params-from",
                              .description =
                                  "Flight parameters (WPNAV_SPEED, ...): read from the vehicle at "
                                  "the start; 'check': a --params file that disagrees with the "
                                  "vehicle is refused (exit 2); 'vehicle': the vehicle's values "
                                  "win; 'file': the file's win where it sets them, and stand in "
                                  "for any the vehicle does not answer"},
                     &LinkSettings::params_from,
                     {{"check", std::string("check")},
                      {"vehicle", std::string("vehicle")},
                      {"file", std::string("file")}}),
      }};
  return schema;
}

}  // namespace staygo::cli
