#include "sim/validation.hpp"

#include <fmt/format.h>

#include "policies/static_policies.hpp"

namespace staygo::sim {

using policies::Decision;

namespace {

Expected<ValidationRun> fly(ValidationRun run, const flight::FlightModel& model) {
  auto setup = MissionSetup::make(run.plan, model, run.tasks);
  if (!setup) return setup.error();
  policies::ScriptedPolicy policy(run.decisions);
  const FixedEvents events(run.events);
  fly_mission(**setup, policy, events, MissionRequest{0.0, 0, 0, true}, run.result);
  run.penalty_s = (*setup)->leg_after(1).penalty_s;
  return run;
}

}  // namespace

Expected<std::vector<ValidationRun>> run_v1(const flight::FlightModel& model,
                                            const std::vector<double>& proc_s,
                                            const V1Settings& settings) {
  std::vector<ValidationRun> runs;
  for (const double proc : proc_s) {
    ValidationRun run;
    run.name = fmt::format("V1 procT {:g} s", proc);
    run.plan.name = "v1";
    run.plan.home = {0, 0};
    for (int i = 0; i < settings.repeats; ++i) {
      run.plan.pois.push_back({0, 0});                   // WP1: go, then an event calls it back
      run.plan.pois.push_back({settings.spacing_m, 0});  // WP2: wait
      run.decisions.push_back(Decision::go);
      run.decisions.push_back(Decision::wait);
      run.events.push_back(true);
      run.events.push_back(false);
    }
    run.tasks = {settings.sense_s, proc, settings.action_s};
    auto flown = fly(std::move(run), model);
    if (!flown) return flown.error();
    runs.push_back(std::move(*flown));
  }
  return runs;
}

Expected<ValidationRun> run_v2(const flight::FlightModel& model, const mission::TaskTimes& tasks) {
  // The plan built whole, then moved in: GCC 12 at -O3 misreads assigning a short literal to
  // a member of a member as a read of uninitialised memory (-Wmaybe-uninitialized).
  mission::Plan plan{"v2", {-50, 0}, {}};
  for (int i = 0; i < 8; ++i) plan.pois.push_back({50.0 * i, 0});
  ValidationRun run;
  run.name = "V2";
  run.plan = std::move(plan);
  // Right wait, right go, wrong wait, wrong go, twice.
  run.decisions = {Decision::wait, Decision::go, Decision::wait, Decision::go,
                   Decision::wait, Decision::go, Decision::wait, Decision::go};
  run.events = {true, false, false, true, true, false, false, true};
  run.tasks = tasks;
  return fly(std::move(run), model);
}

}  // namespace staygo::sim
