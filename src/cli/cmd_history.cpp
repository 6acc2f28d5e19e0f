// staygo history: the missions of an experience store, oldest first, then the missions `fly`
// abandoned (code and reason; kept, never learned from); --check: the store's
// problems of meaning, one line each, and an exit status saying whether it is sound. Read-only:
// the file is never created, migrated or written.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "cli/command.hpp"
#include "core/text.hpp"
#include "storage/store.hpp"

namespace staygo::cli {
namespace {

struct HistoryOptions {
  std::string db;
  bool json = false;
  bool check = false;
};

// Go decisions and events among a mission's visits.
std::pair<int, int> go_and_events(const std::vector<policies::VisitOutcome>& visits) {
  int go = 0;
  int events = 0;
  for (const auto& v : visits) {
    go += v.decision == policies::Decision::go ? 1 : 0;
    events += v.event ? 1 : 0;
  }
  return {go, events};
}

// 0: sound; 1: problems (listed on stdout, one line each); 2: not a store it can read.
int run_check(const storage::Store& store, bool json) {
  const auto& problems = store.problems();
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& p : problems)
      list.push_back({{"mission", p.mission ? nlohmann::json(*p.mission) : nlohmann::json(nullptr)},
                      {"abandoned", p.abandoned},
                      {"where", p.where},
                      {"problem", p.what}});
    const nlohmann::json out = {
        {"store", store.path()}, {"clean", problems.empty()}, {"problems", list}};
    std::cout << out.dump(2) << "\n";
  } else if (problems.empty()) {
    auto count = store.mission_count();
    auto abandoned = store.abandoned_missions();
    const std::size_t k = abandoned ? abandoned->size() : 0;
    fmt::print("{}: {} missions, {}no problems\n", store.path(), count ? *count : 0,
               k > 0 ? fmt::format("{} abandoned, ", k) : "");
  } else {
    for (const auto& p : problems) fmt::print("{}: {}\n", store.path(), p.message());
  }
  return problems.empty() ? 0 : 1;
}

int run_history(const HistoryOptions& o) {
  storage::OpenOptions options;
  options.mode = storage::OpenMode::read_only;
  auto store = storage::Store::open(o.db, options);
  if (!store) return store_error(store.error());
  if (o.check) return run_check(*store, o.json);
  if (!store->problems().empty())
    fmt::print(stderr, "staygo: warning: {}\n", store->problem_summary());
  auto missions = store->missions();
  if (!missions) return store_error(missions.error());
  nlohmann::json rows = nlohmann::json::array();
  if (!o.json) {
    fmt::print("{}: {} missions; {}\n", o.db, missions->size(),
               storage::describe(store->settings()));
    fmt::print("{:>5} {:>4} {:>8} {:>8} {:>6} {:>4} {:>6} {:>15} {:>5}  {}\n", "id", "day", "start",
               "end", "visits", "go", "events", "daily_penalty_s", "reset", "recorded_at");
  }
  for (const auto& m : *missions) {
    const auto [go, events] = go_and_events(m.visits);
    if (o.json) {
      rows.push_back({{"status", "complete"},
                      {"id", m.id},
                      {"plan", m.plan_name},
                      {"fingerprint", m.fingerprint},
                      {"day", m.day},
                      {"start", format_clock(m.start_clock_s)},
                      {"start_clock_s", m.start_clock_s},
                      {"end", format_clock(m.end_clock_s)},
                      {"end_clock_s", m.end_clock_s},
                      {"visits", m.visits.size()},
                      {"go", go},
                      {"events", events},
                      {"daily_penalty_s", m.daily_penalty_s},
                      {"reset", m.reset},
                      {"recorded_at", m.recorded_at}});
    } else {
      fmt::print("{:>5} {:>4} {:>8} {:>8} {:>6} {:>4} {:>6} {:>15.3f} {:>5}  {}\n", m.id, m.day,
                 format_clock(m.start_clock_s, 0), format_clock(m.end_clock_s, 0), m.visits.size(),
                 go, events, m.daily_penalty_s, m.reset ? "yes" : "no", m.recorded_at);
    }
  }
  auto abandoned = store->abandoned_missions();
  if (!abandoned) return store_error(abandoned.error());
  if (!o.json && !abandoned->empty()) {
    fmt::print(
        "{}: {} abandoned mission{} (ended by fly without completing; listed, not learned "
        "from)\n",
        o.db, abandoned->size(), abandoned->size() == 1 ? "" : "s");
    fmt::print("{:>5} {:>4} {:>8} {:>8} {:>6} {:>4} {:>6} {:<15} {:<20}  {}\n", "id", "day",
               "start", "end", "visits", "go", "events", "code", "recorded_at", "reason");
  }
  for (const auto& a : *abandoned) {
    const auto [go, events] = go_and_events(a.visits);
    if (o.json) {
      rows.push_back({{"status", "abandoned"},
                      {"id", a.id},
                      {"plan", a.plan_name},
                      {"fingerprint", a.fingerprint},
                      {"day", a.day},
                      {"start", format_clock(a.start_clock_s)},
                      {"start_clock_s", a.start_clock_s},
                      {"start_hour", hour_of(a.start_clock_s)},
                      {"end", format_clock(a.end_clock_s)},
                      {"end_clock_s", a.end_clock_s},
                      {"visits", a.visits.size()},
                      {"poi_count", a.poi_count},
                      {"go", go},
                      {"events", events},
                      {"code", to_string(a.code)},
                      {"reason", a.reason},
                      {"recorded_at", a.recorded_at}});
    } else {
      fmt::print("{:>5} {:>4} {:>8} {:>8} {:>6} {:>4} {:>6} {:<15} {:<20}  {}\n", a.id, a.day,
                 format_clock(a.start_clock_s, 0), format_clock(a.end_clock_s, 0),
                 fmt::format("{}/{}", a.visits.size(), a.poi_count), go, events, to_string(a.code),
                 a.recorded_at, a.reason);
    }
  }
  if (o.json) std::cout << rows.dump(2) << "\n";
  return 0;
}

const Registration registration{
    "history",
    "List the missions of an experience store, oldest first, then the abandoned ones with their "
    "code and reason (--check: its problems)",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<HistoryOptions>();
      app.add_option("--db", o->db, "Experience store (SQLite)")->required();
      app.add_flag("--json", o->json,
                   "Write a JSON array of missions instead of a table (\"status\": complete or "
                   "abandoned; abandoned ones with \"code\" and \"reason\")");
      app.add_flag("--check", o->check,
                   "Check the store's meaning (visit counts, visits outside the plan, values, "
                   "checksums, settings): one line per problem; exit 0 clean, 1 problems");
      return [o] { return run_history(*o); };
    },
    72};

}  // namespace
}  // namespace staygo::cli
