// staygo run: a campaign, one CSV row per trace and day.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <fstream>
#include <iostream>

#include "cli/command.hpp"
#include "cli/missions.hpp"

namespace staygo::cli {
namespace {

struct RunCommand {
  RunOptions run;
  std::string csv_file = "-";
};

int run_run(const RunCommand& o) {
  std::ofstream file;
  const auto open_csv = [&]() -> Status {
    if (o.csv_file == "-") return Ok{};
    file.open(o.csv_file);
    if (!file) return Error{fmt::format("{}: cannot write the CSV", o.csv_file)};
    return Ok{};
  };
  auto campaigns = run_campaigns(o.run, open_csv);
  if (!campaigns) return input_error(campaigns.error().message);
  std::ostream& out = o.csv_file == "-" ? std::cout : file;
  fmt::print(out,
             "policy,world,scenario,proc_time_s,trace,day,start_clock_s,mission_time_s,"
             "oracle_time_s,ri,daily_penalty_s,reset,go_count,event_count\n");
  for (const auto& row : campaigns->rows) {
    fmt::print(out, "{},{},{},{},{},{},{:.3f},{:.6f},{:.6f},{:.6f},{:.6f},{},{},{}\n",
               campaigns->policy, campaigns->world, campaigns->scenario, campaigns->proc_time_s,
               row.trace, row.day, row.start_clock_s, row.mission_time_s, row.oracle_time_s,
               row.ri_percent, row.daily_penalty_s, row.reset ? 1 : 0, row.go_count,
               row.event_count);
  }
  return 0;
}

const Registration registration{
    "run", "Run a campaign (days x traces) and write one CSV row per trace and day",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<RunCommand>();
      o->run.add_to(app);
      app.add_option("--csv", o->csv_file, "Output CSV file ('-' for standard output)")
          ->capture_default_str();
      return [o] { return run_run(*o); };
    },
    40};

}  // namespace
}  // namespace staygo::cli
