#pragma once
// The decision benchmark (staygo bench): every world x scenario x policy, flown on the same
// traces for the same days, each mission against the oracle with the true p of its day.
// Deterministic whatever the number of threads: every (cell, trace) writes only its own slot.
#include <cstddef>
#include <string>
#include <vector>

#include "app/setup.hpp"
#include "core/expected.hpp"
#include "sim/campaign.hpp"

namespace staygo::benchmark {

// A policy flown elsewhere, joining the benchmark under `name` (external.hpp).
struct ExternalPolicy {
  std::string name;
  std::string csv_file;
};

struct BenchRequest {
  app::SetupConfig setup;             // plan, flight model, task times, scenarios, seeds
  std::string params_file;            // an ArduPilot parameter file over setup.params
  std::vector<std::string> worlds;    // names or TOML files; empty: every built-in world
  std::vector<std::string> policies;  // registered names; empty: every benchmarked policy
  int traces = 20;                    // trace k from seed k (paper-setup §4)
  int days = 61;                      // days 0..days-1; a shorter world holds its last day
  int jobs = 1;
  std::vector<ExternalPolicy> external;  // ranked after the flown policies, in this order
};

// One (world, scenario, policy): its campaigns, one per trace.
struct BenchCell {
  std::size_t world = 0, scenario = 0, policy = 0;  // indices into the result's name lists
  double start_clock_s = 0;
  std::vector<std::vector<sim::DayRow>> by_trace;  // [trace][day]
};

// Over every trace and every day >= 1 (day 0 has no experience for any learner).
struct CellMetrics {
  std::vector<double> mean_ri_by_day;  // [day], days 0..days-1: the mean over traces
  double mean_ri_percent = 0;          // over the per-mission RI values
  double median_ri_percent = 0;
  double p95_ri_percent = 0;  // linear interpolation between order statistics (NumPy's default)
  double max_ri_percent = 0;  // the worst case
  double median_time_min = 0;
  double max_time_min = 0;
  std::size_t missions = 0;
};

struct BenchResult {
  std::vector<std::string> worlds;          // display names, in request order
  std::vector<std::string> scenarios;       // the setup's
  std::vector<std::string> policies;        // the flown ones, then the external ones
  std::vector<std::string> policy_sources;  // per policy: its CSV file if external, else ""
  std::vector<int> change_days;             // per world: first day differing from day 0, or -1
  int traces = 0;
  int days = 0;
  int jobs = 1;
  std::vector<BenchCell> cells;    // world-major, then scenario, then policy
  std::size_t missions_flown = 0;  // including the oracle's; not the external policies'

  double wall_s = 0;

  const BenchCell& cell(std::size_t world, std::size_t scenario, std::size_t policy) const {
    return cells[(world * scenarios.size() + scenario) * policies.size() + policy];
  }
};

Expected<BenchResult> run_benchmark(const BenchRequest& request);

CellMetrics cell_metrics(const BenchCell& cell);
// The metrics of several cells' missions pooled (e.g. one world and policy, every scenario).
CellMetrics pooled_metrics(const std::vector<const BenchCell*>& cells);
// The same over the missions of days first_day..last_day only (mean_ri_by_day keeps every
// day): a sweep's metric days. pooled_metrics is days 1 and after.
CellMetrics range_metrics(const std::vector<const BenchCell*>& cells, int first_day, int last_day);
// The q-quantile (0..1) of values, linear between order statistics; NaN when empty.
double quantile(std::vector<double> values, double q);

}  // namespace staygo::benchmark
