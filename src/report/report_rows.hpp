#pragma once
// The report's pure parts: the paper-setup §7 comparison with the paper (ours, theirs, verdict, why
// it may differ), the tidy CSV text, the figure data, and report.md / report.html as text.
// write_report() only adds files and gnuplot around these.
#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

#include "experiments/reproduce.hpp"

namespace staygo::report {

// A number agrees with the paper's when within this factor of it, or this close in absolute
// terms (small RIs are dominated by a few decisions, so a factor alone would be too strict).
inline constexpr double kAgreeFactor = 2.0;
inline constexpr double kAgreePercentPoints = 0.5;
inline constexpr double kAgreeMinutes = 0.5;

bool agrees(double ours, double paper, double absolute_tolerance);

struct PaperComparison {
  std::string result;  // the paper-setup §7 row
  std::string ours;
  std::string paper;
  std::string holds;  // yes | partly | no | not run
  std::string note;   // one sentence: why ours may differ
};

// The rule the verdicts follow, as one paragraph for the report.
std::string verdict_rule();

// Every paper-setup §7 row, in the paper setup's order, from summary.json (keys absent: "not run").
std::vector<PaperComparison> compare_with_paper(const nlohmann::json& summary);

// The tidy CSV of one experiment (index into reproduction.experiments).
std::string experiment_csv(const experiments::Reproduction& r, std::size_t experiment);

// One curve of a figure.
struct Series {
  std::string label;  // the configuration's label in the CSV
  std::string title;  // for the legend
  std::string colour;
};

// A figure's data: for each scenario (panel), for each x, one y per series (NaN: missing).
struct FigureData {
  std::string id;    // E1
  std::string name;  // E1_past_fixed
  std::string caption;
  std::string xlabel, ylabel;
  std::vector<Series> series;
  std::vector<std::string> scenarios;
  std::vector<double> x;
  std::vector<std::vector<std::vector<double>>> y;  // [scenario][x][series]
  int change_day = -1;                              // a dashed line there, if >= 0
};

FigureData figure_data(const experiments::Reproduction& r, std::size_t experiment);
// The .dat text: one gnuplot data block per scenario (blocks separated by two blank lines).
std::string figure_dat(const FigureData& f);
// The .gp script, reading `<name>.dat` and writing `<name>.svg` (and `<name>.png` before it when
// `png`) in its folder.
std::string figure_script(const FigureData& f, bool png);

// The reproduction command a reader can run again.
std::string reproduction_command(const experiments::Reproduction& r, const std::string& out_dir);

// report.md; figures are linked as figures/<name>.svg when `with_figures`.
std::string report_markdown(const experiments::Reproduction& r, const nlohmann::json& summary,
                            const std::string& out_dir, bool with_figures);
// report.html, self-contained: `svg_base64` maps a figure name to its SVG in base64.
std::string report_html(const experiments::Reproduction& r, const nlohmann::json& summary,
                        const std::string& out_dir,
                        const std::map<std::string, std::string>& svg_base64);

std::string base64(const std::string& bytes);

}  // namespace staygo::report
