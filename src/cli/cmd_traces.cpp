// staygo traces: draw the detection events of a world (paper-setup §4) for one seed and save them.
#include <fmt/core.h>
#include <fmt/ranges.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "cli/checks.hpp"
#include "cli/command.hpp"
#include "cli/settings_options.hpp"
#include "cli/settings_registry.hpp"
#include "cli/setup_options.hpp"
#include "mission/plan_io.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace {

struct Options {
  staygo::cli::SetupOptions setup;  // mission.plan, world.name and --world-param
  std::shared_ptr<staygo::cli::CommandSettings> settings;
  std::uint64_t seed = 0;
  std::string out;
  bool quiet = false;
};

int run(const Options& o) {
  const auto plan = staygo::mission::load_plan(o.setup.config.plan);
  if (!plan) return staygo::cli::input_error(plan.error().message);
  const auto world = staygo::cli::load_world_option(o.setup.world, *plan, o.setup.world_parameters);
  if (!world) return staygo::cli::input_error(world.error().message);
  const auto trace = staygo::world::generate_trace(*world, o.seed);

  std::ostringstream csv;
  staygo::world::write_trace_csv(csv, trace);
  if (int status = staygo::cli::write_output(o.out, csv.str())) return status;
  if (!o.quiet) {
    long long events = 0;
    for (int d = 0; d < trace.day_count(); ++d)
      for (int p = 1; p <= trace.poi_count(); ++p)
        for (int h = 0; h < 24; ++h) events += trace.event(d, p, h) ? 1 : 0;
    fmt::print(stderr, "traces: world {}, seed {}: {} days x {} POIs x 24 hours, {} events -> {}\n",
               world->name(), o.seed, trace.day_count(), trace.poi_count(), events,
               o.out == "-" ? "stdout" : o.out);
  }
  return 0;
}

staygo::cli::Runner setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  o->settings =
      std::make_shared<staygo::cli::CommandSettings>("traces", staygo::cli::settings_registry());
  o->setup.bind(*o->settings);
  o->settings->add_to(app);
  o->settings->option("world.name")->required();
  staygo::cli::add_world_parameter_option(app, o->setup.world_parameters);
  app.add_option("--seed", o->seed, "Trace seed k (SplitMix64 seeded with k, paper-setup §4)")
      ->required()
      ->check(staygo::cli::unsigned_64());  // CLI11 alone would wrap -1 and clamp 2^64
  app.add_option("--out", o->out, "Output CSV day,poi,hour,event ('-' for stdout)")->required();
  app.add_flag("--quiet", o->quiet, "Do not print the summary line to stderr");
  return [o] { return run(*o); };
}

const staygo::cli::Registration registration{
    "traces", "Generate a detection-event trace of a world for one seed", setup, 30};

}  // namespace
