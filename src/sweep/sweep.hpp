#pragma once
// Sweeps at scale (staygo sweep): a grid file names axes over any declared setting of the setup
// (core/settings.hpp: the mission's task times, the ArduPilot parameters, the plan, the
// learner, the policy and its settings, the world, the scenario), the traces and days each cell
// flies and the metrics kept. The cells are split into N shards balanced by estimated cost
// (plan_shards), each shard runs on its own (a Slurm array task, a GNU parallel job) into one
// result file written atomically (run_shard), and merge() joins the shards into sweep.csv and
// sweep.json, the same bytes whatever N and the threads. Format and maths: src/sweep/README.md.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/setup.hpp"
#include "core/expected.hpp"
#include "core/settings.hpp"
#include "policies/policy_settings.hpp"
#include "world/world.hpp"

namespace staygo::sweep {

// What a campaign flies besides the setup and the policy: the world and the scenario (the
// "run" settings of a grid, declared in run_settings()).
struct RunSettings {
  std::string world = "stable";  // a built-in world or a TOML world file
  std::string scenario = "out";  // one of the setup's scenarios
  // Parameters the world file declares (src/world/README.md, "Parameters"), set over its
  // defaults: the grid's [axes.world_parameters].
  world::WorldParameterValues world_parameters;
};
const settings::Schema<RunSettings>& run_settings();

// Everything one cell flies: the paper setup with the grid's values set by name.
struct CellConfig {
  app::SetupConfig setup = app::paper_setup();
  policies::PolicySettings policy;  // its learner is setup.learning when flown
  RunSettings run;
  CellConfig() { policy.policy = policies::PolicyKind::learned; }  // a sweep's default
};

// The qualified name of a world parameter's axis is this prefix and the parameter's name;
// the grid writes it under [axes.world_parameters] and names it "world_parameters.high".
inline constexpr std::string_view kWorldParameterPrefix = "world.parameters.";

enum class Metric { mean_ri, median_ri, p95_ri, worst_ri, gain, resets };
std::string_view to_string(Metric metric);
// The metric names a grid may list, in this order.
const std::vector<std::string>& metric_names();

struct Axis {
  std::string name;  // as written in the grid: "proc_time_s", "WPNAV_SPEED", "policy"
  // "mission.proc_time_s", "flight.params.WPNAV_SPEED", "run.world",
  // "world.parameters.high" (kWorldParameterPrefix + a parameter the world file declares)
  std::string qualified;
  std::vector<settings::Value> values;  // each checked against the setting's declaration
  std::vector<std::string> labels;      // each value as the setting writes it ("12", "inf")
  std::string where;                    // "grid.toml:7" (for the messages)
};

struct Grid {
  std::string source;        // the file name as given
  std::string text;          // its bytes (a sweep copies them beside its results)
  std::uint64_t hash = 0;    // FNV-1a of the text: shards of one grid carry the same hash
  CellConfig base;           // the paper setup with the grid's fixed values
  int traces = 1;            // per cell: traces 0..traces-1 (trace k from seed k)
  int days = 31;             // days 0..days-1 flown per trace
  int first_metric_day = 1;  // the metrics pool days first..last
  int last_metric_day = 30;
  std::vector<Metric> metrics;
  std::optional<policies::PolicyKind> baseline;  // for the gain metric
  std::vector<Axis> axes;  // only axes of two values or more: fixed values are in `base`
  // Dimensions of the product, in file order: each a group of axes of the same length moving
  // together (one axis, or a zip group). The last dimension varies fastest.
  std::vector<std::vector<std::size_t>> dimensions;
  std::vector<std::pair<std::size_t, std::size_t>> heatmaps;  // pairs of axis indices
  Metric figure_metric = Metric::mean_ri;
  // For the cost estimate: the POIs of each plan value (or of the base plan alone).
  std::vector<std::size_t> plan_pois;

  std::size_t cell_count() const;
  // The index of the axis over `qualified` ("mission.plan"), or nullopt.
  std::optional<std::size_t> axis_index(std::string_view qualified) const;
  // The value index of each axis for `cell` (0..cell_count()-1).
  std::vector<std::size_t> value_indices(std::size_t cell) const;
  // The cell's configuration: `base` with the cell's axis values set.
  Expected<CellConfig> cell_config(std::size_t cell) const;
};

// Reads a grid; every name and value is checked through the settings' declarations and every
// file a value names (plan, world, calibration) is loaded once, so a bad grid is refused
// before any work: "grid.toml:7: axes.proc_time_s: -1 is outside [0, 86400] s".
Expected<Grid> parse_grid(std::string_view text, const std::string& source);
Expected<Grid> load_grid(const std::filesystem::path& file);

// ---- shards ------------------------------------------------------------------------------

struct ShardId {
  int index = 0;  // 0..count-1
  int count = 1;
};
// "I/N" with 0 <= I < N.
Expected<ShardId> parse_shard(std::string_view text);
// From a Slurm array task's environment: I = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN (0
// when MIN is not set), N = SLURM_ARRAY_TASK_COUNT or MAX - MIN + 1. `getenv` is the lookup.
Expected<ShardId> shard_from_environment(const std::function<const char*(const char*)>& getenv);

// The estimated cost of a cell, in static-policy missions (README: "Cost balance").
double estimated_cost(const Grid& grid, std::size_t cell);
// The cells of `shard`, ascending: a deterministic longest-processing-time split of every
// cell's estimated cost over `shard.count` shards.
std::vector<std::size_t> shard_cells(const Grid& grid, ShardId shard);

// ---- running -----------------------------------------------------------------------------

struct CellResult {
  std::size_t cell = 0;
  std::vector<double> values;  // one per grid.metrics
  double campaign_s = 0;       // CPU-side time spent in the campaigns (for the overhead)
};

// Flies one cell: `traces` campaigns of `days` days (and the baseline's when the gain is
// asked), each mission against the oracle. Reuses the flight timings, world and traces of the
// previous cell in `cache` when the cell's values for them are the same.
struct CellCache;
struct CellCacheDeleter {
  void operator()(CellCache* cache) const;
};
std::unique_ptr<CellCache, CellCacheDeleter> make_cell_cache();
Expected<CellResult> run_cell(const Grid& grid, std::size_t cell, CellCache& cache);

// DIR/shards/shard-I-of-N.tsv
std::filesystem::path shard_file(const std::filesystem::path& dir, ShardId shard);

struct ShardRun {
  std::size_t cells = 0;
  bool skipped = false;  // already complete for this grid
  double campaign_s = 0;
  double wall_s = 0;
  std::size_t stale_temporaries_removed = 0;  // left by killed runs of this shard on this host
};
// Runs the cells of `shard` on `jobs` threads into DIR/shards/shard-I-of-N.tsv (a manifest
// line, a line per cell, an end line; written to a temporary and renamed when complete) and
// copies the grid to DIR/grid.toml. A shard already complete for the same grid is skipped.
// First removes the temporaries of this shard's file left by dead processes of this host
// (remove_stale_temporaries), whether the shard then runs or is skipped.
// `progress(done, total)` is called as cells complete, from one thread at a time.
Expected<ShardRun> run_shard(const Grid& grid, const std::filesystem::path& dir, ShardId shard,
                             int jobs,
                             const std::function<void(std::size_t, std::size_t)>& progress = {});

// Whether `file` is a complete shard of `grid` (its manifest's hash, shard and cell count,
// every cell and the end line).
Status check_shard(const Grid& grid, const std::filesystem::path& file, ShardId shard);

// ---- merging -----------------------------------------------------------------------------

// One gnuplot figure: its data file, its script (reading NAME.dat, writing NAME.svg, and
// NAME.png when `png`, in its folder) and a caption.
struct SweepFigure {
  std::string name;
  std::string caption;
  std::string dat;
  std::string script;
};
// A heatmap per pair of grid.heatmaps and a line plot per axis, of grid.figure_metric averaged
// over the other axes; `values[cell]` holds the cell's metrics in grid.metrics order.
std::vector<SweepFigure> sweep_figures(const Grid& grid,
                                       const std::vector<std::vector<double>>& values,
                                       bool png = false);

struct MergeOptions {
  bool figures = true;  // off: sweep.csv and sweep.json only (no gnuplot)
  bool png = false;     // on: each figure also as a PNG (report::image_extensions)
  int jobs = 1;         // gnuplot processes at once
};

// Reads DIR/grid.toml and every shard of it in DIR/shards, checks that all N are present and
// complete (the error names the missing ones), and writes DIR/sweep.csv, DIR/sweep.json and
// DIR/figures (each figure's .dat, .gp, .svg, and .png with options.png). Returns the files
// written.
Expected<std::vector<std::string>> merge(const std::filesystem::path& dir,
                                         const MergeOptions& options = {});

// The staygo version written in each manifest.
std::string_view version();

}  // namespace staygo::sweep
