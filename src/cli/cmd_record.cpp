// staygo record: import one mission log into a store and close that mission (daily penalty,
// detector, memory reset) in one transaction.
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "advisor/advisor.hpp"
#include "cli/command.hpp"
#include "core/input_file.hpp"
#include "mission/plan_io.hpp"
#include "sim/mission_log.hpp"

namespace staygo::cli {
namespace {

struct RecordOptions {
  std::string db;
  std::string log;
  std::string plan = "paper";
  bool json = false;
};

int run_record(const RecordOptions& o) {
  // Everything about the input is checked before the store is opened (or created).
  auto plan = mission::load_plan(o.plan);
  if (!plan) return input_error(plan.error().message);
  auto text = read_input_file(o.log, "mission log");
  if (!text) return input_error(text.error().message);
  std::istringstream in(*text);
  auto log = sim::parse_mission_log(in, o.log, static_cast<int>(plan->poi_count()));
  if (!log) return input_error(log.error().message);
  if (log->fingerprint != plan->fingerprint()) {
    return input_error(
        fmt::format("{}:2: the log was flown on plan '{}' (fingerprint {}), not on --plan {} ({})",
                    o.log, log->plan_name, log->fingerprint, o.plan, plan->fingerprint()));
  }
  auto advisor = advisor::Advisor::open(o.db);
  if (!advisor) return store_error(advisor.error());
  for (const auto& w : advisor->warnings()) fmt::print(stderr, "staygo: warning: {}\n", w);
  auto summary = advisor->record_log(*log, *plan, o.log);
  if (!summary) return input_error(summary.error().message);
  if (o.json) {
    nlohmann::json out = {
        {"id", summary->id},         {"day", summary->day},
        {"visits", summary->visits}, {"daily_penalty_s", summary->daily_penalty_s},
        {"reset", summary->reset},   {"missions", advisor->mission_count()}};
    std::cout << out.dump(2) << "\n";
  } else {
    fmt::print("recorded mission {} (day {}, {} visits) in {}: daily penalty {:.3f} s{}\n",
               summary->id, summary->day, summary->visits, o.db, summary->daily_penalty_s,
               summary->reset ? "; anomaly: the memory was reset to this mission" : "");
  }
  return 0;
}

const Registration registration{
    "record", "Record one mission log in an experience store and close the mission",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<RecordOptions>();
      app.add_option("--db", o->db, "Experience store (SQLite; created if missing)")->required();
      app.add_option("--log", o->log, "Mission log CSV, as staygo simulate --log writes it")
          ->required();
      app.add_option("--plan", o->plan, "The log's plan: 'paper' or a plan file")
          ->capture_default_str();
      app.add_flag("--json", o->json, "Write the result as JSON");
      return [o] { return run_record(*o); };
    },
    71};

}  // namespace
}  // namespace staygo::cli
