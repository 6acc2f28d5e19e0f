#include "benchmark/output.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "policies/registry.hpp"
#include "report/report.hpp"

namespace staygo::benchmark {

namespace {

namespace fs = std::filesystem;

// One colour per policy, the same in every figure (the paper's benchmark colours where they
// exist; the learned policy red as in the reproduction's figures).
std::string policy_colour(const std::string& policy, std::size_t index) {
  static const std::map<std::string, std::string> fixed = {
      {"wait", "#00008b"},    {"go", "#228b22"},         {"random", "#b8860b"},
      {"learned", "#d62728"}, {"perceptron", "#9467bd"}, {"adaptive", "#ff7f0e"},
  };
  if (auto it = fixed.find(policy); it != fixed.end()) return it->second;
  static const std::vector<std::string> spare = {"#1b9e77", "#17becf", "#e7298a",
                                                 "#66a61e", "#a6761d", "#666666"};
  return spare[index % spare.size()];
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.6f}", v) : "NaN"; }

// Rounded for JSON, so the file does not depend on the last bits of a sum's order (it does
// not anyway: every sum runs in a fixed order), and reads well.
double r6(double v) { return std::isfinite(v) ? std::round(v * 1e6) / 1e6 : v; }

nlohmann::json metrics_json(const CellMetrics& m, bool with_curve) {
  nlohmann::json j;
  j["missions"] = m.missions;
  j["ri_percent"] = {{"mean", r6(m.mean_ri_percent)},
                     {"median", r6(m.median_ri_percent)},
                     {"p95", r6(m.p95_ri_percent)},
                     {"max", r6(m.max_ri_percent)}};
  j["mission_time_min"] = {{"median", r6(m.median_time_min)}, {"max", r6(m.max_time_min)}};
  if (with_curve) {
    auto curve = nlohmann::json::array();
    for (std::size_t d = 1; d < m.mean_ri_by_day.size(); ++d)
      curve.push_back(r6(m.mean_ri_by_day[d]));
    j["mean_ri_percent_by_day"] = curve;  // days 1..days-1
  }
  return j;
}

std::vector<const BenchCell*> world_policy_cells(const BenchResult& r, std::size_t w,
                                                 std::size_t p) {
  std::vector<const BenchCell*> cells;
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) cells.push_back(&r.cell(w, s, p));
  return cells;
}

// How a panel draws its series: lines over a continuous x (days), or a dot per series at each
// category (worlds), the series side by side within the category and nothing drawn between
// categories (a line between two worlds would mean nothing).
enum class Marks { lines, dots };

// The panel layout of the reproduction's figures: panels side by side above one legend strip.
// Column 1 of the data is x (the category's index with Marks::dots), column k + 2 series k.
std::string panels_script(const std::string& name, const std::vector<std::string>& titles,
                          const std::vector<std::string>& series_titles,
                          const std::vector<std::string>& colours, const std::string& xlabel,
                          const std::string& ylabel, const std::string& x_setup,
                          const std::vector<std::pair<double, double>>& yranges, Marks marks,
                          const std::string& extra, bool png) {
  const double strip = 0.11;
  const std::size_t panels = std::max<std::size_t>(1, titles.size());
  const std::string style =
      marks == Marks::dots ? "with points pt 7 ps 1.3" : "with linespoints lw 2 pt 7 ps 0.6";
  // Dots: series k at x + its offset, the series spread over 0.6 of the category's width.
  const auto x_of = [&](std::size_t k) {
    if (marks == Marks::lines || series_titles.size() < 2) return std::string("1");
    const double step = 0.6 / static_cast<double>(series_titles.size() - 1);
    return fmt::format(
        "($1{:+.4f})",
        (static_cast<double>(k) - 0.5 * static_cast<double>(series_titles.size() - 1)) * step);
  };
  std::string body = "set multiplot\nunset key\n";
  body += "set grid xtics ytics lc rgb '#b8b8b8' lw 1 dt 3\n";
  body += fmt::format("set xlabel {}\nset ylabel {}\n", quoted(xlabel), quoted(ylabel));
  body += x_setup + extra;
  for (std::size_t s = 0; s < titles.size(); ++s) {
    body += fmt::format("set origin {:.4f},{:.4f}\nset size {:.4f},{:.4f}\n",
                        static_cast<double>(s) / static_cast<double>(panels), strip,
                        1.0 / static_cast<double>(panels), 1.0 - strip);
    body += fmt::format("set title {}\nset yrange [{:.4f}:{:.4f}]\n", quoted(titles[s]),
                        yranges[s].first, yranges[s].second);
    body += "plot ";
    for (std::size_t k = 0; k < series_titles.size(); ++k) {
      body +=
          fmt::format("{}{} index {} using {}:{} {} lc rgb '{}' notitle", k ? ", \\\n     " : "",
                      quoted(name + ".dat"), s, x_of(k), k + 2, style, colours[k]);
    }
    body += "\n";
  }
  body += fmt::format(
      "set origin 0,0\nset size 1,{:.4f}\nunset title\nunset xlabel\nunset ylabel\nunset border\n"
      "unset tics\nunset grid\nunset arrow\nset xrange [0:1]\nset yrange [0:1]\n"
      "set key center center horizontal maxrows 1 Left reverse width 2 samplen 3 font ',11'\n"
      "plot ",
      strip);
  for (std::size_t k = 0; k < series_titles.size(); ++k) {
    body += fmt::format("{}NaN {} lc rgb '{}' title {}", k ? ", \\\n     " : "", style, colours[k],
                        quoted(series_titles[k]));
  }
  body += "\nunset multiplot\n";
  return report::figure_images_script(
      fmt::format("# {}\n# Written by staygo bench; restyle and run `gnuplot {}.gp` in this "
                  "folder.\n",
                  name, name),
      "size 1500,500 noenhanced font 'Sans,12'", name, body, png);
}

std::pair<double, double> range_from_zero(const std::vector<double>& values) {
  double lo = 0, hi = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  hi = hi > 0 ? hi * 1.08 : 1.0;
  lo = lo - 0.03 * (hi - lo);
  return {lo, hi};
}

using report::write_file;

using report::run_gnuplot;

// Policies of one world ranked by their mean per-mission RI over every scenario.
struct Ranked {
  std::size_t policy;
  CellMetrics all;
  std::vector<CellMetrics> by_scenario;
};

std::vector<Ranked> rank_world(const BenchResult& r, std::size_t w) {
  std::vector<Ranked> ranked;
  for (std::size_t p = 0; p < r.policies.size(); ++p) {
    Ranked x{p, pooled_metrics(world_policy_cells(r, w, p)), {}};
    for (std::size_t s = 0; s < r.scenarios.size(); ++s)
      x.by_scenario.push_back(cell_metrics(r.cell(w, s, p)));
    ranked.push_back(std::move(x));
  }
  // Ties (equal means) keep the registry's order.
  std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
    return a.all.mean_ri_percent < b.all.mean_ri_percent;
  });
  return ranked;
}

}  // namespace

std::string bench_csv(const BenchResult& r) {
  std::string out =
      "world,scenario,policy,trace,day,start_clock_s,mission_time_s,oracle_time_s,ri_percent,"
      "reset,daily_penalty_s,go_count,event_count\n";
  out.reserve(r.cells.size() * static_cast<std::size_t>(r.traces * r.days) * 110);
  for (const auto& cell : r.cells) {
    const auto prefix = fmt::format("{},{},{},", r.worlds[cell.world], r.scenarios[cell.scenario],
                                    r.policies[cell.policy]);
    for (const auto& trace : cell.by_trace) {
      for (const auto& row : trace) {
        out += prefix;
        sim::append_csv_fields(out, row);
      }
    }
  }
  return out;
}

nlohmann::json bench_json(const BenchResult& r) {
  nlohmann::json j;
  j["traces"] = r.traces;
  j["days"] = r.days;
  j["scored_days"] = fmt::format("1-{}", r.days - 1);
  j["worlds"] = r.worlds;
  j["scenarios"] = r.scenarios;
  j["policies"] = r.policies;
  j["missions_flown"] = r.missions_flown;
  // Only when there are some, so a benchmark of the built-in policies keeps its bytes.
  nlohmann::json external = nlohmann::json::object();
  for (std::size_t p = 0; p < r.policies.size(); ++p)
    if (!r.policy_sources[p].empty()) external[r.policies[p]] = r.policy_sources[p];
  if (!external.empty()) j["external_policies"] = external;
  j["metrics_note"] =
      "over every trace and every day >= 1: RI against the oracle with the true p of that day "
      "(paper-setup §5); quantiles linear between order statistics";
  nlohmann::json worlds = nlohmann::json::object();
  for (std::size_t w = 0; w < r.worlds.size(); ++w) {
    nlohmann::json world;
    world["change_day"] = r.change_days[w];
    nlohmann::json by_policy = nlohmann::json::object();
    for (std::size_t p = 0; p < r.policies.size(); ++p) {
      nlohmann::json policy;
      policy["all_scenarios"] = metrics_json(pooled_metrics(world_policy_cells(r, w, p)), false);
      for (std::size_t s = 0; s < r.scenarios.size(); ++s)
        policy[r.scenarios[s]] = metrics_json(cell_metrics(r.cell(w, s, p)), true);
      by_policy[r.policies[p]] = policy;
    }
    world["policies"] = by_policy;
    auto ranking = nlohmann::json::array();
    for (const auto& x : rank_world(r, w)) ranking.push_back(r.policies[x.policy]);
    world["ranking"] = ranking;
    worlds[r.worlds[w]] = world;
  }
  j["worlds_metrics"] = worlds;
  return j;
}

std::vector<BenchFigure> bench_figures(const BenchResult& r, bool png) {
  std::vector<BenchFigure> out;
  std::vector<std::string> colours, titles;
  for (std::size_t p = 0; p < r.policies.size(); ++p) {
    colours.push_back(policy_colour(r.policies[p], p));
    titles.push_back(r.policies[p]);
  }
  std::vector<std::string> panel_titles;
  for (std::size_t s = 0; s < r.scenarios.size(); ++s)
    panel_titles.push_back(
        fmt::format("({}) {} scenario", static_cast<char>('a' + s), r.scenarios[s]));

  for (std::size_t w = 0; w < r.worlds.size(); ++w) {
    BenchFigure f;
    f.name = "bench_" + r.worlds[w];
    f.caption = fmt::format(
        "World {}: relative increase (RI) of the mission time over the oracle's (true p of the "
        "day), per day, mean over {} traces; a line per policy, a panel per scenario{}.",
        r.worlds[w], r.traces,
        r.change_days[w] >= 0 ? fmt::format("; first change on day {} (dashed)", r.change_days[w])
                              : std::string());
    f.dat = fmt::format("# {}: {}\n# x = day, y = mean RI (%)\n", f.name, f.caption);
    std::vector<std::pair<double, double>> ranges;
    for (std::size_t s = 0; s < r.scenarios.size(); ++s) {
      if (s) f.dat += "\n\n";
      f.dat += fmt::format("# scenario {} (index {})\n# day {}\n", r.scenarios[s], s,
                           fmt::join(r.policies, " "));
      std::vector<CellMetrics> m;
      std::vector<double> all;
      for (std::size_t p = 0; p < r.policies.size(); ++p)
        m.push_back(cell_metrics(r.cell(w, s, p)));
      for (int d = 1; d < r.days; ++d) {
        f.dat += fmt::format("{}", d);
        for (const auto& x : m) {
          const double v = x.mean_ri_by_day[static_cast<std::size_t>(d)];
          f.dat += fmt::format(" {}", number(v));
          all.push_back(v);
        }
        f.dat += "\n";
      }
      ranges.push_back(range_from_zero(all));
    }
    const std::string arrow =
        r.change_days[w] >= 0
            ? fmt::format(
                  "set arrow 1 from {0}, graph 0 to {0}, graph 1 nohead dashtype 2 lw 1.5 "
                  "lc rgb '#404040'\n",
                  r.change_days[w])
            : std::string();
    f.script = panels_script(f.name, panel_titles, titles, colours, "day", "mean RI (%)",
                             fmt::format("set xrange [1:{}]\n", r.days - 1), ranges, Marks::lines,
                             arrow, png);
    out.push_back(std::move(f));
  }

  // Median and worst case per policy and world, over every scenario's missions.
  BenchFigure f;
  f.name = "bench_median_worst";
  f.caption = fmt::format(
      "Per-mission RI over the oracle, every scenario and trace and day >= 1 pooled: (a) the "
      "median, (b) the worst case (maximum), per world; a dot per policy, side by side within "
      "each world.");
  f.dat = fmt::format("# {}: {}\n# x = world index (0-based), y = RI (%)\n", f.name, f.caption);
  std::vector<std::pair<double, double>> ranges;
  for (int panel = 0; panel < 2; ++panel) {
    if (panel) f.dat += "\n\n";
    f.dat += fmt::format("# {} (index {})\n# world_index {}\n", panel ? "max" : "median", panel,
                         fmt::join(r.policies, " "));
    std::vector<double> all;
    for (std::size_t w = 0; w < r.worlds.size(); ++w) {
      f.dat += fmt::format("{}", w);
      for (std::size_t p = 0; p < r.policies.size(); ++p) {
        const auto m = pooled_metrics(world_policy_cells(r, w, p));
        const double v = panel ? m.max_ri_percent : m.median_ri_percent;
        f.dat += fmt::format(" {}", number(v));
        all.push_back(v);
      }
      f.dat += fmt::format("  # {}\n", r.worlds[w]);
    }
    ranges.push_back(range_from_zero(all));
  }
  // The worlds are categories: one tic each, a dotted separator between two, no grid line
  // through their dots.
  std::string xtics =
      fmt::format("set xrange [-0.5:{}.5]\nset xtics scale 0 (", r.worlds.size() - 1);
  for (std::size_t w = 0; w < r.worlds.size(); ++w)
    xtics += fmt::format("{}{} {}", w ? ", " : "", quoted(r.worlds[w]), w);
  xtics += ")\nset grid noxtics ytics lc rgb '#b8b8b8' lw 1 dt 3\n";
  for (std::size_t w = 0; w + 1 < r.worlds.size(); ++w)
    xtics += fmt::format(
        "set arrow {} from {}.5, graph 0 to {}.5, graph 1 nohead lc rgb '#b8b8b8' lw 1 dt 3\n",
        w + 1, w, w);
  f.script = panels_script(f.name, {"(a) median per-mission RI", "(b) worst case (maximum)"},
                           titles, colours, "world", "RI (%)", xtics, ranges, Marks::dots, "", png);
  out.push_back(std::move(f));
  return out;
}

std::string bench_report(const BenchResult& r, const nlohmann::json&,
                         const std::vector<BenchFigure>& figures, const std::string& command,
                         bool with_figures) {
  std::string md = "# staygo decision benchmark\n\n";
  md += fmt::format("Command: `{}`\n\n", command);
  md += fmt::format(
      "Every world × the {} scenarios ({}) × the policies {}, on {} traces (trace k from seed k), "
      "days 0–{}; a world shorter than that holds its last day. Each mission is compared with "
      "the oracle flown on the same events with the true p of its day: RI = (T − T_oracle) / "
      "T_oracle. Metrics over every trace and every day ≥ 1 (day 0 has no experience): the "
      "mean, median, 95th percentile and maximum (worst case) of the per-mission RI, and the "
      "median and maximum mission time. {} missions flown (the oracle's included).\n\n",
      r.scenarios.size(), fmt::join(r.scenarios, ", "), fmt::join(r.policies, ", "), r.traces,
      r.days - 1, r.missions_flown);
  md += "Policies:\n\n";
  for (std::size_t k = 0; k < r.policies.size(); ++k) {
    const auto& name = r.policies[k];
    if (!r.policy_sources[k].empty()) {
      md += fmt::format(
          "- `{}`: flown outside staygo bench; its mission times read from `{}` and scored "
          "against this benchmark's oracle\n",
          name, r.policy_sources[k]);
      continue;
    }
    const auto* p = policies::find_policy(name);
    md += fmt::format("- `{}`: {}\n", name, p ? std::string(p->description) : std::string());
  }
  md += "\n## Ranking per world\n\n";
  md +=
      "Policies ranked by their mean per-mission RI over all three scenarios (lower is better). "
      "\"beats\" compares each policy with the next one down: the difference of the means in "
      "percentage points (pp), and in how many scenarios its own mean is the lower.\n\n";
  for (std::size_t w = 0; w < r.worlds.size(); ++w) {
    md += fmt::format("### {}\n\n", r.worlds[w]);
    const auto ranked = rank_world(r, w);
    md += "| rank | policy | mean RI (%) | median | p95 | worst | ";
    for (const auto& s : r.scenarios) md += fmt::format("mean {} | ", s);
    md += "time median (min) | time max (min) |\n|---|---|---|---|---|---|";
    for (std::size_t s = 0; s < r.scenarios.size(); ++s) md += "---|";
    md += "---|---|\n";
    for (std::size_t i = 0; i < ranked.size(); ++i) {
      const auto& x = ranked[i];
      md += fmt::format("| {} | {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | ", i + 1,
                        r.policies[x.policy], x.all.mean_ri_percent, x.all.median_ri_percent,
                        x.all.p95_ri_percent, x.all.max_ri_percent);
      for (const auto& m : x.by_scenario) md += fmt::format("{:.2f} | ", m.mean_ri_percent);
      md += fmt::format("{:.2f} | {:.2f} |\n", x.all.median_time_min, x.all.max_time_min);
    }
    md += "\n";
    for (std::size_t i = 0; i + 1 < ranked.size(); ++i) {
      const auto& a = ranked[i];
      const auto& b = ranked[i + 1];
      int better = 0;
      for (std::size_t s = 0; s < r.scenarios.size(); ++s)
        better += a.by_scenario[s].mean_ri_percent < b.by_scenario[s].mean_ri_percent;
      md += fmt::format(
          "- **{}** beats **{}** by {:.2f} pp mean RI ({:.2f} % vs {:.2f} %; worst case {:.1f} % "
          "vs {:.1f} %), lower in {} of {} scenarios.\n",
          r.policies[a.policy], r.policies[b.policy], b.all.mean_ri_percent - a.all.mean_ri_percent,
          a.all.mean_ri_percent, b.all.mean_ri_percent, a.all.max_ri_percent, b.all.max_ri_percent,
          better, r.scenarios.size());
    }
    // Every pair: row minus column, in pp (negative: the row policy is better).
    md +=
        "\nMean RI of the row policy minus the column policy (pp; negative: the row is "
        "better):\n\n|  | ";
    for (const auto& x : ranked) md += r.policies[x.policy] + " | ";
    md += "\n|---|";
    for (std::size_t i = 0; i < ranked.size(); ++i) md += "---|";
    md += "\n";
    for (const auto& a : ranked) {
      md += fmt::format("| {} | ", r.policies[a.policy]);
      for (const auto& b : ranked)
        md += a.policy == b.policy
                  ? std::string("· | ")
                  : fmt::format("{:+.2f} | ", a.all.mean_ri_percent - b.all.mean_ri_percent);
      md += "\n";
    }
    md += "\n";
    if (with_figures) {
      for (const auto& f : figures)
        if (f.name == "bench_" + r.worlds[w])
          md += fmt::format("![{}](figures/{}.svg)\n\n*{}*\n\n", f.name, f.name, f.caption);
    }
  }
  if (with_figures) {
    for (const auto& f : figures)
      if (f.name == "bench_median_worst")
        md += fmt::format("## Median and worst case\n\n![{}](figures/{}.svg)\n\n*{}*\n\n", f.name,
                          f.name, f.caption);
  }
  md +=
      "## Files\n\n- `bench.csv`: a row per world, scenario, policy, trace and day\n"
      "- `bench.json`: the metrics above, per scenario and over all scenarios, with each "
      "mean-RI-per-day curve\n";
  if (with_figures)
    md +=
        "- `figures/`: each figure as SVG (and PNG with `--png`), with its gnuplot data and "
        "script\n";
  return md;
}

Expected<std::vector<std::string>> write_bench(const BenchResult& r,
                                               const BenchOutputOptions& options) {
  const fs::path out = options.out_dir.empty() ? fs::path("bench") : fs::path(options.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec)
    return Error{ErrorCode::io_error,
                 fmt::format("{}: cannot create the folder: {}", out.string(), ec.message())};
  std::vector<std::string> written;
  if (auto s = write_file(out / "bench.csv", bench_csv(r), &written); !s) return s.error();
  const auto metrics = bench_json(r);
  if (auto s = write_file(out / "bench.json", metrics.dump(2) + "\n", &written); !s)
    return s.error();
  if (!options.figures) return written;

  const fs::path dir = out / "figures";
  fs::create_directories(dir, ec);
  if (ec)
    return Error{ErrorCode::io_error,
                 fmt::format("{}: cannot create the folder: {}", dir.string(), ec.message())};
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    return Error{ErrorCode::invalid_input,
                 "figures: gnuplot is not on PATH (install gnuplot-nox, or use --no-figures)"};
  const auto figures = bench_figures(r, options.png);
  for (const auto& f : figures) {
    if (auto s = write_file(dir / (f.name + ".dat"), f.dat, &written); !s) return s.error();
    if (auto s = write_file(dir / (f.name + ".gp"), f.script, &written); !s) return s.error();
  }
  // gnuplot processes in parallel, each figure's status in its own slot.
  std::vector<Status> status(figures.size(), Ok{});
  std::vector<std::map<std::string, std::string>> images(figures.size());
  std::vector<std::vector<std::string>> image_files(figures.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < figures.size(); i = next++)
      status[i] = run_gnuplot(dir, figures[i].name, options.png, &images[i], &image_files[i]);
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::max(1, options.jobs); ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < figures.size(); ++i) {
    if (!status[i]) return status[i].error();
    written.insert(written.end(), image_files[i].begin(), image_files[i].end());
  }
  if (auto s = write_file(out / "report.md",
                          bench_report(r, metrics, figures, options.command, true), &written);
      !s)
    return s.error();
  return written;
}

}  // namespace staygo::benchmark
