#include "cli/settings_registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/setup.hpp"
#include "cli/link_settings.hpp"
#include "cli/settings_options.hpp"
#include "cli/setup_options.hpp"
#include "core/limits.hpp"
#include "core/text.hpp"
#include "flight/ardupilot_params.hpp"
#include "policies/policy_settings.hpp"
#include "world/world.hpp"

namespace staygo::cli {

namespace st = staygo::settings;

namespace {

// The commands that build a flight model from the setup's [flight] (and fly one, from its
// [mission]).
const std::vector<std::string> kFlightCommands{"timings",  "simulate", "run",
                                               "validate", "advise",   "fly"};
const std::vector<std::string> kMissionCommands{"simulate", "run", "advise", "fly"};
const std::vector<std::string> kPolicyCommands{"simulate", "run", "fly"};

st::Registry make_registry() {
  st::Registry r;
  r.add("mission", *app::setup_section("mission"), kMissionCommands);
  r.use("mission.plan", "traces");
  r.add("flight", *app::setup_section("flight"), kFlightCommands);
  r.add("flight", params_file_settings(), kFlightCommands);
  // The flight parameters, each under its ArduPilot name with ArduCopter's own default (the
  // firmware's: WPNAV_SPEED 1000 cm/s); the paper setup sets its own (paper_value()).
  for (const auto& field : app::setup_section("flight.params")->fields()) {
    st::Entry entry{"flight", field.info, kFlightCommands};
    if (const auto* param = flight::find_vehicle_param(field.info.name))
      entry.info.default_text = st::to_text(st::Value(param->arducopter_default));
    r.add(std::move(entry));
  }
  r.add("world", world_option_settings(), {"traces", "simulate", "run", "fly"});
  r.add("campaign", start_option_settings(), {"simulate", "run", "fly"});
  r.use("campaign.start", "advise");
  r.add("campaign", simulate_settings(), {"simulate"});
  r.add("campaign", run_settings(), {"run"});
  r.add("policy", policies::policy_settings(), kPolicyCommands);
  // advise and estimate: the settings a store keeps, and the regressor's.
  for (const auto& name : policies::learner_settings().names()) r.use("policy." + name, "advise");
  for (const auto& name : policies::adaptive_settings().names()) r.use("policy." + name, "advise");
  for (const char* name : {"regressor", "memory"}) r.use(std::string("policy.") + name, "estimate");
  r.add("fly", link_settings(), {"fly", "calibrate"});
  r.unuse("fly.process_timeout_s", "calibrate");
  r.unuse("fly.pois", "calibrate");
  r.use("flight.params_file", "calibrate");
  return r;
}

}  // namespace

const st::Registry& settings_registry() {
  static const st::Registry registry = make_registry();
  return registry;
}

const st::Schema<WorldOption>& world_option_settings() {
  static const st::Schema<WorldOption> world{
      "world",
      {st::text(st::Info{.name = "name",
                         .option = "--world",
                         .description = fmt::format("World flown: a built-in one ({}) or a TOML "
                                                    "world file",
                                                    fmt::join(world::builtin_world_names(), ", "))},
                &WorldOption::world)}};
  return world;
}

const st::Schema<StartOptions>& start_option_settings() {
  static const st::Schema<StartOptions> campaign{
      "campaign",
      {st::text(st::Info{.name = "scenario",
                         .option = "--scenario",
                         .description = "Scenario: one of the setup's (out, out-in or in-out)"},
                &StartOptions::scenario),
       st::text(st::Info{.name = "start",
                         .option = "--start",
                         .description = "Mission start clock HH:MM[:SS], overriding the "
                                        "scenario's ('': the scenario's)"},
                &StartOptions::start_clock)}};
  return campaign;
}

const st::Schema<ParamFileOption>& params_file_settings() {
  static const st::Schema<ParamFileOption> schema{
      "flight",
      {st::text(st::Info{.name = "params_file",
                         .option = "--params",
                         .description = "ArduPilot parameter file (NAME,VALUE or NAME VALUE) over "
                                        "the flight parameters ('': none)"},
                &ParamFileOption::params_file)}};
  return schema;
}

const st::Schema<SimulateMission>& simulate_settings() {
  static const st::Schema<SimulateMission> schema{
      "campaign",
      {st::count(st::Info{.name = "trace",
                          .option = "--trace",
                          .description = "Trace index K: the trace generated from seed K",
                          .min = 0,
                          .max = kIntMax},
                 &SimulateMission::trace),
       st::text(st::Info{.name = "trace_file",
                         .option = "--trace-file",
                         .description = "Replay this trace CSV instead (day,poi,hour,event; '': "
                                        "none)"},
                &SimulateMission::trace_file),
       st::count(st::Info{.name = "day",
                          .option = "--day",
                          .description = "Day of the campaign to fly (a learner flies days "
                                         "0..D-1 first)",
                          .min = 0,
                          .max = limits::kMaxDays - 1},
                 &SimulateMission::day)}};
  return schema;
}

const st::Schema<RunRanges>& run_settings() {
  static const st::Schema<RunRanges> schema{
      "campaign",
      {st::text(st::Info{.name = "traces",
                         .option = "--traces",
                         .description = "Trace indices A-B (trace k from seed k)"},
                &RunRanges::traces),
       st::text(st::Info{.name = "days",
                         .option = "--days",
                         .description = "Days A-B to print ('': all days of the world)"},
                &RunRanges::days)}};
  return schema;
}

std::optional<std::string> paper_value(const st::Entry& entry) {
  const auto& paper = app::paper_setup();
  const auto* schema = app::setup_section(entry.section);
  if (entry.section == "flight" && schema && !schema->find(entry.info.name))
    schema = app::setup_section("flight.params");
  if (!schema || !schema->find(entry.info.name)) return std::nullopt;
  auto text = schema->text(paper, entry.info.name);
  if (!text || *text == entry.info.default_text) return std::nullopt;
  return text;
}

}  // namespace staygo::cli
