// staygo reproduce: the paper's evaluation (E1-E5, V1, V2) in one command.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <thread>

#include "app/setup.hpp"
#include "cli/checks.hpp"
#include "cli/command.hpp"
#include "cli/settings_options.hpp"
#include "experiments/reproduce.hpp"
#include "report/report.hpp"
#include "report/summary.hpp"

namespace staygo::cli {
namespace {

struct ReproduceOptions {
  std::string out_dir = "results";
  std::optional<std::string> traces;  // experiments.traces over the setup's
  int jobs = 0;                       // 0: every core
  std::vector<std::string> only;
  bool quiet = false;
  bool no_figures = false;
  bool png = false;
  std::string setup_file;
  std::string plan;
  std::string world;
  std::string changing_world;
  std::string params_file;
  std::string calibration_file;
};

// A one-line progress bar with counts and ETA, redrawn in place on a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled)
      : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}
  void update(const experiments::Progress& p) {
    if (!enabled_ || p.total == 0) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double fraction = static_cast<double>(p.done) / static_cast<double>(p.total);
    const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    fmt::print(stderr, "\r{:<3} [{}{}] {}/{} campaigns  {:.1f} s  ETA {:.1f} s ", p.experiment,
               std::string(static_cast<std::size_t>(filled), '#'),
               std::string(static_cast<std::size_t>(width - filled), '.'), p.done, p.total, elapsed,
               eta);
    drawn_ = true;
  }
  void finish() {
    if (drawn_) fmt::print(stderr, "\n");
  }

 private:
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

int run_reproduce(const ReproduceOptions& o) {
  experiments::ReproduceRequest request;
  if (o.setup_file.empty()) {
    request.setup = app::paper_setup();
  } else {
    std::ifstream in(o.setup_file);
    if (!in) return input_error(fmt::format("{}: cannot open the setup file", o.setup_file));
    auto parsed = app::parse_setup_toml(in, o.setup_file);
    if (!parsed) return input_error(parsed.error().message);
    request.setup = *parsed;
  }
  if (o.traces) {
    const auto& experiments_section = *app::setup_section("experiments");
    if (auto ok = experiments_section.set(request.setup, "traces", settings::Value(*o.traces)); !ok)
      return input_error("--traces: " + ok.error().message);
  }
  request.traces = request.setup.traces;
  request.jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  for (const auto& id : o.only) request.only.insert(id);
  request.plan_override = o.plan;
  request.world_override = o.world;
  request.changing_override = o.changing_world;
  request.params_file = o.params_file;
  request.calibration_file = o.calibration_file;
  ProgressBar bar(!o.quiet && isatty(STDERR_FILENO));
  // Without a bar, no progress reports: the reporting thread only polls (every 50 ms), and its
  // last poll would keep the finished simulation waiting.
  if (!o.quiet && isatty(STDERR_FILENO))
    request.on_progress = [&](const experiments::Progress& p) { bar.update(p); };
  // Each experiment's figure is drawn and its CSV written as soon as its runs are flown, beside
  // the others.
  report::ReportWriter writer({o.out_dir, !o.no_figures, o.png});
  request.on_experiment_flown = [&](const experiments::Reproduction& partial, std::size_t e) {
    writer.experiment_flown(partial, e);
  };
  auto result = experiments::reproduce(request);
  bar.finish();
  if (!result) return input_error(result.error().message);
  const auto summary = report::summarize(*result);
  auto written = writer.finish(*result, summary);
  if (!written) {
    fmt::print(stderr, "staygo: {}\n", written.error().message);
    return 1;
  }
  if (!o.quiet) {
    fmt::print("staygo reproduce: {} missions simulated in {:.3f} s ({:.0f} missions/s, {} jobs)\n",
               result->missions_flown, result->wall_s,
               static_cast<double>(result->missions_flown) / std::max(result->wall_s, 1e-9),
               request.jobs);
    if (summary.contains("ri_tree_by_memory")) {
      fmt::print("  RI tree by memory H (days 1-30): {}   paper: 8:1.8 12:0.7 16:0.7 20:0.6\n",
                 summary["ri_tree_by_memory"].dump());
    }
    if (summary.contains("fpr"))
      fmt::print("  FPR: {}   paper: reset1 0.1, reset2 3.1\n", summary["fpr"].dump());
    if (summary.contains("gain_vs")) {
      for (const std::string b : {"wait", "go", "random"}) {
        const auto& g = summary["gain_vs"][b];
        fmt::print("  learned vs {:<6}: up to {:.1f} % ({:.1f} min), {} procT {} s\n", b,
                   g["percent"].get<double>(), g["minutes"].get<double>(),
                   g["scenario"].get<std::string>(), g["proc_time_s"].get<double>());
      }
    }
    fmt::print("wrote:\n");
    for (const auto& f : *written) fmt::print("  {}\n", f);
  }
  return 0;
}

const Registration registration{
    "reproduce", "Reproduce the paper's evaluation: E1-E5 and V1/V2, CSV, JSON, figures, report",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<ReproduceOptions>();
      app.add_option("--out", o->out_dir, "Output folder")->capture_default_str();
      add_setting_override(app, *app::setup_section("experiments"), "traces", o->traces);
      app.add_option("--jobs", o->jobs, "Worker threads (default: every core)")
          ->check(whole_number(1, 1024));
      app.add_option("--only", o->only, "Only these experiments, e.g. E1,E3")->delimiter(',');
      app.add_flag("--quiet", o->quiet, "Print nothing (no progress bar, no summary)");
      auto* no_figures = app.add_flag("--no-figures", o->no_figures,
                                      "CSV and JSON only: skip gnuplot and the report");
      app.add_flag("--png", o->png,
                   "Also draw each figure as a PNG (the SVG is always drawn; a PNG costs about ten "
                   "times its CPU)")
          ->excludes(no_figures);
      app.add_option("--setup", o->setup_file, "A setup TOML in the shape of config/paper.toml");
      app.add_option("--plan", o->plan, "Your mission plan instead of the paper's");
      app.add_option("--world", o->world, "Your world (TOML) instead of the stable world");
      app.add_option("--changing-world", o->changing_world, "Your changing world (TOML) for E2/E4");
      app.add_option("--params", o->params_file, "ArduPilot parameter file over the setup's");
      app.add_option("--calibration", o->calibration_file,
                     "Calibration table CSV instead of the model");
      return [o] { return run_reproduce(*o); };
    },
    10};

}  // namespace
}  // namespace staygo::cli
