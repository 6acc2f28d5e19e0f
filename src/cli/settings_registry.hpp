#pragma once
// The settings registry (core/registry.hpp) of every command: each setting once, under its
// qualified name, with the commands that use it. `staygo settings` lists it; a command binds
// the sections it uses to its own structs (CommandSettings, settings_options.hpp), which adds
// their named options and --set. Sections:
//
//   mission     the plan and the task times (setup TOML [mission])
//   flight      the flight model: profile, calibration, the parameter file, and every flight
//               parameter under its ArduPilot name (setup TOML [flight] and [flight.params])
//   world       the world flown (simulate, run, fly, traces)
//   campaign    which missions: scenario, start clock, trace(s), day(s)
//   policy      --policy and every policy's settings (policies/descriptor.hpp)
//   fly         the MAVLink link and executor of fly and calibrate
//   env         the Python environment's observation (staygo.Env)
#include <optional>
#include <string>
#include <vector>

#include "cli/missions.hpp"
#include "cli/setup_options.hpp"
#include "core/registry.hpp"
#include "core/settings.hpp"

namespace staygo::cli {

const settings::Registry& settings_registry();

// The settings of a command's SetupOptions besides its setup's: world.name (--world),
// campaign.scenario (--scenario), campaign.start (--start).
const settings::Schema<WorldOption>& world_option_settings();
const settings::Schema<StartOptions>& start_option_settings();
// flight.params_file (--params).
const settings::Schema<ParamFileOption>& params_file_settings();
// simulate's campaign.trace, campaign.trace_file, campaign.day.
const settings::Schema<SimulateMission>& simulate_settings();
// run's campaign.traces (A-B), campaign.days (A-B).
const settings::Schema<RunRanges>& run_settings();

// The value of `entry` in the built-in paper setup, where it is a setup's setting and the
// paper's value differs from the declared default (flight.WPNAV_SPEED: 400, ArduCopter's 1000).
std::optional<std::string> paper_value(const settings::Entry& entry);

}  // namespace staygo::cli
