// staygo run: a campaign, one CSV row per trace and day.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <fstream>
#include <iostream>
#include <optional>

#include "advisor/advisor.hpp"
#include "cli/checks.hpp"
#include "cli/command.hpp"
#include "cli/policy_options.hpp"
#include "cli/setup_options.hpp"
#include "core/limits.hpp"
#include "core/text.hpp"
#include "sim/campaign.hpp"
#include "world/trace.hpp"

namespace staygo::cli {
namespace {

struct RunOptions {
  SetupOptions setup;
  PolicyOptions policy;
  std::string traces = "0-19";
  std::string days;
  std::string csv_file = "-";
  std::string db_file;
};

int run_run(const RunOptions& o) {
  auto setup = resolve(o.setup);
  if (!setup) return input_error(setup.error().message);
  const auto& w = *setup->world;
  auto traces = parse_int_range(o.traces);
  if (!traces || traces->first < 0) {
    return input_error("--traces: " +
                       (traces ? std::string("trace indices start at 0") : traces.error().message));
  }
  auto days =
      o.days.empty() ? Expected<IntRange>(IntRange{0, w.day_count() - 1}) : parse_int_range(o.days);
  if (!days) return input_error("--days: " + days.error().message);
  if (days->first < 0 || days->last >= w.day_count()) {
    return input_error(fmt::format("--days {}-{} is outside the world's days 0..{}", days->first,
                                   days->last, w.day_count() - 1));
  }
  // Check the policy before any work.
  if (auto probe = make_policy(o.policy, w); !probe) return input_error(probe.error().message);

  std::ofstream file;
  if (o.csv_file != "-") {
    file.open(o.csv_file);
    if (!file) return input_error(fmt::format("{}: cannot write the CSV", o.csv_file));
  }
  std::ostream& out = o.csv_file == "-" ? std::cout : file;
  fmt::print(out,
             "policy,world,scenario,proc_time_s,trace,day,start_clock_s,mission_time_s,"
             "oracle_time_s,ri,daily_penalty_s,reset,go_count,event_count\n");
  std::optional<storage::Advisor> advisor;
  int first_day = 0;
  if (!o.db_file.empty()) {
    // The campaign continues the store's: its missions are the days already flown.
    if (traces->size() != 1)
      return input_error("--db: one store holds one campaign: give one trace");
    auto opened = open_store_advisor(o.db_file, o.policy);
    if (!opened) return store_error(opened.error());
    advisor.emplace(std::move(*opened));
    auto stored = advisor->missions();
    if (!stored) return input_error(stored.error().message);
    first_day = stored->empty() ? 0 : stored->back().day + 1;
    if (o.days.empty()) days->first = std::max(days->first, first_day);
    if (days->first != first_day) {
      return input_error(
          fmt::format("--days: {} holds days 0..{}; the campaign continues at day {}", o.db_file,
                      first_day - 1, first_day));
    }
  }
  for (int k = traces->first; k <= traces->last; ++k) {
    const auto trace = world::generate_trace(w, static_cast<std::uint64_t>(k));
    auto policy = make_policy(o.policy, w);
    policies::Policy& flown = advisor ? advisor->policy() : **policy;
    sim::CampaignRequest request;
    request.start_clock_s = setup->start_clock_s;
    request.trace_index = k;
    request.last_day = days->last;
    request.first_day = first_day;
    const auto rows = sim::run_campaign(*setup->mission, w, trace, flown, request);
    if (advisor && !advisor->policy_status()) {
      return input_error(advisor->policy_status().error().message);
    }
    for (const auto& row : rows) {
      if (row.day < days->first) continue;
      fmt::print(out, "{},{},{},{},{},{},{:.3f},{:.6f},{:.6f},{:.6f},{:.6f},{},{},{}\n",
                 flown.name(), w.name(), o.setup.scenario, o.setup.tasks().proc_s, row.trace,
                 row.day, row.start_clock_s, row.mission_time_s, row.oracle_time_s, row.ri_percent,
                 row.daily_penalty_s, row.reset ? 1 : 0, row.go_count, row.event_count);
    }
  }
  return 0;
}

const Registration registration{
    "run", "Run a campaign (days x traces) and write one CSV row per trace and day",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<RunOptions>();
      o->policy.add_to(app);
      o->setup.add_to(app);
      app.add_option("--traces", o->traces, "Trace indices A-B (trace k from seed k)")
          ->capture_default_str()
          ->check(int_range(0, kIntMax));
      app.add_option("--days", o->days, "Days A-B to print (default: all days of the world)")
          ->check(int_range(0, limits::kMaxDays - 1));
      app.add_option("--csv", o->csv_file, "Output CSV file ('-' for standard output)")
          ->capture_default_str();
      app.add_option(
          "--db", o->db_file,
          "Experience store: the learned policy reads and writes it (continues its days)");
      return [o] { return run_run(*o); };
    },
    40};

}  // namespace
}  // namespace staygo::cli
