// staygo run: a campaign, one CSV row per trace and day.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli/command.hpp"
#include "cli/missions.hpp"
#include "core/output_file.hpp"

namespace staygo::cli {
namespace {

struct RunCommand {
  RunOptions run;
  std::string csv_file = "-";
};

int run_run(const RunCommand& o) {
  // Before the campaign: a folder that cannot take the CSV fails now (status 1), not after it.
  std::optional<Error> unwritable;
  const auto probe_csv = [&]() -> Status {
    if (o.csv_file == "-") return Ok{};
    if (auto writable = probe_output_file(o.csv_file); !writable) {
      unwritable = writable.error();
      return writable.error();
    }
    return Ok{};
  };
  auto campaigns = run_campaigns(o.run, probe_csv);
  if (unwritable) return output_error(unwritable->message);
  if (!campaigns) return input_error(campaigns.error().message);
  std::ostringstream out;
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
  return write_output(o.csv_file, out.str());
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
