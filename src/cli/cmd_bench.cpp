// staygo bench: the decision benchmark, every built-in world x scenario x policy in one command.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fstream>
#include <thread>

#include "app/setup.hpp"
#include "benchmark/benchmark.hpp"
#include "benchmark/output.hpp"
#include "benchmark/speed_choice.hpp"
#include "cli/checks.hpp"
#include "cli/command.hpp"
#include "core/limits.hpp"

namespace staygo::cli {
namespace {

struct BenchOptions {
  std::string out_dir = "bench";
  std::vector<std::string> worlds;
  std::vector<std::string> policies;
  std::vector<std::string> external;  // NAME=FILE.csv
  int traces = 20;
  int days = 61;
  int jobs = 0;  // 0: every core
  bool quiet = false;
  bool no_figures = false;
  bool png = false;
  bool speed_choice = false;
  std::string setup_file;
  std::string plan;
  std::string params_file;
  std::string calibration_file;
  std::string command;
};

int run_bench(const BenchOptions& o) {
  benchmark::BenchRequest request;
  if (o.setup_file.empty()) {
    request.setup = app::paper_setup();
  } else {
    std::ifstream in(o.setup_file);
    if (!in) return input_error(fmt::format("{}: cannot open the setup file", o.setup_file));
    auto parsed = app::parse_setup_toml(in, o.setup_file);
    if (!parsed) return input_error(parsed.error().message);
    request.setup = *parsed;
  }
  if (!o.plan.empty()) request.setup.plan = o.plan;
  if (!o.params_file.empty()) request.params_file = o.params_file;
  if (!o.calibration_file.empty()) request.setup.calibration_file = o.calibration_file;
  request.worlds = o.worlds;
  request.policies = o.policies;
  for (const auto& spec : o.external) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
      return input_error(fmt::format("--external: '{}' is not NAME=FILE.csv", spec));
    request.external.push_back({spec.substr(0, eq), spec.substr(eq + 1)});
  }
  request.traces = o.traces;
  request.days = o.days;
  request.jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  auto result = benchmark::run_benchmark(request);
  if (!result) return input_error(result.error().message);
  auto written =
      benchmark::write_bench(*result, {o.out_dir, !o.no_figures, o.png, o.command, request.jobs});
  if (!written) {
    fmt::print(stderr, "staygo: {}\n", written.error().message);
    return 1;
  }
  if (o.speed_choice) {
    // The third decision, measured with the oracle (benchmark/speed_choice.hpp): a CSV, and a
    // table appended to the report (or a file of its own without figures).
    benchmark::SpeedChoiceRequest speeds;
    speeds.setup = request.setup;
    speeds.worlds = o.worlds;
    speeds.traces = std::min(o.traces, 5);
    speeds.days = o.days;
    auto rows = benchmark::speed_choice(speeds);
    if (!rows) return input_error(rows.error().message);
    const std::string csv = o.out_dir + "/speed_choice.csv";
    const std::string md = o.out_dir + (o.no_figures ? "/speed_choice.md" : "/report.md");
    std::ofstream csv_out(csv, std::ios::binary);
    csv_out << benchmark::speed_choice_csv(*rows);
    std::ofstream md_out(md, std::ios::binary | std::ios::app);
    md_out << fmt::format(
        "\n## The speed of going\n\nGo at a slower speed v until the result is in, then on "
        "or back at WPNAV_SPEED, against the binary wait/go, both with the true p (the oracle), "
        "on the binary oracle's missions ({} traces, days 1-{}; v in steps of {:g} m/s; "
        "src/benchmark/README.md):\n\n{}",
        speeds.traces, speeds.days - 1, speeds.speed_step_mps,
        benchmark::speed_choice_markdown(*rows));
    csv_out.close();
    md_out.close();
    if (!csv_out || !md_out) {
      fmt::print(stderr, "staygo: cannot write {} or {}\n", csv, md);
      return 1;
    }
    written->push_back(csv);
    if (o.no_figures) written->push_back(md);
  }
  if (!o.quiet) {
    fmt::print(
        "staygo bench: {} worlds x {} scenarios x {} policies x {} traces x {} days: {} "
        "missions in {:.3f} s ({} jobs)\n",
        result->worlds.size(), result->scenarios.size(), result->policies.size(), result->traces,
        result->days, result->missions_flown, result->wall_s, request.jobs);
    fmt::print("wrote:\n");
    for (const auto& f : *written) fmt::print("  {}\n", f);
  }
  return 0;
}

const Registration registration{
    "bench",
    "The decision benchmark: every world x scenario x policy, median and worst case against "
    "the oracle (CSV, JSON, figures, ranking)",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<BenchOptions>();
      app.add_option("--out", o->out_dir, "Output folder")->capture_default_str();
      app.add_option("--worlds", o->worlds,
                     "Worlds, built-in names or TOML files (default: every built-in world)")
          ->delimiter(',');
      app.add_option("--policies", o->policies,
                     "Policies (default: every registered policy but the oracle)")
          ->delimiter(',');
      app.add_option("--external", o->external,
                     "NAME=FILE.csv: a policy flown elsewhere (e.g. python/examples/dqn.py), its "
                     "mission times per world,scenario,trace,day scored against the oracle and "
                     "ranked with the rest (repeatable)");
      app.add_option("--traces", o->traces, "Number of traces")
          ->capture_default_str()
          ->check(whole_number(1, 100000));
      app.add_option("--days", o->days, "Days flown, 0..days-1 (a shorter world holds its last)")
          ->capture_default_str()
          ->check(whole_number(2, limits::kMaxDays));
      app.add_option("--jobs", o->jobs, "Worker threads (default: every core)")
          ->check(whole_number(1, 1024));
      app.add_flag("--quiet", o->quiet, "Print nothing");
      auto* no_figures = app.add_flag("--no-figures", o->no_figures,
                                      "bench.csv and bench.json only: no gnuplot, no report");
      app.add_flag("--png", o->png,
                   "Also draw each figure as a PNG (the SVG is always drawn; a PNG costs about ten "
                   "times its CPU)")
          ->excludes(no_figures);
      app.add_flag("--speed-choice", o->speed_choice,
                   "Also measure, with the oracle, what choosing a slower speed of going gains "
                   "over wait/go (procT 2-14 s, both profiles): speed_choice.csv and a table in "
                   "the report (speed_choice.md with --no-figures)");
      app.add_option("--setup", o->setup_file, "A setup TOML in the shape of config/paper.toml");
      app.add_option("--plan", o->plan, "Your mission plan instead of the setup's");
      app.add_option("--params", o->params_file, "ArduPilot parameter file over the setup's");
      app.add_option("--calibration", o->calibration_file,
                     "Calibration table CSV instead of the model");
      app.final_callback([o, &app] {
        // The command line for the report, as the user could type it again; without --jobs and
        // --quiet, which change nothing written, so the report is the same for any --jobs.
        std::string line = "staygo bench";
        for (const auto* opt : app.get_options()) {
          const auto name = opt->get_name();
          if (opt->count() == 0 || name == "--help" || name == "--jobs" || name == "--quiet")
            continue;
          const auto results = opt->results();
          line += fmt::format(" {}", name);
          if (opt->get_type_size() != 0) line += fmt::format(" {}", fmt::join(results, ","));
        }
        o->command = line;
      });
      return [o] { return run_bench(*o); };
    },
    11};

}  // namespace
}  // namespace staygo::cli
