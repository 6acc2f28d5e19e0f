#include "cli/setup_options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fstream>

#include "app/setup.hpp"
#include "cli/settings_options.hpp"
#include "core/text.hpp"
#include "mission/plan_io.hpp"
#include "world/world.hpp"

namespace staygo::cli {

SetupOptions::SetupOptions() : config(app::paper_setup()) {}

void add_flight_model_options(CLI::App& app, app::SetupConfig& config) {
  const auto& flight = *app::setup_section("flight");
  add_setting(app, flight, config, "profile");
  add_setting(app, flight, config, "calibration");
}

void SetupOptions::add_to(CLI::App& app, bool with_world, bool with_scenario) {
  add_setting(app, *app::setup_section("mission"), config, "plan");
  if (with_world) {
    app.add_option("--world", world,
                   fmt::format("World: a built-in one ({}) or a TOML world file",
                               fmt::join(world::builtin_world_names(), ", ")))
        ->capture_default_str();
    add_world_parameter_option(app, world_parameters);
  }
  app.add_option("--params", params_file, "ArduPilot parameter file (NAME,VALUE or NAME VALUE)");
  add_flight_model_options(app, config);
  if (with_scenario) {
    app.add_option("--scenario", scenario, "Scenario: out, out-in or in-out")
        ->capture_default_str();
    app.add_option("--start", start_clock, "Start clock HH:MM[:SS], overriding the scenario's");
  }
  const auto& mission = *app::setup_section("mission");
  for (const char* name : {"proc_time_s", "sense_time_s", "action_time_s"})
    add_setting(app, mission, config, name);
}

void add_world_parameter_option(CLI::App& app, std::vector<std::string>& assignments) {
  app.add_option("--world-param", assignments,
                 "World parameter NAME=VALUE, a probability the world file declares (built-in "
                 "worlds: high, low); repeatable")
      ->type_name("NAME=P")
      ->take_all();
}

Expected<world::WorldParameterValues> world_parameter_values(
    const std::vector<std::string>& assignments) {
  world::WorldParameterValues values;
  for (const auto& text : assignments) {
    auto assignment = world::parse_parameter_assignment(text);
    if (!assignment)
      return Error{ErrorCode::invalid_input, "--world-param: " + assignment.error().message};
    if (!values.emplace(assignment->first, assignment->second).second)
      return Error{ErrorCode::invalid_input,
                   fmt::format("--world-param: {} is given twice", assignment->first)};
  }
  return values;
}

Expected<world::World> load_world_option(const std::string& name, const mission::Plan& plan,
                                         const std::vector<std::string>& assignments) {
  auto values = world_parameter_values(assignments);
  if (!values) return values.error();
  auto world = world::load_world(name, plan, *values);
  // The world alone loads: the parameters are what it refused.
  if (!world && !values->empty() && world::load_world(name, plan))
    return Error{world.error().code, "--world-param: " + world.error().message};
  return world;
}

Expected<std::unique_ptr<flight::FlightModel>> load_flight_model(const std::string& params_file,
                                                                 const app::SetupConfig& config) {
  auto setup = app::paper_setup();
  setup.profile = config.profile;
  return app::make_flight_model(setup, params_file, config.calibration_file);
}

Expected<ResolvedSetup> resolve(const SetupOptions& options, bool with_world, bool with_scenario,
                                const mission::Plan* given_plan,
                                const flight::FlightParams* params) {
  ResolvedSetup setup;
  if (given_plan) {
    setup.plan = *given_plan;
  } else {
    auto plan = mission::load_plan(options.config.plan);
    if (!plan) return plan.error();
    setup.plan = std::move(*plan);
  }
  auto model = params && options.config.calibration_file.empty()
                   ? Expected<std::unique_ptr<flight::FlightModel>>(
                         flight::make_kinematic_model(*params, options.config.profile))
                   : load_flight_model(options.params_file, options.config);
  if (!model) return model.error();
  setup.flight = std::move(*model);
  const mission::TaskTimes& tasks = options.config.tasks;
  auto mission = sim::MissionSetup::make(setup.plan, *setup.flight, tasks);
  if (!mission) return mission.error();
  setup.mission = std::move(*mission);
  if (with_world) {
    auto world = load_world_option(options.world, setup.plan, options.world_parameters);
    if (!world) return world.error();
    setup.world = std::move(*world);
  }
  if (with_scenario) {
    auto scenario = sim::find_scenario(app::paper_setup().scenarios, options.scenario);
    if (!scenario)
      return Error{ErrorCode::invalid_input, "--scenario: " + scenario.error().message};
    setup.scenario = *scenario;
    if (!options.start_clock.empty()) {
      auto clock = parse_clock(options.start_clock);
      if (!clock) return Error{ErrorCode::invalid_input, "--start: " + clock.error().message};
      setup.start_clock_s = *clock;
    } else if (setup.world) {
      auto start = sim::scenario_start_clock_s(*scenario, *setup.mission, *setup.world);
      if (!start) return start.error();
      setup.start_clock_s = *start;
    } else {
      setup.start_clock_s = scenario->clock_s;
    }
  }
  return setup;
}

}  // namespace staygo::cli
