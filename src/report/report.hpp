#pragma once
// Writes a reproduction to a folder: one tidy CSV per experiment, summary.json, the figures
// (PNG and SVG, drawn by gnuplot) and report.md / report.html.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "core/expected.hpp"
#include "experiments/reproduce.hpp"

namespace staygo::experiments {

struct ReportOptions {
  std::string out_dir = "results";
  bool figures = true;  // off: CSV and JSON only (no gnuplot needed)
};

// Writes `text` to `path` and appends the path to `*written`; a failed open or write is an
// error naming the file.
Status write_file(const std::filesystem::path& path, const std::string& text,
                  std::vector<std::string>* written);

// Runs the gnuplot script DIR/NAME.gp in DIR; an error names the figure and quotes gnuplot's
// first line, or says which of NAME.png / NAME.svg it did not write.
Status run_gnuplot(const std::filesystem::path& dir, const std::string& name);

// Files written, in order, for the caller to list.
Expected<std::vector<std::string>> write_report(const Reproduction& reproduction,
                                                const nlohmann::json& summary,
                                                const ReportOptions& options);

}  // namespace staygo::experiments
