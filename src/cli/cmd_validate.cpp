// staygo validate v1|v2: the paper's validation scenarios with their timelines.
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/command.hpp"
#include "cli/mission_output.hpp"
#include "cli/settings_options.hpp"
#include "cli/settings_registry.hpp"
#include "cli/setup_options.hpp"
#include "core/text.hpp"
#include "mission/task_settings.hpp"
#include "sim/validation.hpp"

namespace staygo::cli {
namespace {

struct ValidateOptions : ParamFileOption {
  std::string scenario;
  // The setup's [flight] section: --profile, --calibration and the flight parameters.
  app::SetupConfig flight = app::paper_setup();
  std::shared_ptr<CommandSettings> settings;
  std::vector<double> proc_s;
  std::string timeline_file;
  bool json = false;
};

void print_timeline(const sim::MissionResult& result) {
  fmt::print("  {:>9}  {:<12}  {:<13} {:>4}  {}\n", "t_s", "clock", "event", "poi", "detail");
  for (const auto& e : result.timeline) {
    fmt::print("  {:9.3f}  {:<12}  {:<13} {:>4}  {}\n", e.clock_s - result.start_clock_s,
               format_clock(e.clock_s), sim::to_string(e.kind), e.poi, e.detail);
  }
}

int run_validate(const ValidateOptions& o) {
  auto model = load_flight_model(o.params_file, o.flight);
  if (!model) return input_error(model.error().message);
  std::vector<sim::ValidationRun> runs;
  if (o.scenario == "v1") {
    auto v1 = sim::run_v1(**model, o.proc_s.empty() ? std::vector<double>{8, 10, 12} : o.proc_s);
    if (!v1) return input_error(v1.error().message);
    runs = std::move(*v1);
  } else {
    mission::TaskTimes tasks;
    if (!o.proc_s.empty()) tasks.proc_s = o.proc_s.front();
    auto v2 = sim::run_v2(**model, tasks);
    if (!v2) return input_error(v2.error().message);
    runs.push_back(std::move(*v2));
  }
  if (!o.timeline_file.empty()) {
    std::ostringstream csv;
    write_timeline_csv(csv, runs.front().result);
    if (int status = write_output(o.timeline_file, csv.str())) return status;
  }
  if (o.json) {
    auto all = nlohmann::json::array();
    for (const auto& run : runs) {
      auto j = mission_json(run.result);
      j["name"] = run.name;
      j["proc_time_s"] = run.tasks.proc_s;
      j["penalty_s"] = run.penalty_s;
      all.push_back(j);
    }
    std::cout << all.dump(2) << "\n";
    return 0;
  }
  for (const auto& run : runs) {
    print_mission_text(run.result, run.name);
    if (o.scenario == "v1")
      fmt::print("  penalty of one return (penaltyT): {:.2f} s\n", run.penalty_s);
    print_timeline(run.result);
    fmt::print("\n");
  }
  return 0;
}

const Registration registration{
    "validate", "Fly the paper's validation scenarios V1 (back and forth) or V2 (8 POIs)",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<ValidateOptions>();
      app.add_option("scenario", o->scenario, "v1 or v2")
          ->required()
          ->check(CLI::IsMember({"v1", "v2"}));
      o->settings = std::make_shared<CommandSettings>("validate", settings_registry());
      bind_flight_model(*o->settings, o->flight, *o);
      o->settings->add_to(app);
      // Each value is a procT: checked by [mission] proc_time_s's declaration.
      const auto& proc = mission::task_time_settings().find("proc_time_s")->info;
      app.add_option("--proc-time", o->proc_s,
                     "procT values, comma-separated (v1: default 8,10,12; v2: 10)")
          ->delimiter(',')
          ->check(declared_value(proc));
      app.add_option("--timeline", o->timeline_file, "Write the (first) timeline to this CSV");
      app.add_flag("--json", o->json, "Print JSON instead of text");
      return [o] { return run_validate(*o); };
    },
    60};

}  // namespace
}  // namespace staygo::cli
