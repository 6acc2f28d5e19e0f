#include "cli/missions.hpp"

#include <fmt/format.h>

#include <optional>
#include <sstream>

#include "advisor/advisor.hpp"
#include "cli/checks.hpp"
#include "cli/settings_options.hpp"
#include "cli/settings_registry.hpp"
#include "core/input_file.hpp"
#include "core/limits.hpp"
#include "core/text.hpp"
#include "world/trace.hpp"

namespace staygo::cli {

void RunOptions::add_to(CLI::App& app) {
  settings = std::make_shared<CommandSettings>("run", settings_registry());
  policy.bind(*settings);
  setup.bind(*settings);
  settings->bind("campaign", run_settings(), static_cast<RunRanges&>(*this));
  settings->add_to(app);
  add_world_parameter_option(app, setup.world_parameters);
  app.add_option("--db", db_file,
                 "Experience store: the learned policy reads and writes it (continues its days)");
}

Expected<CampaignRows> run_campaigns(const RunOptions& o, const std::function<Status()>& ready,
                                     const PolicyFactory& custom) {
  auto setup = resolve(o.setup);
  if (!setup) return setup.error();
  const auto& w = *setup->world;
  auto traces = parse_int_range(o.traces);
  if (!traces || traces->first < 0) {
    return Error{
        ErrorCode::invalid_input,
        "--traces: " + (traces ? std::string("trace indices start at 0") : traces.error().message)};
  }
  auto days =
      o.days.empty() ? Expected<IntRange>(IntRange{0, w.day_count() - 1}) : parse_int_range(o.days);
  if (!days) return Error{ErrorCode::invalid_input, "--days: " + days.error().message};
  if (days->first < 0 || days->last >= w.day_count()) {
    return Error{ErrorCode::invalid_input,
                 fmt::format("--days {}-{} is outside the world's days 0..{}", days->first,
                             days->last, w.day_count() - 1)};
  }
  const auto make = [&](int trace) { return custom ? custom(trace) : make_policy(o.policy, w); };
  // Check the policy before any work.
  if (!custom) {
    if (auto probe = make_policy(o.policy, w); !probe) return probe.error();
  }
  if (custom && !o.db_file.empty())
    return Error{ErrorCode::invalid_input, "--db: a store needs --policy learned or adaptive"};
  if (ready) {
    if (auto ok = ready(); !ok) return ok.error();
  }
  std::optional<advisor::Advisor> advisor;
  int first_day = 0;
  if (!o.db_file.empty()) {
    // The campaign continues the store's: its missions are the days already flown.
    if (traces->size() != 1)
      return Error{ErrorCode::invalid_input, "--db: one store holds one campaign: give one trace"};
    auto opened = open_store_advisor(o.db_file, o.policy);
    if (!opened) return opened.error();
    advisor.emplace(std::move(*opened));
    auto stored = advisor->missions();
    if (!stored) return stored.error();
    first_day = stored->empty() ? 0 : stored->back().day + 1;
    if (o.days.empty()) days->first = std::max(days->first, first_day);
    if (days->first != first_day) {
      return Error{ErrorCode::invalid_input,
                   fmt::format("--days: {} holds days 0..{}; the campaign continues at day {}",
                               o.db_file, first_day - 1, first_day)};
    }
  }
  CampaignRows out;
  out.world = w.name();
  out.scenario = o.setup.scenario;
  out.proc_time_s = o.setup.tasks().proc_s;
  for (int k = traces->first; k <= traces->last; ++k) {
    const auto trace = world::generate_trace(w, static_cast<std::uint64_t>(k));
    auto policy = make(k);
    if (!policy) return policy.error();
    policies::Policy& flown = advisor ? advisor->policy() : **policy;
    out.policy = flown.name();
    sim::CampaignRequest request;
    request.start_clock_s = setup->start_clock_s;
    request.trace_index = k;
    request.last_day = days->last;
    request.first_day = first_day;
    const auto rows = sim::run_campaign(*setup->mission, w, trace, flown, request);
    if (advisor && !advisor->policy_status()) return advisor->policy_status().error();
    for (const auto& row : rows) {
      if (row.day >= days->first) out.rows.push_back(row);
    }
  }
  if (out.policy.empty()) {  // no trace flown: name the policy all the same
    auto policy = make(traces->first);
    if (!policy) return policy.error();
    out.policy = advisor ? advisor->policy().name() : (*policy)->name();
  }
  return out;
}

void SimulateOptions::add_to(CLI::App& app) {
  settings = std::make_shared<CommandSettings>("simulate", settings_registry());
  policy.bind(*settings);
  setup.bind(*settings);
  settings->bind("campaign", simulate_settings(), static_cast<SimulateMission&>(*this));
  settings->add_to(app);
  add_world_parameter_option(app, setup.world_parameters);
}

Expected<world::Trace> load_or_generate_trace(const std::string& file, const world::World& world,
                                              int seed) {
  if (file.empty()) return world::generate_trace(world, static_cast<std::uint64_t>(seed));
  auto text = read_input_file(file, "trace");
  if (!text) return text.error();
  std::istringstream in(*text);
  return world::parse_trace_csv(in, file);
}

Expected<SimulatedMission> simulate_mission(const SimulateOptions& o, const PolicyFactory& custom) {
  auto setup = resolve(o.setup);
  if (!setup) return setup.error();
  auto trace = load_or_generate_trace(o.trace_file, *setup->world, o.trace);
  if (!trace) return trace.error();
  return simulate_resolved(*setup, *trace, o, custom);
}

Expected<SimulatedMission> simulate_resolved(const ResolvedSetup& setup, const world::Trace& trace,
                                             const SimulateOptions& o,
                                             const PolicyFactory& custom) {
  const auto& w = *setup.world;
  if (trace.poi_count() != static_cast<int>(setup.plan.poi_count())) {
    return Error{ErrorCode::invalid_input, fmt::format("the trace has {} POIs, the plan {}",
                                                       trace.poi_count(), setup.plan.poi_count())};
  }
  if (o.day < 0 || o.day >= trace.day_count() || o.day >= w.day_count()) {
    return Error{ErrorCode::invalid_input,
                 fmt::format("--day {} is outside the world's days 0..{}", o.day,
                             std::min(trace.day_count(), w.day_count()) - 1)};
  }
  auto policy = custom ? custom(o.trace) : make_policy(o.policy, w);
  if (!policy) return policy.error();

  // A learner needs the days before: fly them silently, then the asked day with its timeline.
  sim::CampaignRequest warmup;
  warmup.start_clock_s = setup.start_clock_s;
  warmup.trace_index = o.trace;
  warmup.last_day = o.day - 1;
  if (o.day > 0) sim::run_campaign(*setup.mission, w, trace, **policy, warmup);
  SimulatedMission out;
  const sim::TraceDay events(trace, o.day);
  sim::fly_mission(*setup.mission, **policy, events,
                   {setup.start_clock_s, o.day, static_cast<std::uint64_t>(o.trace), true},
                   out.result);
  const auto& result = out.result;
  (*policy)->end_mission(
      {o.day, result.start_clock_s, result.mission_time_s, result.daily_penalty_s, result.visits});
  out.policy = (*policy)->name();
  out.plan = setup.plan;
  out.world = w.name();
  return out;
}

}  // namespace staygo::cli
