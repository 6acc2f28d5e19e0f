// staygo history: the missions of an experience store, oldest first.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "core/text.hpp"
#include "storage/store.hpp"

namespace staygo::cli {
namespace {

struct HistoryOptions {
  std::string db;
  bool json = false;
};

int run_history(const HistoryOptions& o) {
  storage::OpenOptions options;
  options.mode = storage::OpenMode::must_exist;
  auto store = storage::Store::open(o.db, options);
  if (!store) return input_error(store.error().message);
  auto missions = store->missions();
  if (!missions) return input_error(missions.error().message);
  nlohmann::json rows = nlohmann::json::array();
  if (!o.json) {
    fmt::print("{}: {} missions; {}\n", o.db, missions->size(),
               storage::describe(store->settings()));
    fmt::print("{:>5} {:>4} {:>8} {:>8} {:>6} {:>4} {:>6} {:>15} {:>5}  {}\n", "id", "day", "start",
               "end", "visits", "go", "events", "daily_penalty_s", "reset", "recorded_at");
  }
  for (const auto& m : *missions) {
    int go = 0;
    int events = 0;
    for (const auto& v : m.visits) {
      go += v.decision == policies::Decision::go ? 1 : 0;
      events += v.event ? 1 : 0;
    }
    if (o.json) {
      rows.push_back({{"id", m.id},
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
  if (o.json) std::cout << rows.dump(2) << "\n";
  return 0;
}

const Registration registration{
    "history", "List the missions of an experience store, oldest first",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<HistoryOptions>();
      app.add_option("--db", o->db, "Experience store (SQLite)")->required();
      app.add_flag("--json", o->json, "Write a JSON array of missions instead of a table");
      return [o] { return run_history(*o); };
    },
    72};

}  // namespace
}  // namespace staygo::cli
