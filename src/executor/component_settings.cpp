#include "executor/component_settings.hpp"

namespace staygo::executor {

namespace st = staygo::settings;

const st::Schema<ComponentSettings>& component_settings() {
  static const st::Schema<ComponentSettings> schema{
      "mavlink",
      {
          st::count(st::Info{.name = "component_id",
                             .option = "--component-id",
                             .description = "staygo's MAVLink component id on the vehicle (its "
                                            "HEARTBEAT, STATUSTEXT and commands; 191 is "
                                            "MAV_COMP_ID_ONBOARD_COMPUTER)",
                             .min = 1,
                             .max = 255},
                    &ComponentSettings::component_id),
      }};
  return schema;
}

}  // namespace staygo::executor
