// Figure data and gnuplot scripts: the paper's figures, one panel per scenario.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "report/report.hpp"
#include "report/report_rows.hpp"
#include "report/summary.hpp"

namespace staygo::report {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// "<regressor>-H<m>[-<reset>]" -> {m, reset}; false for other labels.
bool split_memory_label(const std::string& label, std::string* memory, std::string* reset) {
  const auto h = label.find("-H");
  if (h == std::string::npos) return false;
  const auto dash = label.find('-', h + 2);
  *memory = label.substr(h + 2, dash == std::string::npos ? std::string::npos : dash - h - 2);
  *reset = dash == std::string::npos ? "" : label.substr(dash + 1);
  return !memory->empty();
}

std::string regressor_of(const app::SetupConfig& s) {
  return std::string(learning::to_string(s.learning.regressor));
}
std::string memory_of(const app::SetupConfig& s) {
  return policies::memory_text(s.learning.memory);
}
std::string reset_of(const app::SetupConfig& s) {
  return std::string(learning::to_string(s.learning.reset));
}

std::string chosen_label(const app::SetupConfig& s) {
  return fmt::format("{}-H{}{}", regressor_of(s), memory_of(s),
                     reset_of(s) == "none" ? "" : "-" + reset_of(s));
}

std::string series_title(const std::string& label, const app::SetupConfig& s) {
  if (label == "learned") {
    return fmt::format("learned (H = {}{}, {})", memory_of(s) == "inf" ? "∞" : memory_of(s),
                       reset_of(s) == "none" ? "" : " " + reset_of(s), regressor_of(s));
  }
  if (label == "wait") return "Wait";
  if (label == "go") return "Go";
  if (label == "random") return "Random";
  if (label == "adaptive") return "adaptive (beyond the paper)";
  if (label == "oracle") return "Oracle";
  if (label == "tree") return "decision tree";
  if (label == "bayes") return "Bayesian ridge";
  if (label == "linear") return "linear";
  std::string memory, reset;
  if (split_memory_label(label, &memory, &reset)) {
    return fmt::format("H = {}{}", memory == "inf" ? "∞" : memory,
                       reset.empty() ? "" : " " + reset);
  }
  return label;
}

// One colour per configuration, the same in every figure; the chosen learned configuration is
// red wherever it appears (E1/E2 as H = 12 reset1, E3 as the tree, E4/E5 as "learned").
std::string series_colour(const std::string& label, const app::SetupConfig& s, std::size_t index) {
  if (label == "learned" || label == chosen_label(s) || label == regressor_of(s)) return "#d62728";
  static const std::vector<std::pair<std::string, std::string>> fixed = {
      {"wait", "#00008b"},     {"go", "#228b22"},   {"random", "#b8860b"}, {"oracle", "#000000"},
      {"adaptive", "#9400d3"}, {"tree", "#d62728"}, {"bayes", "#17becf"},  {"linear", "#bcbd22"},
  };
  for (const auto& [l, c] : fixed) {
    if (l == label) return c;
  }
  std::string memory, reset;
  if (split_memory_label(label, &memory, &reset)) {
    if (reset == "reset1") return "#e377c2";
    if (reset == "reset2") return "#ff7f0e";
    static const std::vector<std::pair<std::string, std::string>> by_memory = {{"8", "#1f77b4"},
                                                                               {"12", "#2ca02c"},
                                                                               {"16", "#9467bd"},
                                                                               {"20", "#8c564b"},
                                                                               {"inf", "#7f7f7f"}};
    for (const auto& [m, c] : by_memory) {
      if (m == memory) return c;
    }
  }
  static const std::vector<std::string> spare = {"#1b9e77", "#7570b3", "#e7298a",
                                                 "#66a61e", "#a6761d", "#666666"};
  return spare[index % spare.size()];
}

std::string panels_text(const std::vector<std::string>& scenarios) {
  std::vector<std::string> parts;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    parts.push_back(fmt::format("({}) {} scenario", static_cast<char>('a' + i), scenarios[i]));
  }
  return fmt::format("{}.", fmt::join(parts, ", "));
}

// The oracle's mean mission time per day, over the traces of a run.
std::vector<double> mean_oracle_by_day(const experiments::Run& run) {
  std::vector<double> mean;
  for (const auto& trace : run.by_trace) {
    if (mean.size() < trace.size()) mean.resize(trace.size(), 0.0);
    for (std::size_t d = 0; d < trace.size(); ++d) mean[d] += trace[d].oracle_time_s;
  }
  for (auto& m : mean) m /= static_cast<double>(std::max<std::size_t>(1, run.by_trace.size()));
  return mean;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

FigureData figure_data(const experiments::Reproduction& r, std::size_t experiment) {
  const auto& def = r.experiments.at(experiment);
  const auto& cells = r.cells.at(experiment);
  const bool versus_proc = def.id == "E5" || def.proc_times_s.size() > 1;
  const std::size_t traces = r.runs.empty() ? 0 : r.runs.front().by_trace.size();
  FigureData f;
  f.id = def.id;
  f.name = fmt::format("{}_{}", def.id, def.figure);
  f.scenarios = r.scenario_names;
  for (std::size_t i = 0; i < def.policies.size(); ++i) {
    const auto& label = def.policies[i].label;
    f.series.push_back({label, series_title(label, r.setup), series_colour(label, r.setup, i)});
  }
  auto cell_run = [&](const std::string& policy, const std::string& sc,
                      double proc) -> const experiments::Run* {
    for (const auto& c : cells) {
      if (c.policy == policy && c.scenario == sc && (proc < 0 || c.proc_s == proc))
        return &r.runs[c.run];
    }
    return nullptr;
  };
  const std::string panels = panels_text(f.scenarios);
  if (versus_proc) {
    const int last = r.stable_days - 1;
    const int first = std::min(12, std::max(0, last));
    f.series.push_back({"oracle", "Oracle", series_colour("oracle", r.setup, f.series.size())});
    f.x = def.proc_times_s;
    f.xlabel = "procT (s)";
    f.ylabel = "mission time (min)";
    for (const auto& sc : f.scenarios) {
      auto& panel = f.y.emplace_back();
      for (double proc : f.x) {
        auto& point = panel.emplace_back();
        const experiments::Run* any = nullptr;
        for (const auto& p : def.policies) {
          const experiments::Run* run = cell_run(p.label, sc, proc);
          if (run && !any) any = run;
          point.push_back(run ? mean_over_days(mean_time_by_day(*run), first, last) / 60.0 : kNaN);
        }
        point.push_back(any ? mean_over_days(mean_oracle_by_day(*any), first, last) / 60.0 : kNaN);
      }
    }
    f.caption = fmt::format(
        "{}. Mean mission time over days {}–{} (minutes, mean over {} traces) against the "
        "processing time procT: the learned policy vs Wait, Go, Random{} and the oracle. {}",
        def.title, first, last, traces,
        std::any_of(f.series.begin(), f.series.end(),
                    [](const auto& s) { return s.label == "adaptive"; })
            ? ", the adaptive policy (beyond the paper)"
            : "",
        panels);
    return f;
  }
  f.xlabel = "day";
  f.ylabel = "RI (%)";
  const double proc = def.proc_times_s.empty() ? -1 : def.proc_times_s.front();
  std::size_t days = 0;
  std::vector<std::vector<std::vector<double>>> by_series;  // [scenario][series][day]
  for (const auto& sc : f.scenarios) {
    auto& panel = by_series.emplace_back();
    for (const auto& s : f.series) {
      const experiments::Run* run = cell_run(s.label, sc, proc);
      panel.push_back(run ? mean_ri_by_day(*run) : std::vector<double>{});
      days = std::max(days, panel.back().size());
    }
  }
  for (std::size_t d = 0; d < days; ++d) f.x.push_back(static_cast<double>(d));
  for (const auto& panel : by_series) {
    auto& out = f.y.emplace_back();
    for (std::size_t d = 0; d < days; ++d) {
      auto& point = out.emplace_back();
      for (const auto& series : panel) point.push_back(d < series.size() ? series[d] : kNaN);
    }
  }
  if (def.changing_world) f.change_day = r.change_day;
  std::vector<std::string> titles;
  for (const auto& s : f.series) titles.push_back(s.title);
  f.caption = fmt::format(
      "{}. Relative increase (RI) of the mission time over the oracle's, per day, mean over {} "
      "traces; lines: {}.{} {}",
      def.title, traces, fmt::join(titles, ", "),
      f.change_day >= 0 ? fmt::format(" The world reverses on day {} (dashed line).", f.change_day)
                        : std::string(),
      panels);
  return f;
}

std::string figure_dat(const FigureData& f) {
  std::string out =
      fmt::format("# {}: {}\n# x = {}, y = {}\n", f.name, f.caption, f.xlabel, f.ylabel);
  for (std::size_t s = 0; s < f.scenarios.size(); ++s) {
    if (s) out += "\n\n";
    out += fmt::format("# scenario {} (index {})\n# x", f.scenarios[s], s);
    for (const auto& series : f.series) out += " " + series.label;
    out += "\n";
    for (std::size_t i = 0; i < f.x.size(); ++i) {
      out += fmt::format("{:g}", f.x[i]);
      for (double v : f.y[s][i]) out += std::isfinite(v) ? fmt::format(" {:.6f}", v) : " NaN";
      out += "\n";
    }
  }
  return out;
}

std::string figure_script(const FigureData& f, bool png) {
  const bool by_day = f.xlabel == "day";
  // Panels side by side above a strip that holds the one legend, so no curve hides behind it.
  const std::size_t panels = std::max<std::size_t>(1, f.scenarios.size());
  const double strip = 0.11;
  std::string body = "set multiplot\nunset key\n";
  body += "set grid xtics ytics lc rgb '#b8b8b8' lw 1 dt 3\n";
  body += fmt::format("set xlabel {}\nset ylabel {}\n", quoted(f.xlabel), quoted(f.ylabel));
  if (!f.x.empty()) {
    const double lo = *std::min_element(f.x.begin(), f.x.end());
    const double hi = *std::max_element(f.x.begin(), f.x.end());
    if (by_day) {
      body += fmt::format("set xrange [{:g}:{:g}]\n", lo, std::max(hi, lo + 1));
    } else {
      body += fmt::format("set xrange [{:g}:{:g}]\nset xtics (", lo - 0.5, hi + 0.5);
      for (std::size_t i = 0; i < f.x.size(); ++i) {
        body += fmt::format("{}{:g}", i ? ", " : "", f.x[i]);
      }
      body += ")\n";
    }
  }
  if (f.change_day >= 0) {
    body += fmt::format(
        "set arrow 1 from {0}, graph 0 to {0}, graph 1 nohead dashtype 2 lw 1.5 lc rgb '#404040'\n",
        f.change_day);
  }
  for (std::size_t s = 0; s < f.scenarios.size(); ++s) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& point : f.y[s]) {
      for (double v : point) {
        if (!std::isfinite(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (by_day) {
      // RI from 0 (slightly below, so lines on the oracle stay visible).
      hi = hi > 0 ? hi * 1.08 : 1.0;
      lo = std::min(0.0, lo) - 0.03 * (hi - std::min(0.0, lo));
    } else {
      // Mission times: from 0 would flatten differences of a few minutes.
      const double span = std::max(hi - lo, 1e-3);
      lo = std::max(0.0, lo - 0.15 * span);
      hi = hi + 0.15 * span;
    }
    body += fmt::format("set origin {:.4f},{:.4f}\nset size {:.4f},{:.4f}\n",
                        static_cast<double>(s) / static_cast<double>(panels), strip,
                        1.0 / static_cast<double>(panels), 1.0 - strip);
    body += fmt::format(
        "set title {}\nset yrange [{:.4f}:{:.4f}]\n",
        quoted(fmt::format("({}) {} scenario", static_cast<char>('a' + s), f.scenarios[s])), lo,
        hi);
    body += "plot ";
    for (std::size_t k = 0; k < f.series.size(); ++k) {
      body += fmt::format(
          "{}{} index {} using 1:{} with linespoints lw 2 pt 7 ps 0.6 lc rgb '{}' notitle",
          k ? ", \\\n     " : "", quoted(f.name + ".dat"), s, k + 2, f.series[k].colour);
    }
    body += "\n";
  }
  // The legend strip: an empty plot whose only visible part is its key.
  body += fmt::format(
      "set origin 0,0\nset size 1,{:.4f}\nunset title\nunset xlabel\nunset ylabel\nunset border\n"
      "unset tics\nunset grid\nunset arrow\nset xrange [0:1]\nset yrange [0:1]\n"
      "set key center center horizontal maxrows 1 Left reverse width 2 samplen 3 font ',11'\n"
      "plot ",
      strip);
  for (std::size_t k = 0; k < f.series.size(); ++k) {
    body += fmt::format("{}NaN with linespoints lw 2 pt 7 ps 0.6 lc rgb '{}' title {}",
                        k ? ", \\\n     " : "", f.series[k].colour, quoted(f.series[k].title));
  }
  body += "\nunset multiplot\n";

  return figure_images_script(
      fmt::format("# {}: {}\n# Written by staygo reproduce; restyle and run `gnuplot {}.gp` in "
                  "this folder.\n",
                  f.name, f.caption, f.name),
      "size 1500,500 noenhanced font 'Sans,12'", f.name, body, png);
}

std::string figure_images_script(const std::string& header, const std::string& terminal_options,
                                 const std::string& name, const std::string& body, bool png) {
  std::string script = header;
  // `reset` after the PNG: the SVG starts from gnuplot's defaults, as it does alone.
  if (png) {
    script += fmt::format("set encoding utf8\nset terminal pngcairo {}\nset output {}\n{}reset\n",
                          terminal_options, quoted(name + ".png"), body);
  }
  script += fmt::format("set encoding utf8\nset terminal svg {}\nset output {}\n{}unset output\n",
                        terminal_options, quoted(name + ".svg"), body);
  return script;
}

std::vector<std::string> image_extensions(bool png) {
  if (png) return {".png", ".svg"};
  return {".svg"};
}

}  // namespace staygo::report
