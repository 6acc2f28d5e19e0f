// staygo repair: drops the missions `staygo history --check` reports (half missions, visits
// outside the plan, values out of range, checksums that do not match), in one transaction,
// and says what it dropped. The missions that remain are untouched.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "storage/store.hpp"

namespace staygo::cli {
namespace {

struct RepairOptions {
  std::string db;
  bool json = false;
};

int run_repair(const RepairOptions& o) {
  auto report = storage::Store::repair(o.db);
  if (!report) return store_error(report.error());
  if (o.json) {
    const nlohmann::json out = {
        {"store", o.db}, {"dropped", report->dropped}, {"missions_left", report->missions_left}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  for (const auto& line : report->dropped) fmt::print("{}: {}\n", o.db, line);
  fmt::print("{}: {} dropped, {} missions left, no problems\n", o.db,
             report->dropped.empty() ? std::string("nothing")
                                     : fmt::format("{} mission{}", report->dropped.size(),
                                                   report->dropped.size() == 1 ? "" : "s"),
             report->missions_left);
  return 0;
}

const Registration registration{
    "repair",
    "Drop the missions `history --check` reports (one transaction) and say what was dropped",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<RepairOptions>();
      app.add_option("--db", o->db, "Experience store (SQLite); must exist")->required();
      app.add_flag("--json", o->json, "Write what was dropped as JSON");
      return [o] { return run_repair(*o); };
    },
    74};

}  // namespace
}  // namespace staygo::cli
