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

// Files written, in order, for the caller to list.
// Writes `text` to `path` and appends the path to `*written`; a failed open or write is an
// error naming the file.
Status write_file(const std::filesystem::path& path, const std::string& text,
                  std::vector<std::string>* written);

Expected<std::vector<std::string>> write_report(const Reproduction& reproduction,
                                                const nlohmann::json& summary,
                                                const ReportOptions& options);

}  // namespace staygo::experiments
