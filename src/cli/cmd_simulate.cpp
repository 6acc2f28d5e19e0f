// staygo simulate: one mission, with its timeline.
#include <fmt/format.h>

#include <iostream>

#include "cli/command.hpp"
#include "cli/mission_output.hpp"
#include "cli/missions.hpp"

namespace staygo::cli {
namespace {

struct SimulateCommand {
  SimulateOptions mission;
  std::string timeline_file;
  std::string log_file;
  bool json = false;
};

int run_simulate(const SimulateCommand& o) {
  auto flown = simulate_mission(o.mission);
  if (!flown) return input_error(flown.error().message);
  const auto& result = flown->result;
  const auto& plan = flown->plan;
  if (int status = write_mission_files(o.timeline_file, o.log_file, plan, o.mission.day, result))
    return status;
  if (o.json) {
    auto j = mission_json(result);
    j["policy"] = flown->policy;
    j["plan"] = plan.name;
    j["world"] = flown->world;
    j["scenario"] = o.mission.setup.scenario;
    j["trace"] = o.mission.trace;
    j["day"] = o.mission.day;
    j["proc_time_s"] = o.mission.setup.tasks().proc_s;
    std::cout << j.dump(2) << "\n";
  } else {
    print_mission_text(result,
                       fmt::format("{} policy, plan {}, {} world, scenario {}, trace {}, day {}",
                                   flown->policy, plan.name, flown->world, o.mission.setup.scenario,
                                   o.mission.trace, o.mission.day));
  }
  return 0;
}

const Registration registration{
    "simulate", "Simulate one mission and print its time, decisions and timeline",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<SimulateCommand>();
      o->mission.add_to(app);
      app.add_option("--timeline", o->timeline_file, "Write the event timeline to this CSV");
      app.add_option("--log", o->log_file,
                     "Write the mission log (for 'staygo record') to this CSV");
      app.add_flag("--json", o->json, "Print JSON instead of text");
      return [o] { return run_simulate(*o); };
    },
    30};

}  // namespace
}  // namespace staygo::cli
