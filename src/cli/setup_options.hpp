#pragma once
// Options that describe the mission being flown, shared by every command that flies one
// (simulate, run, reproduce, advise, fly), so they are spelled alike everywhere. The plan,
// profile, calibration and task-time options are the setup's declared settings
// (app/setup.hpp, mission/task_settings.hpp): read and refused as the setup TOML
// reads and refuses them.
#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/setup.hpp"
#include "core/expected.hpp"
#include "flight/flight_model.hpp"
#include "mission/plan.hpp"
#include "sim/mission_setup.hpp"
#include "sim/scenario.hpp"
#include "world/world.hpp"

namespace staygo::cli {

class CommandSettings;  // settings_options.hpp

// flight.params_file (--params): an ArduPilot parameter file over the flight parameters.
struct ParamFileOption {
  std::string params_file;
};

// world.name (--world).
struct WorldOption {
  std::string world = "stable";
};

// campaign.scenario (--scenario) and campaign.start (--start).
struct StartOptions {
  std::string scenario = "out";
  std::string start_clock;  // overrides the scenario's start
};

struct SetupOptions : ParamFileOption, WorldOption, StartOptions {
  // plan, tasks, profile, calibration_file: the paper setup's (config/paper.toml) unless given.
  app::SetupConfig config;
  std::vector<std::string> world_parameters;  // --world-param NAME=VALUE, over the file's
  SetupOptions();

  const mission::TaskTimes& tasks() const { return config.tasks; }
  // Binds the setup's sections (mission, flight, world, campaign) to this struct.
  void bind(CommandSettings& settings);
  // For the Python module, which sets these options by keyword: the options of the settings
  // simulate uses (advise: without world and campaign), from the registry, and --world-param.
  void add_to(CLI::App& app, bool with_world = true, bool with_scenario = true);

 private:
  std::shared_ptr<CommandSettings> python_settings_;
};

// --world-param NAME=VALUE (repeatable): a parameter the world file declares
// (src/world/README.md, "Parameters"), set over its default.
void add_world_parameter_option(CLI::App& app, std::vector<std::string>& assignments);
// The assignments as values; errors name the option.
Expected<world::WorldParameterValues> world_parameter_values(
    const std::vector<std::string>& assignments);

// --world NAME and its --world-param assignments: the world, or the error naming the option.
Expected<world::World> load_world_option(const std::string& name, const mission::Plan& plan,
                                         const std::vector<std::string>& assignments);

// The flight sections (flight.profile, flight.calibration, flight.params_file and the flight
// parameters) bound to `config` and `params` (commands that build only a flight model).
void bind_flight_model(CommandSettings& settings, app::SetupConfig& config,
                       ParamFileOption& params);

struct ResolvedSetup {
  mission::Plan plan;
  std::unique_ptr<flight::FlightModel> flight;
  std::unique_ptr<sim::MissionSetup> mission;
  std::optional<world::World> world;
  std::optional<sim::Scenario> scenario;
  double start_clock_s = 0;
};

// Reads the files and builds the setup; errors name the file and line or the option. `plan`,
// if given, replaces the options' plan (fly --mode auto: the mission read from the vehicle).
// `params`: the flight parameters to build the kinematic model from instead of the setup's
// and --params (fly: the vehicle's); a calibration table still wins.
Expected<ResolvedSetup> resolve(const SetupOptions& options, bool with_world = true,
                                bool with_scenario = true, const mission::Plan* plan = nullptr,
                                const flight::FlightParams* params = nullptr);

// `config`'s flight model: its calibration table, or the kinematic model of its profile and
// flight parameters with `params_file` over them.
Expected<std::unique_ptr<flight::FlightModel>> load_flight_model(const std::string& params_file,
                                                                 const app::SetupConfig& config);

}  // namespace staygo::cli
