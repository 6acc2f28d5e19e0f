#include "mission/task_settings.hpp"

namespace staygo::mission {

const settings::Schema<TaskTimes>& task_time_settings() {
  namespace st = staygo::settings;
  // A day bounds every task: a longer one is a typo (or a unit mistake), not a mission.
  static const st::Schema<TaskTimes> schema{
      "mission",
      {
          st::number(st::Info{.name = "sense_time_s",
                              .option = "--sense-time",
                              .unit = "s",
                              .description = "senseT: sensing time per POI",
                              .min = 0,
                              .max = 86400},
                     &TaskTimes::sense_s),
          st::number(st::Info{.name = "proc_time_s",
                              .option = "--proc-time",
                              .unit = "s",
                              .description = "procT: processing time per POI",
                              .min = 0,
                              .max = 86400},
                     &TaskTimes::proc_s),
          st::number(st::Info{.name = "action_time_s",
                              .option = "--action-time",
                              .unit = "s",
                              .description = "actionT: action time after an event",
                              .min = 0,
                              .max = 86400},
                     &TaskTimes::action_s),
      }};
  return schema;
}

}  // namespace staygo::mission
