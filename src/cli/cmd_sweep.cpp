// staygo sweep: a grid of setups, sharded over processes or cluster tasks, merged exactly.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <thread>

#include "cli/checks.hpp"
#include "cli/command.hpp"
#include "sweep/sweep.hpp"

namespace staygo::cli {
namespace {

struct SweepOptions {
  std::string grid_file;
  std::string out_dir;
  std::string shard;
  int jobs = 0;  // 0: every core
  bool quiet = false;
  bool no_figures = false;
  bool png = false;
  std::string merge_dir;
};

int failure(const Error& error) {
  return error.code == ErrorCode::invalid_input ? input_error(error.message)
                                                : output_error(error.message);
}

// A bar on a terminal; otherwise a line at every 10 % (Slurm and parallel logs).
class Progress {
 public:
  Progress(std::string label, bool quiet)
      : label_(std::move(label)), quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {}
  void operator()(std::size_t done, std::size_t total) {
    if (quiet_ || total == 0) return;
    const int tenth = static_cast<int>(done * 10 / total);
    if (tty_) {
      const int width = 30;
      const auto filled = static_cast<int>(done * width / total);
      fmt::print(stderr, "\r{} [{}{}] {:3}% {}/{} cells", label_, std::string(filled, '#'),
                 std::string(width - filled, ' '), done * 100 / total, done, total);
      if (done == total) fmt::print(stderr, "\n");
    } else if (tenth > last_tenth_) {
      fmt::print(stderr, "{}: {}% ({} of {} cells)\n", label_, tenth * 10, done, total);
    }
    last_tenth_ = std::max(last_tenth_, tenth);
  }

 private:
  std::string label_;
  bool quiet_;
  bool tty_;
  int last_tenth_ = 0;
};

int run_sweep(const SweepOptions& o) {
  if (o.grid_file.empty())
    return input_error("sweep: give a grid file (staygo sweep GRID.toml --out DIR)");
  if (o.out_dir.empty()) return input_error("--out: give the results' folder");
  auto grid = sweep::load_grid(o.grid_file);
  if (!grid) return input_error(grid.error().message);
  sweep::ShardId shard;
  const bool sharded = !o.shard.empty();
  if (o.shard == "auto") {
    auto s = sweep::shard_from_environment([](const char* name) { return std::getenv(name); });
    if (!s) return input_error("--shard " + s.error().message);
    shard = *s;
  } else if (sharded) {
    auto s = sweep::parse_shard(o.shard);
    if (!s) return input_error("--shard: " + s.error().message);
    shard = *s;
  }
  const int jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  const std::string label = fmt::format("staygo sweep: shard {}/{}", shard.index, shard.count);
  Progress progress(label, o.quiet);
  auto run = sweep::run_shard(*grid, o.out_dir, shard, jobs,
                              [&](std::size_t done, std::size_t total) { progress(done, total); });
  if (!run) return failure(run.error());
  if (!o.quiet) {
    if (run->stale_temporaries_removed > 0)
      fmt::print("{}: removed {} temporar{} left by a killed run of this shard\n", label,
                 run->stale_temporaries_removed, run->stale_temporaries_removed == 1 ? "y" : "ies");
    if (run->skipped)
      fmt::print("{}: already complete for this grid ({} cells): skipped\n", label, run->cells);
    else
      fmt::print("{}: {} of {} cells in {:.3f} s ({:.3f} s in campaigns, {} jobs)\n", label,
                 run->cells, grid->cell_count(), run->wall_s, run->campaign_s, jobs);
  }
  if (sharded) return 0;
  auto written = sweep::merge(o.out_dir, {!o.no_figures, o.png, jobs});
  if (!written) return failure(written.error());
  if (!o.quiet) {
    fmt::print("wrote:\n");
    for (const auto& f : *written) fmt::print("  {}\n", f);
  }
  return 0;
}

int run_merge(const SweepOptions& o) {
  const int jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  auto written = sweep::merge(o.merge_dir, {!o.no_figures, o.png, jobs});
  if (!written) return failure(written.error());
  if (!o.quiet) {
    fmt::print("wrote:\n");
    for (const auto& f : *written) fmt::print("  {}\n", f);
  }
  return 0;
}

const Registration registration{
    "sweep",
    "A grid of setups (any setting: task times, WPNAV_SPEED, plan, world, policy, memory, ...), "
    "run in shards (Slurm arrays, GNU parallel) and merged: sweep.csv, sweep.json",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<SweepOptions>();
      app.add_option("grid", o->grid_file, "The grid file (TOML; format: src/sweep/README.md)");
      app.add_option("--out", o->out_dir, "The results' folder (shards/, grid.toml, sweep.csv)");
      app.add_option("--shard", o->shard,
                     "Run only shard I of N (I/N, 0 <= I < N), or auto: from SLURM_ARRAY_TASK_ID "
                     "and SLURM_ARRAY_TASK_COUNT (or _MIN/_MAX); without it, every cell, then "
                     "merge");
      app.add_option("--jobs", o->jobs, "Worker threads (default: every core)")
          ->check(whole_number(1, 1024));
      app.add_flag("--quiet", o->quiet, "No progress and no summary");
      auto* no_figures =
          app.add_flag("--no-figures", o->no_figures,
                       "Unsharded: merge into sweep.csv and sweep.json only (no gnuplot)");
      app.add_flag("--png", o->png,
                   "Also draw each figure as a PNG (the SVG is always drawn; a PNG costs about ten "
                   "times its CPU)")
          ->excludes(no_figures);
      auto* merge = app.add_subcommand(
          "merge",
          "Check that every shard in DIR is complete and write sweep.csv, sweep.json and the "
          "figures (a heatmap per pair of the grid's heatmaps, a line plot per axis)");
      merge->add_option("dir", o->merge_dir, "The results' folder")->required();
      merge->add_flag("--quiet", o->quiet, "Print nothing");
      auto* merge_no_figures = merge->add_flag("--no-figures", o->no_figures,
                                               "sweep.csv and sweep.json only (no gnuplot)");
      merge
          ->add_flag("--png", o->png,
                     "Also draw each figure as a PNG (the SVG is always drawn; a PNG costs about "
                     "ten times its CPU)")
          ->excludes(merge_no_figures);
      merge->add_option("--jobs", o->jobs, "gnuplot processes at once (default: every core)")
          ->check(whole_number(1, 1024));
      return [o, merge] { return merge->parsed() ? run_merge(*o) : run_sweep(*o); };
    },
    12};

}  // namespace
}  // namespace staygo::cli
