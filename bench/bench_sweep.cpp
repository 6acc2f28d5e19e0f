// staygo sweep's costs: planning a 10^5-cell grid, and one cell of a one-trace 31-day learned
// campaign against the same campaign flown directly (the per-cell overhead: the cell's setup,
// its policy, its metrics).
#include <benchmark/benchmark.h>

#include <string>

#include "flight/flight_model.hpp"
#include "mission/plan.hpp"
#include "policies/learned_policy.hpp"
#include "sim/campaign.hpp"
#include "sim/scenario.hpp"
#include "sweep/sweep.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace {

const char* kHundredThousand = R"([axes]
proc_time_s = { from = 1, to = 100, step = 1 }
WPNAV_SPEED = { from = 100, to = 1090, step = 10 }
memory = { from = 1, to = 10, step = 1 }
)";

// Parsing (every value checked through its declaration) and the cost-balanced split.
void BM_PlanHundredThousandCells(benchmark::State& state) {
  for (auto _ : state) {
    auto grid = staygo::sweep::parse_grid(kHundredThousand, "big.toml");
    auto cells = staygo::sweep::shard_cells(*grid, {0, 4});
    benchmark::DoNotOptimize(cells.data());
  }
}
BENCHMARK(BM_PlanHundredThousandCells)->Unit(benchmark::kMillisecond);

// The one-trace 31-day learned campaign flown directly (with the oracle, as bench_sim's).
void BM_LearnedCampaignDirect(benchmark::State& state) {
  auto model = staygo::flight::make_kinematic_model({}, staygo::flight::Profile::guided);
  staygo::sim::MissionSetup setup{staygo::mission::paper_plan(), *model, {}};
  const auto world = staygo::world::builtin_world("stable")->extended(31);
  const auto trace = staygo::world::generate_trace(world, 0);
  const auto& paper = staygo::app::paper_setup();
  const double start = *staygo::sim::scenario_start_clock_s(paper.scenarios.front(), setup, world);
  for (auto _ : state) {
    auto policy = std::move(*staygo::policies::LearnedPolicy::make(paper.learning));
    staygo::sim::CampaignRequest request;
    request.start_clock_s = start;
    request.last_day = 30;
    auto rows = staygo::sim::run_campaign(setup, world, trace, *policy, request);
    benchmark::DoNotOptimize(rows.data());
  }
}
BENCHMARK(BM_LearnedCampaignDirect)->Unit(benchmark::kMicrosecond);

// Runs the cells of a one-trace, 31-day learned grid in turn, each after the one before (the
// cell cache keeps what the axes leave unchanged).
void run_cells_in_turn(benchmark::State& state, const std::string& axes) {
  const std::string text = R"([sweep]
traces = 1
days = 31
metrics = ["mean_ri", "median_ri", "worst_ri", "resets"]
[axes]
)" + axes;
  auto grid = staygo::sweep::parse_grid(text, "cell.toml");
  auto cache = staygo::sweep::make_cell_cache();
  std::size_t cell = 0;
  for (auto _ : state) {
    auto result = staygo::sweep::run_cell(*grid, cell, *cache);
    benchmark::DoNotOptimize(result->values.data());
    cell = (cell + 1) % grid->cell_count();
  }
}

// The same campaign as sweep cells: an axis (the learner's seed, which the stable world's
// reset1 never draws on) that leaves the flight timings, world and traces of the cell before.
void BM_SweepCellLearned(benchmark::State& state) {
  run_cells_in_turn(state, "seed = { from = 0, to = 99, step = 1 }\n");
}
BENCHMARK(BM_SweepCellLearned)->Unit(benchmark::kMicrosecond);

// Cells whose procT changes every time: the flight timings are computed again for each.
void BM_SweepCellLearnedNewProcT(benchmark::State& state) {
  run_cells_in_turn(state, "proc_time_s = { from = 1, to = 20, step = 1 }\n");
}
BENCHMARK(BM_SweepCellLearnedNewProcT)->Unit(benchmark::kMicrosecond);

}  // namespace
