#include "cli/setup_options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fstream>

#include "app/setup.hpp"
#include "cli/settings_options.hpp"
#include "cli/settings_registry.hpp"
#include "core/text.hpp"
#include "mission/plan_io.hpp"
#include "world/world.hpp"

namespace staygo::cli {

SetupOptions::SetupOptions() : config(app::paper_setup()) {}

void bind_flight_model(CommandSettings& settings, app::SetupConfig& config,
                       ParamFileOption& params) {
  settings.bind("flight", *app::setup_section("flight"), config);
  settings.bind("flight", *app::setup_section("flight.params"), config);
  settings.bind("flight", params_file_settings(), params);
}

void SetupOptions::bind(CommandSettings& settings) {
  settings.bind("mission", *app::setup_section("mission"), config);
  bind_flight_model(settings, config, *this);
  settings.bind("world", world_option_settings(), static_cast<WorldOption&>(*this));
  settings.bind("campaign", start_option_settings(), static_cast<StartOptions&>(*this));
}

void SetupOptions::add_to(CLI::App& app, bool with_world, bool with_scenario) {
  python_settings_ = std::make_shared<CommandSettings>("simulate", settings_registry());
  bind(*python_settings_);
  std::vector<std::string> without;
  if (!with_world) without.emplace_back("world.name");
  if (!with_scenario) without.insert(without.end(), {"campaign.scenario", "campaign.start"});
  python_settings_->add_to(app, without, /*only_bound=*/true);
  if (with_world) add_world_parameter_option(app, world_parameters);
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
  return app::make_flight_model(config, params_file, config.calibration_file);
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
