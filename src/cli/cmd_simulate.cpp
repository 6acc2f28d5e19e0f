// staygo simulate: one mission, with its timeline.
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/checks.hpp"
#include "cli/command.hpp"
#include "cli/mission_output.hpp"
#include "cli/policy_options.hpp"
#include "cli/setup_options.hpp"
#include "core/input_file.hpp"
#include "core/limits.hpp"
#include "core/text.hpp"
#include "sim/campaign.hpp"
#include "sim/mission_log.hpp"
#include "world/trace.hpp"

namespace staygo::cli {
namespace {

struct SimulateOptions {
  SetupOptions setup;
  PolicyOptions policy;
  int trace = 0;
  std::string trace_file;
  int day = 0;
  std::string timeline_file;
  std::string log_file;
  bool json = false;
};

Expected<world::Trace> load_or_generate_trace(const std::string& file, const world::World& world,
                                              int seed) {
  if (file.empty()) return world::generate_trace(world, static_cast<std::uint64_t>(seed));
  auto text = read_input_file(file, "trace");
  if (!text) return text.error();
  std::istringstream in(*text);
  return world::parse_trace_csv(in, file);
}

int run_simulate(const SimulateOptions& o) {
  auto setup = resolve(o.setup);
  if (!setup) return input_error(setup.error().message);
  const auto& w = *setup->world;
  auto trace = load_or_generate_trace(o.trace_file, w, o.trace);
  if (!trace) return input_error(trace.error().message);
  if (trace->poi_count() != static_cast<int>(setup->plan.poi_count())) {
    return input_error(fmt::format("the trace has {} POIs, the plan {}", trace->poi_count(),
                                   setup->plan.poi_count()));
  }
  if (o.day < 0 || o.day >= trace->day_count() || o.day >= w.day_count()) {
    return input_error(fmt::format("--day {} is outside the world's days 0..{}", o.day,
                                   std::min(trace->day_count(), w.day_count()) - 1));
  }
  auto policy = make_policy(o.policy, w);
  if (!policy) return input_error(policy.error().message);

  // A learner needs the days before: fly them silently, then the asked day with its timeline.
  sim::CampaignRequest warmup;
  warmup.start_clock_s = setup->start_clock_s;
  warmup.trace_index = o.trace;
  warmup.last_day = o.day - 1;
  if (o.day > 0) sim::run_campaign(*setup->mission, w, *trace, **policy, warmup);
  sim::MissionResult result;
  const sim::TraceDay events(*trace, o.day);
  sim::fly_mission(*setup->mission, **policy, events,
                   {setup->start_clock_s, o.day, static_cast<std::uint64_t>(o.trace), true},
                   result);
  (*policy)->end_mission(
      {o.day, result.start_clock_s, result.mission_time_s, result.daily_penalty_s, result.visits});

  if (!o.timeline_file.empty()) {
    std::ofstream out(o.timeline_file);
    if (!out) return input_error(fmt::format("{}: cannot write the timeline", o.timeline_file));
    write_timeline_csv(out, result);
  }
  if (!o.log_file.empty()) {
    std::ofstream out(o.log_file);
    if (!out) return input_error(fmt::format("{}: cannot write the mission log", o.log_file));
    sim::write_mission_log(out, {setup->plan.name, setup->plan.fingerprint(), o.day,
                                 result.start_clock_s, result.end_clock_s, result.visits});
  }
  if (o.json) {
    auto j = mission_json(result);
    j["policy"] = (*policy)->name();
    j["plan"] = setup->plan.name;
    j["world"] = w.name();
    j["scenario"] = o.setup.scenario;
    j["trace"] = o.trace;
    j["day"] = o.day;
    j["proc_time_s"] = o.setup.tasks().proc_s;
    std::cout << j.dump(2) << "\n";
  } else {
    print_mission_text(result,
                       fmt::format("{} policy, plan {}, {} world, scenario {}, trace {}, day {}",
                                   (*policy)->name(), setup->plan.name, w.name(), o.setup.scenario,
                                   o.trace, o.day));
  }
  return 0;
}

const Registration registration{
    "simulate", "Simulate one mission and print its time, decisions and timeline",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<SimulateOptions>();
      o->policy.add_to(app);
      o->setup.add_to(app);
      app.add_option("--trace", o->trace, "Trace index K: the trace generated from seed K")
          ->capture_default_str()
          ->check(whole_number(0, kIntMax));
      app.add_option("--trace-file", o->trace_file,
                     "Replay this trace CSV instead (day,poi,hour,event)");
      app.add_option("--day", o->day,
                     "Day of the campaign to fly (a learner flies days 0..D-1 first)")
          ->capture_default_str()
          ->check(whole_number(0, limits::kMaxDays - 1));
      app.add_option("--timeline", o->timeline_file, "Write the event timeline to this CSV");
      app.add_option("--log", o->log_file,
                     "Write the mission log (for 'staygo record') to this CSV");
      app.add_flag("--json", o->json, "Print JSON instead of text");
      return [o] { return run_simulate(*o); };
    },
    30};

}  // namespace
}  // namespace staygo::cli
