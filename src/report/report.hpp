#pragma once
// Writes a reproduction to a folder: one tidy CSV per experiment, summary.json, the figures
// (PNG and SVG, drawn by gnuplot) and report.md / report.html.
#include <nlohmann/json.hpp>

#include <string>

#include "core/expected.hpp"
#include "experiments/reproduce.hpp"

namespace staygo::experiments {

struct ReportOptions {
  std::string out_dir = "results";
  bool figures = true;  // off: CSV and JSON only (no gnuplot needed)
};

// Files written, in order, for the caller to list.
Expected<std::vector<std::string>> write_report(const Reproduction& reproduction,
                                                const nlohmann::json& summary,
                                                const ReportOptions& options);

}  // namespace staygo::experiments
