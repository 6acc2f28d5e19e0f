// The sweep module: grids read through the settings' declarations (every kind of error names
// its line and key), the product and zip enumeration against a second count, the cost-balanced
// split, a cell's metrics against campaigns flown directly, and merged files identical for
// any split and any number of threads.
#include "sweep/sweep.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "benchmark/benchmark.hpp"
#include "policies/learned_policy.hpp"
#include "policies/registry.hpp"
#include "policies/static_policies.hpp"
#include "sim/campaign.hpp"
#include "sim/mission_setup.hpp"
#include "sim/scenario.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::sweep {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path fresh_dir(const std::string& name) {
  // A folder of this process's own: another build's tests may run at the same time.
  const auto dir =
      fs::temp_directory_path() / ("staygo_sweep_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  return dir;
}

const std::string kSmall = R"([sweep]
traces = 2
days = 8
metric_days = "2-7"
metrics = ["mean_ri", "median_ri", "worst_ri", "gain", "resets"]
baseline = "wait"

[axes]
proc_time_s = [6, 10]
WPNAV_SPEED = { from = 300, to = 500, step = 100 }
policy = ["learned", "go"]
)";

TEST(SweepGrid, AxesGoThroughTheSettingsDeclarations) {
  auto grid = parse_grid(kSmall, "g.toml");
  ASSERT_TRUE(grid) << grid.error().message;
  ASSERT_EQ(grid->axes.size(), 3U);
  EXPECT_EQ(grid->axes[0].qualified, "mission.proc_time_s");
  EXPECT_EQ(grid->axes[1].qualified, "flight.params.WPNAV_SPEED");
  EXPECT_EQ(grid->axes[1].labels, (std::vector<std::string>{"300", "400", "500"}));
  EXPECT_EQ(grid->axes[2].qualified, "policy.policy");
  EXPECT_EQ(grid->cell_count(), 2U * 3U * 2U);
  EXPECT_EQ(grid->first_metric_day, 2);
  EXPECT_EQ(grid->last_metric_day, 7);
  // A cell's setup equals the paper setup with the same values set by name, as the setup TOML
  // and the command line set them.
  auto cell = grid->cell_config(2 * 3 * 1 + 2 * 2 + 1);  // proc 10, speed 500, go
  ASSERT_TRUE(cell);
  auto expected = app::paper_setup();
  ASSERT_TRUE(app::set_setting(expected, "mission.proc_time_s", "10"));
  ASSERT_TRUE(app::set_setting(expected, "flight.params.WPNAV_SPEED", "500"));
  EXPECT_EQ(cell->setup.tasks.proc_s, expected.tasks.proc_s);
  EXPECT_EQ(cell->setup.params.wpnav_speed_mps, expected.params.wpnav_speed_mps);
  EXPECT_EQ(cell->policy.policy, policies::PolicyKind::go);
}

// An axis may name its setting by the settings registry's qualified name (`staygo settings`):
// the same setting, the same cells, as its grid name.
TEST(SweepGrid, AxesTakeTheRegistrysNames) {
  auto grid_names = parse_grid(R"([axes]
WPNAV_SPEED = [300, 500]
memory = [4, "inf"]
world = ["stable", "changing"]
scenario = ["out"]
)",
                               "a.toml");
  auto registry_names = parse_grid(R"([axes]
"flight.WPNAV_SPEED" = [300, 500]
"policy.memory" = [4, "inf"]
"world.name" = ["stable", "changing"]
"campaign.scenario" = ["out"]
)",
                                   "b.toml");
  ASSERT_TRUE(grid_names) << grid_names.error().message;
  ASSERT_TRUE(registry_names) << registry_names.error().message;
  ASSERT_EQ(grid_names->axes.size(), registry_names->axes.size());
  for (std::size_t a = 0; a < grid_names->axes.size(); ++a) {
    EXPECT_EQ(grid_names->axes[a].qualified, registry_names->axes[a].qualified);
    EXPECT_EQ(grid_names->axes[a].labels, registry_names->axes[a].labels);
  }
  EXPECT_EQ(registry_names->axes[0].qualified, "flight.params.WPNAV_SPEED");
  EXPECT_EQ(registry_names->axes[1].qualified, "learning.memory");
}

TEST(SweepGrid, ProductAndZipEnumerateEveryCombinationOnce) {
  auto grid = parse_grid(R"([sweep]
zip = [["sense_time_s", "proc_time_s"]]
[axes]
memory = [4, 12, "inf"]
sense_time_s = [0.5, 1]
world = ["stable", "changing"]
proc_time_s = [5, 10]
)",
                         "z.toml");
  ASSERT_TRUE(grid) << grid.error().message;
  EXPECT_EQ(grid->cell_count(), 3U * 2U * 2U);
  std::set<std::vector<std::size_t>> seen;
  for (std::size_t c = 0; c < grid->cell_count(); ++c) {
    const auto idx = grid->value_indices(c);
    EXPECT_EQ(idx[1], idx[3]) << "zipped axes move together";
    seen.insert(idx);
  }
  EXPECT_EQ(seen.size(), grid->cell_count());
  // The last dimension varies fastest: cell 1 differs from cell 0 in the world only.
  EXPECT_EQ(grid->value_indices(1), (std::vector<std::size_t>{0, 0, 1, 0}));
}

struct BadGrid {
  std::string text;
  std::string starts;  // the message begins with this (file, line, key)
};

TEST(SweepGrid, EveryKindOfErrorNamesTheLineAndTheKey) {
  const std::vector<BadGrid> bad{
      {"[sweep]\ntraces = 2\n[axes]\nproc_tme_s = [1, 2]\n",
       "b.toml:4: axes.proc_tme_s: unknown setting (did you mean 'proc_time_s'?)"},
      {"[axes]\nproc_time_s = [6, -1]\n", "b.toml:2: axes.proc_time_s: -1 is outside"},
      {"[axes]\nproc_time_s = [6, \"10\"]\n", "b.toml:2: axes.proc_time_s: '10' is text"},
      {"[axes]\nmemory = [0, 12]\n", "b.toml:2: axes.memory: 0 is outside"},
      {"[axes]\nregressor = [\"tree\", \"forest\"]\n", "b.toml:2: axes.regressor:"},
      {"[axes]\npolicy = [\"learned\", \"wiat\"]\n", "b.toml:2: axes.policy:"},
      {"[axes]\nWPNAV_SPEED = { from = 300, to = 200, step = 100 }\n",
       "b.toml:2: axes.WPNAV_SPEED: to is below from"},
      {"[axes]\nWPNAV_SPEED = { from = 300, to = 500, step = 0 }\n",
       "b.toml:2: axes.WPNAV_SPEED: step must be positive"},
      {"[axes]\nWPNAV_SPEED = { from = 300, to = 500 }\n",
       "b.toml:2: axes.WPNAV_SPEED: a range needs"},
      {"[axes]\nproc_time_s = [6, 6]\n", "b.toml:2: axes.proc_time_s: the value 6 is given twice"},
      {"[sweep]\ntrace = 2\n",
       "b.toml:2: sweep.trace: unknown key in [sweep] (did you mean 'traces'?)"},
      {"[sweep]\ntraces = 0\n", "b.toml:2: sweep.traces: 0 is outside"},
      {"[sweep]\ndays = 10\nmetric_days = \"5-20\"\n", "b.toml:3: sweep.metric_days:"},
      {"[sweep]\nmetrics = [\"mean_ri\", \"best\"]\n", "b.toml:2: sweep.metrics:"},
      {"[sweep]\nmetrics = [\"gain\"]\n", "b.toml:2: sweep.metrics: gain needs sweep.baseline"},
      {"[sweep]\nbaseline = \"nope\"\n", "b.toml:2: sweep.baseline:"},
      {"[sweep]\nzip = [[\"a\", \"proc_time_s\"]]\n[axes]\nproc_time_s = [1, 2]\n",
       "b.toml:2: sweep.zip: a is not an axis"},
      {"[sweep]\nzip = [[\"memory\", \"proc_time_s\"]]\n[axes]\nproc_time_s = [1, 2]\nmemory = [1, "
       "2, 3]\n",
       "b.toml:2: sweep.zip: proc_time_s has 2 values but memory has 3"},
      {"[sweep]\nheatmaps = [[\"proc_time_s\"]]\n[axes]\nproc_time_s = [1, 2]\n",
       "b.toml:2: sweep.heatmaps: a heatmap names two axes"},
      {"[sweep]\nheatmaps = [[\"proc_time_s\", \"memory\"]]\n[axes]\nproc_time_s = [1, 2]\nmemory "
       "= 3\n",
       "b.toml:2: sweep.heatmaps: memory has one value"},
      {"[axess]\n", "b.toml:1: axess: unknown section"},
      {"[axes]\nplan = [\"paper\", \"/nonexistent/plan.csv\"]\n", "b.toml:2: axes.plan: "},
      {"[axes]\nworld = [\"stable\", \"/nonexistent/w.toml\"]\n", "b.toml:2: axes.world: "},
      {"[axes]\nscenario = [\"out\", \"noon\"]\n", "b.toml:2: axes.scenario: "},
      {"[axes]\nproc_time_s = [6, 7\n", "b.toml:2: "},
      {"[axes.world_parameters]\nhgh = [0.5, 0.6]\n",
       "b.toml:2: axes.world_parameters.hgh: config/worlds/stable.toml: world parameter 'hgh' is "
       "not declared (did you mean 'high'?)"},
      {"[axes.world_parameters]\nhigh = [0.5, 1.5]\n",
       "b.toml:2: axes.world_parameters.high: 1.5 is outside [0, 1]"},
      {"[axes]\nworld_parameters = [0.5]\n", "b.toml:2: axes.world_parameters: a table"},
      {"[axes]\nworld = [\"stable\", \"flip7\"]\n[axes.world_parameters]\nhigh = 0.4\nhigh2 = "
       "[0.1, 0.2]\n",
       "b.toml:5: axes.world_parameters.high2: "},
  };
  for (const auto& b : bad) {
    auto grid = parse_grid(b.text, "b.toml");
    ASSERT_FALSE(grid) << b.text;
    EXPECT_EQ(grid.error().message.rfind(b.starts, 0), 0U)
        << "got: " << grid.error().message << "\nwant: " << b.starts;
    EXPECT_EQ(grid.error().message.find('\n'), std::string::npos) << grid.error().message;
  }
}

// Every grid of examples/sweeps/ reads (the READMEs point users at them).
TEST(SweepGrid, TheExampleGridsRead) {
  std::map<std::string, std::size_t> cells;
  for (const auto& entry :
       fs::directory_iterator(fs::path(STAYGO_SOURCE_DIR) / "examples/sweeps")) {
    if (entry.path().extension() != ".toml") continue;
    const auto grid = load_grid(entry.path());
    ASSERT_TRUE(grid) << grid.error().message;
    cells[entry.path().stem().string()] = grid->cell_count();
  }
  EXPECT_EQ(cells.at("proc_speed_memory"), 27U);
  EXPECT_EQ(cells.at("zipped_tasks"), 18U);
  EXPECT_EQ(cells.at("world_levels"), 54U);  // 2 worlds x 3 policies x 3 x 3 levels
}

TEST(SweepShards, ParsedFromTheOptionAndFromSlurm) {
  EXPECT_EQ(parse_shard("2/4")->index, 2);
  EXPECT_FALSE(parse_shard("4/4"));
  EXPECT_FALSE(parse_shard("1"));
  EXPECT_FALSE(parse_shard("-1/3"));
  std::map<std::string, std::string> env{
      {"SLURM_ARRAY_TASK_ID", "7"}, {"SLURM_ARRAY_TASK_MIN", "5"}, {"SLURM_ARRAY_TASK_MAX", "8"}};
  const auto lookup = [&](const char* name) -> const char* {
    auto at = env.find(name);
    return at == env.end() ? nullptr : at->second.c_str();
  };
  auto s = shard_from_environment(lookup);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->index, 2);
  EXPECT_EQ(s->count, 4);
  env["SLURM_ARRAY_TASK_COUNT"] = "4";
  EXPECT_EQ(shard_from_environment(lookup)->count, 4);
  env["SLURM_ARRAY_TASK_COUNT"] = "2";  // --array=5-8:2
  EXPECT_FALSE(shard_from_environment(lookup));
  env.erase("SLURM_ARRAY_TASK_ID");
  EXPECT_FALSE(shard_from_environment(lookup));
}

TEST(SweepShards, EveryCellInExactlyOneShardAndLoadsWithinTheCostliestCell) {
  auto grid = parse_grid(R"([axes]
policy = ["wait", "learned", "adaptive", "perceptron", "go"]
proc_time_s = { from = 1, to = 20, step = 1 }
)",
                         "s.toml");
  ASSERT_TRUE(grid) << grid.error().message;
  const std::size_t n = grid->cell_count();
  for (int count : {1, 2, 3, 7}) {
    std::vector<int> owner(n, -1);
    std::vector<double> load(static_cast<std::size_t>(count), 0);
    double costliest = 0;
    for (int i = 0; i < count; ++i) {
      const auto cells = shard_cells(*grid, {i, count});
      EXPECT_TRUE(std::is_sorted(cells.begin(), cells.end()));
      for (auto c : cells) {
        EXPECT_EQ(owner[c], -1) << "cell " << c << " in two shards";
        owner[c] = i;
        load[static_cast<std::size_t>(i)] += estimated_cost(*grid, c);
        costliest = std::max(costliest, estimated_cost(*grid, c));
      }
    }
    EXPECT_EQ(std::count(owner.begin(), owner.end(), -1), 0);
    // Greedy to the least loaded shard: no shard ends more than one cell above another.
    const auto [lo, hi] = std::minmax_element(load.begin(), load.end());
    EXPECT_LE(*hi - *lo, costliest) << count << " shards";
  }
}

TEST(SweepShards, AHundredThousandCellGridPlans) {
  auto grid = parse_grid(R"([axes]
proc_time_s = { from = 1, to = 100, step = 1 }
WPNAV_SPEED = { from = 100, to = 1090, step = 10 }
memory = { from = 1, to = 10, step = 1 }
)",
                         "big.toml");
  ASSERT_TRUE(grid) << grid.error().message;
  ASSERT_EQ(grid->cell_count(), 100000U);
  std::size_t total = 0;
  for (int i = 0; i < 4; ++i) total += shard_cells(*grid, {i, 4}).size();
  EXPECT_EQ(total, 100000U);
}

TEST(SweepCell, MetricsEqualCampaignsFlownDirectly) {
  auto grid = parse_grid(kSmall, "g.toml");
  ASSERT_TRUE(grid);
  const std::size_t cell = 0;  // procT 6, WPNAV_SPEED 300, learned
  auto cache = make_cell_cache();
  auto result = run_cell(*grid, cell, *cache);
  ASSERT_TRUE(result) << result.error().message;

  // The same campaigns flown here, by the simulator's own API.
  auto setup = app::paper_setup();
  ASSERT_TRUE(app::set_setting(setup, "mission.proc_time_s", "6"));
  ASSERT_TRUE(app::set_setting(setup, "flight.params.WPNAV_SPEED", "300"));
  auto model = app::make_flight_model(setup);
  ASSERT_TRUE(model);
  auto plan = mission::paper_plan();
  auto mission = sim::MissionSetup::make(plan, **model, setup.tasks);
  ASSERT_TRUE(mission);
  auto w = world::load_world("stable", plan);
  ASSERT_TRUE(w);
  const auto world = w->extended(8);
  auto scenario = sim::find_scenario(setup.scenarios, "out");
  const double start = *sim::scenario_start_clock_s(*scenario, **mission, world);
  std::vector<double> ri, gains;
  int resets = 0;
  for (int k = 0; k < 2; ++k) {
    const auto trace = world::generate_trace(world, static_cast<std::uint64_t>(k));
    auto learned = policies::LearnedPolicy::make(setup.learning);
    auto wait = policies::make_static_policy("wait", world);
    sim::CampaignRequest request{start, k, 7, 0};
    const auto rows = sim::run_campaign(**mission, world, trace, **learned, request);
    const auto base = sim::run_campaign(**mission, world, trace, **wait, request);
    for (std::size_t d = 2; d <= 7; ++d) {
      ri.push_back(rows[d].ri_percent);
      gains.push_back(100 * (base[d].mission_time_s - rows[d].mission_time_s) /
                      base[d].mission_time_s);
      resets += rows[d].reset ? 1 : 0;
    }
  }
  std::sort(ri.begin(), ri.end());
  const double mean = std::accumulate(ri.begin(), ri.end(), 0.0) / static_cast<double>(ri.size());
  const double median = (ri[5] + ri[6]) / 2;  // 12 values
  const double gain =
      std::accumulate(gains.begin(), gains.end(), 0.0) / static_cast<double>(gains.size());
  ASSERT_EQ(result->values.size(), 5U);
  EXPECT_NEAR(result->values[0], mean, 1e-9);
  EXPECT_NEAR(result->values[1], median, 1e-9);
  EXPECT_DOUBLE_EQ(result->values[2], ri.back());
  EXPECT_NEAR(result->values[3], gain, 1e-9);
  EXPECT_DOUBLE_EQ(result->values[4], resets / 2.0);
  EXPECT_GT(gain, 0) << "the learned policy saves time over Wait";
}

// A world parameter is an axis like any setting: each cell flies the world loaded with the
// cell's value, the same campaigns as a world file that writes that value out.
TEST(SweepCell, WorldParametersAreAxesOverTheWorldsProbabilities) {
  const std::string text = R"([sweep]
traces = 1
days = 6
metrics = ["mean_ri", "worst_ri"]
heatmaps = [["world_parameters.high", "proc_time_s"]]
[axes]
proc_time_s = [6, 10]
[axes.world_parameters]
high = [0.4, 0.6, 0.8]
low = 0.2
)";
  auto grid = parse_grid(text, "g.toml");
  ASSERT_TRUE(grid) << grid.error().message;
  ASSERT_EQ(grid->axes.size(), 2U);
  EXPECT_EQ(grid->axes[1].name, "world_parameters.high");
  EXPECT_EQ(grid->axes[1].qualified, "world.parameters.high");
  EXPECT_EQ(grid->axes[1].labels, (std::vector<std::string>{"0.4", "0.6", "0.8"}));
  ASSERT_EQ(grid->cell_count(), 6U);
  auto config = grid->cell_config(5);  // procT 10, high 0.8
  ASSERT_TRUE(config);
  EXPECT_EQ(config->run.world_parameters.at("high"), 0.8);
  EXPECT_EQ(config->run.world_parameters.at("low"), 0.2);  // the fixed value

  // Cell 4 (procT 10, high 0.6, low 0.2) against a grid over a world file with those numbers.
  const auto dir = fresh_dir("world_parameters");
  fs::create_directories(dir);
  const auto file = dir / "w.toml";
  {
    std::ofstream out(file);
    out << R"(days = 31
default_probability = 0.2
[regions]
red = { pois = "21-45" }
green = { pois = "1-20, 46-50" }
[[rules]]
region = "green"
hours = "12-15"
probability = 0.6
[[rules]]
region = "red"
probability = 0.6
[[rules]]
region = "red"
hours = "12-15"
probability = 0.2
)";
  }
  auto by_file = parse_grid(fmt::format(R"([sweep]
traces = 1
days = 6
metrics = ["mean_ri", "worst_ri"]
[axes]
proc_time_s = 10
world = "{}"
)",
                                        file.string()),
                            "f.toml");
  ASSERT_TRUE(by_file) << by_file.error().message;
  auto cache = make_cell_cache();
  const auto a = run_cell(*grid, 4, *cache);
  const auto b = run_cell(*by_file, 0, *make_cell_cache());
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->values, b->values);
  // And the parameter matters: high 0.8 is another world.
  const auto c = run_cell(*grid, 5, *cache);
  ASSERT_TRUE(c);
  EXPECT_NE(c->values, a->values);
  fs::remove_all(dir);
}

TEST(SweepCell, ACellFliesTheSameAfterAnyOtherCell) {
  // The cache keeps the plan, flight timings, world and traces of the cell before: every cell
  // flown after the others equals the cell flown alone.
  auto grid = parse_grid(R"([sweep]
traces = 2
days = 6
[axes]
scenario = ["out", "in-out"]
proc_time_s = [4, 12]
WPNAV_SPEED = [300, 600]
world = ["stable", "changing"]
)",
                         "c.toml");
  ASSERT_TRUE(grid) << grid.error().message;
  auto shared = make_cell_cache();
  for (std::size_t c = grid->cell_count(); c-- > 0;) {
    auto after = run_cell(*grid, c, *shared);
    auto fresh = make_cell_cache();
    auto alone = run_cell(*grid, c, *fresh);
    ASSERT_TRUE(after && alone) << c;
    EXPECT_EQ(after->values, alone->values) << "cell " << c;
  }
}

TEST(SweepRun, MergedFilesAreTheSameForAnySplitAndThreads) {
  auto grid = parse_grid(kSmall, "g.toml");
  ASSERT_TRUE(grid);
  const auto one = fresh_dir("one");
  auto r = run_shard(*grid, one, {0, 1}, 1);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->cells, grid->cell_count());
  ASSERT_TRUE(merge(one, {false, 1}));
  const auto three = fresh_dir("three");
  std::size_t progress_calls = 0;
  for (int i = 0; i < 3; ++i) {
    auto s = run_shard(*grid, three, {i, 3}, 2, [&](std::size_t done, std::size_t total) {
      EXPECT_LE(done, total);
      ++progress_calls;
    });
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_FALSE(s->skipped);
  }
  EXPECT_EQ(progress_calls, grid->cell_count());
  // A shard missing: named, nothing written.
  fs::rename(shard_file(three, {1, 3}), three / "kept.tsv");
  auto missing = merge(three, {false, 1});
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("shard 1/3 missing"), std::string::npos)
      << missing.error().message;
  EXPECT_FALSE(fs::exists(three / "sweep.csv"));
  fs::rename(three / "kept.tsv", shard_file(three, {1, 3}));
  // A rerun skips a complete shard.
  auto again = run_shard(*grid, three, {1, 3}, 1);
  ASSERT_TRUE(again);
  EXPECT_TRUE(again->skipped);
  ASSERT_TRUE(merge(three, {false, 1}));
  EXPECT_EQ(read(one / "sweep.csv"), read(three / "sweep.csv"));
  EXPECT_EQ(read(one / "sweep.json"), read(three / "sweep.json"));
  const auto csv = read(one / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(grid->cell_count() + 1));
}

TEST(SweepFigures, MarginalMeansOfTheFigureMetric) {
  auto grid =
      parse_grid(std::string(kSmall).replace(
                     kSmall.find("baseline"), 0,
                     "heatmaps = [[\"policy\", \"proc_time_s\"]]\nfigure_metric = \"gain\"\n"),
                 "g.toml");
  ASSERT_TRUE(grid) << grid.error().message;
  // Values made up per cell: the figures only average them.
  std::vector<std::vector<double>> values(grid->cell_count());
  for (std::size_t c = 0; c < values.size(); ++c)
    values[c] = {0, 0, 0, static_cast<double>(c * c % 7) + 0.25 * static_cast<double>(c), 0};
  const auto figures = sweep_figures(*grid, values);
  ASSERT_EQ(figures.size(), 1U + 3U);  // the heatmap, a line per axis
  EXPECT_EQ(figures[0].name, "heatmap_policy_proc_time_s");
  EXPECT_EQ(figures[1].name, "line_proc_time_s");
  // The heatmap's cell (policy go = 1, procT 10 = 1): the mean over WPNAV_SPEED's 3 values of
  // cells c = proc * 6 + speed * 2 + policy.
  double sum = 0;
  for (int speed = 0; speed < 3; ++speed)
    sum += values[static_cast<std::size_t>(6 + speed * 2 + 1)][3];
  const std::string want = fmt::format("1 1 {:.6f}\n", sum / 3);
  EXPECT_NE(figures[0].dat.find(want), std::string::npos) << figures[0].dat;
  // The WPNAV_SPEED line at 400 (index 1): mean, least and largest over 4 cells.
  std::vector<double> at;
  for (int proc = 0; proc < 2; ++proc)
    for (int policy = 0; policy < 2; ++policy)
      at.push_back(values[static_cast<std::size_t>(proc * 6 + 2 + policy)][3]);
  const std::string line =
      fmt::format("1 {:.6f} {:.6f} {:.6f}\n", std::accumulate(at.begin(), at.end(), 0.0) / 4,
                  *std::min_element(at.begin(), at.end()), *std::max_element(at.begin(), at.end()));
  EXPECT_NE(figures[2].dat.find(line), std::string::npos) << figures[2].dat;
  EXPECT_EQ(figures[0].script.find("heatmap_policy_proc_time_s.png"), std::string::npos);
  EXPECT_NE(figures[0].script.find("heatmap_policy_proc_time_s.svg"), std::string::npos);
  const auto with_png = sweep_figures(*grid, values, true);
  EXPECT_NE(with_png[0].script.find("heatmap_policy_proc_time_s.png"), std::string::npos);
  EXPECT_NE(with_png[0].script.find("heatmap_policy_proc_time_s.svg"), std::string::npos);
}

TEST(SweepRun, AShardCutShortOrOfAnotherGridDoesNotCount) {
  auto grid = parse_grid(kSmall, "g.toml");
  ASSERT_TRUE(grid);
  const auto dir = fresh_dir("cut");
  ASSERT_TRUE(run_shard(*grid, dir, {0, 2}, 1));
  const auto file = shard_file(dir, {0, 2});
  const std::string whole = read(file);
  EXPECT_TRUE(check_shard(*grid, file, {0, 2}));
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << whole.substr(0, whole.rfind("end\t"));  // what a kill could leave, had it been renamed
  }
  EXPECT_FALSE(check_shard(*grid, file, {0, 2}));
  auto rerun = run_shard(*grid, dir, {0, 2}, 1);
  ASSERT_TRUE(rerun);
  EXPECT_FALSE(rerun->skipped);
  EXPECT_EQ(read(file), whole);
  // Another grid in the same folder is refused.
  auto other = parse_grid(kSmall + "memory = [4, 8]\n", "h.toml");
  ASSERT_TRUE(other) << other.error().message;
  auto refused = run_shard(*other, dir, {1, 2}, 1);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("another grid"), std::string::npos);
}

}  // namespace
}  // namespace staygo::sweep
