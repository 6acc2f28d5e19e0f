#pragma once
// Writes a reproduction to a folder: one tidy CSV per experiment, summary.json, the figures
// (SVG, and PNG when asked, drawn by gnuplot) and report.md / report.html.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "experiments/reproduce.hpp"

namespace staygo::report {

class FigureDrawer;

struct ReportOptions {
  std::string out_dir = "results";
  bool figures = true;  // off: CSV and JSON only (no gnuplot needed)
  bool png = false;     // on: each figure also as a PNG (see image_extensions)
};

// The files a figure is drawn to: NAME.svg always, and NAME.png before it when `png`. The SVG
// is the default alone because it is vector (for papers) and cheap: gnuplot's pngcairo spends
// about ten times the SVG's CPU on a figure, most of it compressing the PNG.
std::vector<std::string> image_extensions(bool png);

// Writes `text` to `path` and appends the path to `*written`; a failed open or write is an
// error naming the file.
Status write_file(const std::filesystem::path& path, const std::string& text,
                  std::vector<std::string>* written);

// A gnuplot script that draws `body` to NAME.svg and, when `png`, first to NAME.png
// (pngcairo), with the same `terminal_options` ("size 1500,500 noenhanced font 'Sans,12'"), as
// run_gnuplot expects: `header` is its opening comment lines.
std::string figure_images_script(const std::string& header, const std::string& terminal_options,
                                 const std::string& name, const std::string& body, bool png);

// Runs the gnuplot script DIR/NAME.gp in a private folder inside DIR, checks that its images
// (image_extensions(png)) are complete, and only then writes them to DIR (their bytes into
// (*images)[".svg"] / [".png"], their paths appended to *written). An error names the figure
// and quotes gnuplot's first line, or names the image it could not write.
Status run_gnuplot(const std::filesystem::path& dir, const std::string& name, bool png,
                   std::map<std::string, std::string>* images, std::vector<std::string>* written);
// The same for several figures drawn in order by one gnuplot process (each script from a fresh
// session; every image has the bytes a gnuplot of its own draws): (*images)[i] for names[i].
Status run_gnuplot_batch(const std::filesystem::path& dir, const std::vector<std::string>& names,
                         bool png, std::vector<std::map<std::string, std::string>>* images,
                         std::vector<std::string>* written);

// One gnuplot process fed one figure after the other through its standard input, so it draws
// while the caller goes on working (starting gnuplot costs about as much as drawing one of our
// figures, so one process serves them all). Each figure's script (already written to dir) runs
// from a fresh session in a private folder inside dir, so its images never appear under their
// final names half-written; finish() checks each image and writes it to dir.
class GnuplotSession {
 public:
  // `png`: the scripts also draw a PNG (image_extensions).
  GnuplotSession(std::filesystem::path dir, bool png);
  ~GnuplotSession();  // stops gnuplot (if finish() was not called) and removes the folder
  GnuplotSession(const GnuplotSession&) = delete;
  GnuplotSession& operator=(const GnuplotSession&) = delete;
  // Queues DIR/NAME.gp; gnuplot starts with the first figure.
  Status add(const std::string& name);
  // Waits for gnuplot; (*images)[i] for the i-th figure added. An error names the figure and
  // quotes gnuplot's first line, or names the image it could not write.
  Status finish(std::vector<std::map<std::string, std::string>>* images,
                std::vector<std::string>* written);

 private:
  std::filesystem::path dir_;
  std::filesystem::path staging_;
  std::vector<std::string> extensions_;
  std::vector<std::string> names_;
  int input_fd_ = -1;  // gnuplot's standard input
  int pid_ = -1;
  std::optional<Error> failure_;
};

// Draws a reproduction's figures while it is still being simulated: draw() writes experiment
// e's figure data and script under OUT/figures and hands it to one gnuplot (a GnuplotSession).
// Safe to call from any thread, once per experiment, in any order.
class FigureDrawer {
 public:
  FigureDrawer(const std::string& out_dir, bool png);
  // `partial` must hold every run experiment e shows (the others may still be flying).
  void draw(const experiments::Reproduction& partial, std::size_t experiment);
  bool drawn(std::size_t experiment);
  // Waits for gnuplot: each figure's name, its files (.dat, .gp; then its images) and images.
  struct Figure {
    std::string name;
    std::vector<std::string> sources;
    std::map<std::string, std::string> images;
    std::vector<std::string> image_files;
  };
  Expected<std::map<std::size_t, Figure>> finish();

 private:
  std::mutex mutex_;
  std::filesystem::path figures_;
  bool png_;
  std::size_t images_per_figure_;
  GnuplotSession session_;
  std::vector<std::size_t> order_;  // experiments in the order gnuplot was given them
  std::map<std::size_t, Figure> figures_by_experiment_;
  std::optional<Error> failure_;
};

// Writes a reproduction's folder while it is still being simulated: experiment_flown() (from
// ReproduceRequest::on_experiment_flown) hands experiment e's figure to a FigureDrawer, forms
// its CSV and writes it on a thread of its own, so that only the last experiment's files are
// left when the simulation ends; finish() writes the rest. The files are those write_report
// writes, byte for byte, in any order of the experiments.
class ReportWriter {
 public:
  explicit ReportWriter(const ReportOptions& options);
  ~ReportWriter();  // waits for the writes still under way
  ReportWriter(const ReportWriter&) = delete;
  ReportWriter& operator=(const ReportWriter&) = delete;
  // Safe to call from any thread, once per experiment, in any order; `partial` must hold
  // every run experiment e shows.
  void experiment_flown(const experiments::Reproduction& partial, std::size_t experiment);
  // The experiments not handed over yet, summary.json, and (with figures) report.md and, once
  // gnuplot has drawn, report.html. Files written, in write_report's order; the first failure
  // in that order is the error.
  Expected<std::vector<std::string>> finish(const experiments::Reproduction& reproduction,
                                            const nlohmann::json& summary);

 private:
  struct Csv;
  void start_csv(const experiments::Reproduction& r, std::size_t experiment, bool format_here);
  Status make_out_folder();

  ReportOptions options_;
  std::filesystem::path out_;
  std::optional<FigureDrawer> drawer_;
  std::mutex mutex_;
  std::optional<Status> out_folder_;  // made on first use
  std::map<std::size_t, std::unique_ptr<Csv>> csv_;
};

// Files written, in order, for the caller to list: a ReportWriter given nothing before finish().
Expected<std::vector<std::string>> write_report(const experiments::Reproduction& reproduction,
                                                const nlohmann::json& summary,
                                                const ReportOptions& options);

}  // namespace staygo::report
