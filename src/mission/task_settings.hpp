#pragma once
// The mission's task times as declared settings (core/settings.hpp): [mission] sense_time_s,
// proc_time_s, action_time_s in the setup TOML, --sense-time, --proc-time, --action-time on
// the command line. Finite and within a day, so no time can be NaN or infinite downstream.
#include "core/settings.hpp"
#include "mission/plan.hpp"

namespace staygo::mission {

const settings::Schema<TaskTimes>& task_time_settings();

}  // namespace staygo::mission
