#include "cli/setup_options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fstream>

#include "cli/checks.hpp"
#include "core/text.hpp"
#include "experiments/config.hpp"
#include "mission/plan_io.hpp"
#include "world/world.hpp"

namespace staygo::cli {

// A time per POI (senseT, procT, actionT) or opT: finite, and at most a day (a longer one is a
// typo, and 1e308 s overflows the mission clock).
constexpr double kMaxTaskTime_s = 86400.0;

SetupOptions::SetupOptions()
    : proc_s(experiments::paper_setup().tasks.proc_s),
      sense_s(experiments::paper_setup().tasks.sense_s),
      action_s(experiments::paper_setup().tasks.action_s) {}

void SetupOptions::add_to(CLI::App& app, bool with_world, bool with_scenario) {
  app.add_option("--plan", plan, "Mission plan: 'paper', or a CSV / QGC .plan / QGC WPL file")
      ->capture_default_str();
  if (with_world) {
    app.add_option("--world", world,
                   fmt::format("World: a built-in one ({}) or a TOML world file",
                               fmt::join(world::builtin_world_names(), ", ")))
        ->capture_default_str();
  }
  app.add_option("--params", params_file, "ArduPilot parameter file (NAME,VALUE or NAME VALUE)");
  app.add_option("--profile", profile, "Flight profile: guided (GUIDED targets) or auto (S-curves)")
      ->capture_default_str();
  app.add_option("--calibration", calibration_file,
                 "Calibration table CSV (kind,leg_m,proc_s,time_s) instead of the flight model");
  if (with_scenario) {
    app.add_option("--scenario", scenario, "Scenario: out, out-in or in-out")
        ->capture_default_str();
    app.add_option("--start", start_clock, "Start clock HH:MM[:SS], overriding the scenario's");
  }
  app.add_option("--proc-time", proc_s, "procT: processing time per POI, seconds")
      ->capture_default_str()
      ->check(finite_number(0.0, kMaxTaskTime_s));
  app.add_option("--sense-time", sense_s, "senseT: sensing time per POI, seconds")
      ->capture_default_str()
      ->check(finite_number(0.0, kMaxTaskTime_s));
  app.add_option("--action-time", action_s, "actionT: action time after an event, seconds")
      ->capture_default_str()
      ->check(finite_number(0.0, kMaxTaskTime_s));
}

Expected<std::unique_ptr<flight::FlightModel>> load_flight_model(
    const std::string& params_file, const std::string& profile_name,
    const std::string& calibration_file) {
  auto setup = experiments::paper_setup();
  setup.profile = profile_name;
  return experiments::make_flight_model(setup, params_file, calibration_file);
}

Expected<ResolvedSetup> resolve(const SetupOptions& options, bool with_world, bool with_scenario) {
  ResolvedSetup setup;
  auto plan = mission::load_plan(options.plan);
  if (!plan) return plan.error();
  setup.plan = std::move(*plan);
  auto model = load_flight_model(options.params_file, options.profile, options.calibration_file);
  if (!model) return model.error();
  setup.flight = std::move(*model);
  const mission::TaskTimes tasks{options.sense_s, options.proc_s, options.action_s};
  try {
    setup.mission = std::make_unique<sim::MissionSetup>(setup.plan, *setup.flight, tasks);
  } catch (const std::out_of_range& e) {  // a calibration table asked outside its range
    return Error{e.what()};
  }
  if (with_world) {
    auto world = world::load_world(options.world, setup.plan);
    if (!world) return world.error();
    setup.world = std::move(*world);
  }
  if (with_scenario) {
    auto scenario = sim::find_scenario(experiments::paper_setup().scenarios, options.scenario);
    if (!scenario) return Error{"--scenario: " + scenario.error().message};
    setup.scenario = *scenario;
    if (!options.start_clock.empty()) {
      auto clock = parse_clock(options.start_clock);
      if (!clock) return Error{"--start: " + clock.error().message};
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
