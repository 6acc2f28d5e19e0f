#pragma once
// Writes a reproduction to a folder: one tidy CSV per experiment, summary.json, the figures
// (PNG and SVG, drawn by gnuplot) and report.md / report.html.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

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

// A gnuplot script that draws `body` twice, to a PNG (pngcairo) and then an SVG with the same
// `terminal_options` ("size 1500,500 noenhanced font 'Sans,12'"), as run_gnuplot expects:
// `header` is its opening comment lines; the output paths come quoted for gnuplot.
std::string png_and_svg_script(const std::string& header, const std::string& terminal_options,
                               const std::string& png_quoted, const std::string& svg_quoted,
                               const std::string& body);

// Runs the gnuplot script DIR/NAME.gp in a private folder inside DIR, checks that NAME.png and
// NAME.svg are complete, and only then writes them to DIR (their bytes into (*images)[".png"] /
// [".svg"], their paths appended to *written). An error names the figure and quotes gnuplot's
// first line, or names the image it could not write.
Status run_gnuplot(const std::filesystem::path& dir, const std::string& name,
                   std::map<std::string, std::string>* images, std::vector<std::string>* written);
// The same for several figures drawn in order by one gnuplot process (each script from a fresh
// session; every image has the bytes a gnuplot of its own draws): (*images)[i] for names[i].
Status run_gnuplot_batch(const std::filesystem::path& dir, const std::vector<std::string>& names,
                         std::vector<std::map<std::string, std::string>>* images,
                         std::vector<std::string>* written);

// Files written, in order, for the caller to list.
Expected<std::vector<std::string>> write_report(const Reproduction& reproduction,
                                                const nlohmann::json& summary,
                                                const ReportOptions& options);

}  // namespace staygo::experiments
