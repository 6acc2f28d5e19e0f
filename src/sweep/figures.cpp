// The merged sweep's figures: a heatmap per pair of axes the grid asks for, a line plot per
// axis, each of the grid's figure metric averaged over the other axes' cells (the marginal
// mean; the line plots also show the least and the largest value). Pure functions of the grid
// and the merged values, so they are the same for any split.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <limits>

#include "report/report.hpp"
#include "sweep/sweep_internal.hpp"

namespace staygo::sweep {

namespace {

std::string gp_quoted(const std::string& s) {
  std::string out(1, '\'');
  for (char c : s) {
    if (c == '\'') out += '\'';
    out += c;
  }
  out += '\'';
  return out;
}

std::string file_name(const std::string& axis) {
  std::string out;
  for (char c : axis) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

std::string tics(const Axis& axis) {
  std::string out = "(";
  for (std::size_t i = 0; i < axis.labels.size(); ++i)
    out += fmt::format("{}{} {}", i ? ", " : "", gp_quoted(axis.labels[i]), i);
  out += ")";
  return out;
}

// The script of the figure's images, as run_gnuplot expects (report.hpp).
std::string images_script(const std::string& name, const std::string& body, bool png) {
  return report::figure_images_script(
      fmt::format("# {}\n# Written by staygo sweep merge; restyle and run `gnuplot {}.gp` in "
                  "this folder.\n",
                  name, name),
      "size 900,650 noenhanced font 'Sans,11'", name, body, png);
}

std::string unit_of(Metric m) { return m == Metric::resets ? "resets per trace" : "%"; }

}  // namespace

std::vector<SweepFigure> sweep_figures(const Grid& grid,
                                       const std::vector<std::vector<double>>& values, bool png) {
  std::vector<SweepFigure> out;
  const auto m = static_cast<std::size_t>(
      std::find(grid.metrics.begin(), grid.metrics.end(), grid.figure_metric) -
      grid.metrics.begin());
  const std::string metric(to_string(grid.figure_metric));
  const std::string ylabel = fmt::format("{} ({})", metric, unit_of(grid.figure_metric));

  for (const auto& [a, b] : grid.heatmaps) {
    const auto& xa = grid.axes[a];
    const auto& yb = grid.axes[b];
    std::vector<double> sum(xa.values.size() * yb.values.size(), 0.0);
    std::vector<std::size_t> n(sum.size(), 0);
    for (std::size_t c = 0; c < values.size(); ++c) {
      const auto idx = grid.value_indices(c);
      const auto slot = idx[a] * yb.values.size() + idx[b];
      sum[slot] += values[c][m];
      ++n[slot];
    }
    SweepFigure f;
    f.name = fmt::format("heatmap_{}_{}", file_name(xa.name), file_name(yb.name));
    f.caption = fmt::format("{} by {} and {} (mean over the other axes)", ylabel, xa.name, yb.name);
    f.dat = fmt::format("# {}: x index ({}), y index ({}), {}\n", f.name, xa.name, yb.name, metric);
    for (std::size_t i = 0; i < xa.values.size(); ++i) {
      for (std::size_t j = 0; j < yb.values.size(); ++j) {
        const auto slot = i * yb.values.size() + j;
        f.dat += fmt::format("{} {} {:.6f}\n", i, j, sum[slot] / static_cast<double>(n[slot]));
      }
      f.dat += "\n";
    }
    const std::string body = fmt::format(
        "set title {}\nset xlabel {}\nset ylabel {}\nset cblabel {}\n"
        "set xtics {}\nset ytics {}\nset xrange [-0.5:{}.5]\nset yrange [-0.5:{}.5]\n"
        "set palette defined (0 '#2c7bb6', 0.5 '#ffffbf', 1 '#d7191c')\nset tics out nomirror\n"
        "plot {} using 1:2:3 with image notitle, \\\n"
        "     {} using 1:2:(sprintf('%.2f', $3)) with labels font ',9' notitle\n",
        gp_quoted(f.caption), gp_quoted(xa.name), gp_quoted(yb.name), gp_quoted(ylabel), tics(xa),
        tics(yb), xa.values.size() - 1, yb.values.size() - 1, gp_quoted(f.name + ".dat"),
        gp_quoted(f.name + ".dat"));
    f.script = images_script(f.name, body, png);
    out.push_back(std::move(f));
  }

  for (std::size_t a = 0; a < grid.axes.size(); ++a) {
    const auto& axis = grid.axes[a];
    const std::size_t k = axis.values.size();
    std::vector<double> sum(k, 0.0), lo(k, std::numeric_limits<double>::infinity()),
        hi(k, -std::numeric_limits<double>::infinity());
    std::vector<std::size_t> n(k, 0);
    for (std::size_t c = 0; c < values.size(); ++c) {
      const auto i = grid.value_indices(c)[a];
      const double v = values[c][m];
      sum[i] += v;
      lo[i] = std::min(lo[i], v);
      hi[i] = std::max(hi[i], v);
      ++n[i];
    }
    SweepFigure f;
    f.name = fmt::format("line_{}", file_name(axis.name));
    f.caption = fmt::format(
        "{} by {}: the mean over the other axes, bars from the least to the "
        "largest",
        ylabel, axis.name);
    f.dat = fmt::format("# {}: index ({}), mean, least, largest {}\n", f.name, axis.name, metric);
    for (std::size_t i = 0; i < k; ++i)
      f.dat += fmt::format("{} {:.6f} {:.6f} {:.6f}\n", i, sum[i] / static_cast<double>(n[i]),
                           lo[i], hi[i]);
    const std::string body = fmt::format(
        "set title {}\nset xlabel {}\nset ylabel {}\nset xtics {}{}\nset xrange [-0.5:{}.5]\n"
        "set grid ytics\nset tics out nomirror\n"
        "plot {} using 1:2:3:4 with yerrorlines lw 2 pt 7 lc rgb '#1f77b4' notitle\n",
        gp_quoted(f.caption), gp_quoted(axis.name), gp_quoted(ylabel), tics(axis),
        k > 12 ? " rotate by 90 right" : "", k - 1, gp_quoted(f.name + ".dat"));
    f.script = images_script(f.name, body, png);
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace staygo::sweep
