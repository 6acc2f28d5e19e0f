#pragma once
// What `staygo simulate` and `staygo run` fly, as values: the options they take (declared once
// here, for the command line and for the Python module, which sets the same options by name),
// their checks and the missions they fly. The commands only format and write the results.
#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cli/policy_options.hpp"
#include "cli/setup_options.hpp"
#include "core/expected.hpp"
#include "policies/policy.hpp"
#include "sim/campaign.hpp"
#include "sim/simulator.hpp"
#include "world/trace.hpp"

namespace staygo::cli {

// A policy flown instead of --policy's (the Python module's policies written in Python); made
// once per trace, as --policy's is.
using PolicyFactory = std::function<Expected<std::unique_ptr<policies::Policy>>(int trace)>;

// run's campaign.traces (--traces) and campaign.days (--days): ranges A-B.
struct RunRanges {
  std::string traces = "0-19";
  std::string days;
};

struct RunOptions : RunRanges {
  SetupOptions setup;
  PolicyOptions policy;
  std::string db_file;
  // run's settings (the registry's: the policy, the setup, --traces, --days, --set) and --db.
  void add_to(CLI::App& app);
  std::shared_ptr<CommandSettings> settings;
};

struct CampaignRows {
  std::string policy;  // the policy's name, as the CSV's column
  std::string world;
  std::string scenario;
  double proc_time_s = 0;
  std::vector<sim::DayRow> rows;  // per trace, then day; only the asked days
};

// Checks every input, calls `ready` (the command opens its CSV there, so an unwritable CSV
// stops before a store is written), then flies the campaigns of --traces.
Expected<CampaignRows> run_campaigns(const RunOptions& options,
                                     const std::function<Status()>& ready = {},
                                     const PolicyFactory& custom = {});

// simulate's campaign.trace (--trace), campaign.trace_file (--trace-file), campaign.day (--day).
struct SimulateMission {
  int trace = 0;
  std::string trace_file;
  int day = 0;
};

struct SimulateOptions : SimulateMission {
  SetupOptions setup;
  PolicyOptions policy;
  // simulate's settings (the registry's: the policy, the setup, --trace, --trace-file, --day,
  // --set).
  void add_to(CLI::App& app);
  std::shared_ptr<CommandSettings> settings;
};

struct SimulatedMission {
  std::string policy;
  mission::Plan plan;
  std::string world;
  sim::MissionResult result;  // with its timeline
};

// --trace-file's trace when a file is named, else the trace of seed `seed` drawn from `world`.
Expected<world::Trace> load_or_generate_trace(const std::string& file, const world::World& world,
                                              int seed);

// A learner flies the days before --day silently, then the asked day with its timeline.
Expected<SimulatedMission> simulate_mission(const SimulateOptions& options,
                                            const PolicyFactory& custom = {});
// The same on a setup resolved from options.setup and its trace (options.trace or
// options.trace_file): the Python module keeps both, since resolving the setup and drawing a
// trace cost far more than a mission. Only reads `setup` and `trace`.
Expected<SimulatedMission> simulate_resolved(const ResolvedSetup& setup, const world::Trace& trace,
                                             const SimulateOptions& options,
                                             const PolicyFactory& custom = {});

}  // namespace staygo::cli
