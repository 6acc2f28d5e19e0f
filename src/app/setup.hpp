#pragma once
// The experiment setup as data: config/paper.toml is compiled in as the built-in "paper setup";
// a user's file of the same shape replaces it. Nothing here flies anything.
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/expected.hpp"
#include "core/settings.hpp"
#include "flight/flight_model.hpp"
#include "flight/params.hpp"
#include "mission/plan.hpp"
#include "policies/policy_settings.hpp"
#include "sim/scenario.hpp"

namespace staygo::app {

// The setup: one struct, every member a declared setting (setup_settings()) but the
// scenarios (an array of tables) and where it was read from.
struct SetupConfig {
  // [mission]
  std::string plan = "paper";
  mission::TaskTimes tasks;
  // [flight]
  flight::Profile profile = flight::Profile::guided;
  std::string calibration_file;
  flight::FlightParams params;  // [flight.params], under ArduPilot's names (paper-setup §2)
  // [worlds]
  std::string stable_world = "stable";
  std::string changing_world = "changing";
  // [[scenario]]
  std::vector<sim::Scenario> scenarios;
  // [learning]: the chosen learned configuration
  policies::LearnerSettings learning;
  // [experiments]
  int traces = 20;
  std::vector<std::optional<int>> memories;  // E1/E2's H values (nullopt: inf)
  std::vector<double> proc_times_s;          // E5's procT values
  double convergence_ri_percent = 1.0;
  std::string source;  // where it was read from
  // Where each setting read from a file was written: "my.toml:3" and the value's text there,
  // by "section.name" (a file it names that cannot be read is reported at that line).
  struct Origin {
    std::string where;
    std::string text;
  };
  std::map<std::string, Origin, std::less<>> origins;
};

// `error` (loading a file a setting names, e.g. mission.plan) behind where the setting was
// written, "my.toml:3: mission.plan: ", while the setting still holds the value read there (an
// override from the command line is not the file's).
Error at_setting(const SetupConfig& setup, std::string_view qualified_name, const Error& error);

// The setup's sections, each a schema over SetupConfig: mission, flight, flight.params,
// worlds, learning, experiments. For listings, sweeps and bindings: every setting's Info, and
// set_setting() by "section.name".
const std::vector<settings::Schema<SetupConfig>>& setup_settings();
// One section's schema ("mission", "flight", ...); nullptr for an unknown section.
const settings::Schema<SetupConfig>* setup_section(std::string_view name);
// Sets "learning.memory" (or any "section.name") from text, as the TOML reader would; errors
// name the setting: "learning.memory: 0 is outside 1..1000000 or inf entries".
Status set_setting(SetupConfig& setup, std::string_view qualified_name, std::string_view text);

// The setup's flight model: its calibration table if it names one (or `calibration_file`),
// else the kinematic model with the setup's [flight.params], then `params_file` over them.
Expected<std::unique_ptr<flight::FlightModel>> make_flight_model(
    const SetupConfig& setup, const std::string& params_file = {},
    const std::string& calibration_file = {});

// The text of config/paper.toml.
const std::string& paper_setup_toml();
Expected<SetupConfig> parse_setup_toml(std::istream& in, const std::string& source);
// The built-in paper setup (parsed from paper_setup_toml()).
const SetupConfig& paper_setup();

}  // namespace staygo::app
