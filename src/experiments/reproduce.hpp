#pragma once
// The paper's evaluation (paper-setup §6): experiments E1-E5 as data, the unique campaigns they
// need (an experiment that shares runs with another computes them once), run in parallel over
// campaigns and traces, with results that do not depend on the number of threads.
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "app/setup.hpp"
#include "flight/flight_model.hpp"
#include "policies/learned_policy.hpp"
#include "sim/campaign.hpp"
#include "sim/validation.hpp"
#include "world/world.hpp"

namespace staygo::experiments {

struct PolicySpec {
  std::string label;  // "wait", "tree-H12-reset1", ...
  policies::PolicyKind kind = policies::PolicyKind::wait;
  policies::LearnerSettings learned;  // when kind is learned
};

struct ExperimentDef {
  std::string id;      // E1 ..
  std::string figure;  // the paper's figure label
  std::string title;
  bool changing_world = false;
  std::vector<PolicySpec> policies;
  std::vector<double> proc_times_s;  // one value except E5
};

// E1-E5 for a setup (its memories, procT list and chosen learned configuration).
Expected<std::vector<ExperimentDef>> paper_experiments(const app::SetupConfig& setup);

// One campaign configuration flown on every trace.
struct Run {
  bool changing_world = false;
  std::string scenario;
  double proc_s = 0;
  PolicySpec policy;
  double start_clock_s = 0;
  std::vector<std::vector<sim::DayRow>> by_trace;  // [trace][day]
};

struct Progress {
  std::string experiment;  // the experiment the finished work belongs to (first that needs it)
  std::size_t done = 0;
  std::size_t total = 0;
};

struct Reproduction;

struct ReproduceRequest {
  app::SetupConfig setup;
  std::string plan_override;      // --plan
  std::string world_override;     // --world: replaces the stable world
  std::string changing_override;  // the changing world for a user's plan, if any
  std::string params_file;        // --params
  std::string calibration_file;   // --calibration
  int traces = 20;
  int jobs = 1;
  std::set<std::string> only;                        // experiment ids; empty = all
  std::function<void(const Progress&)> on_progress;  // called from the calling thread
  // Called once per experiment as soon as every run it shows is flown, from whichever worker
  // finished the last of them (experiments may finish in any order, and two at once): the
  // reproduction being built holds those runs complete (runs still flying are only written,
  // never resized) and is valid during the call only. The figures start from here.
  std::function<void(const Reproduction& partial, std::size_t experiment)> on_experiment_flown;
};

struct Reproduction {
  app::SetupConfig setup;
  std::vector<ExperimentDef> experiments;
  std::vector<Run> runs;
  // For each experiment, for each of its (policy, scenario, procT): the index into runs.
  struct Cell {
    std::string policy;
    std::string scenario;
    double proc_s;
    std::size_t run;
  };
  std::vector<std::vector<Cell>> cells;
  std::vector<std::string> scenario_names;
  int change_day = -1;
  int stable_days = 0;
  int changing_days = 0;
  std::string flight_description;
  // The validation scenarios V1 (procT 8, 10, 12 s) and V2, when asked for.
  std::vector<sim::ValidationRun> v1;
  std::vector<sim::ValidationRun> v2;
  double wall_s = 0;
  std::size_t missions_flown = 0;
};

Expected<Reproduction> reproduce(const ReproduceRequest& request);

}  // namespace staygo::experiments
