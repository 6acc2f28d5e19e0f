#include "report/report.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "core/output_file.hpp"
#include "report/report_rows.hpp"

namespace staygo::experiments {

// Declared in report.hpp: the benchmark's output uses it too. Every output goes through core's
// write_output_file: a failure names the file, and nothing half-written is left under its name.
Status write_file(const std::filesystem::path& path, const std::string& text,
                  std::vector<std::string>* written) {
  if (auto status = write_output_file(path, text); !status) return status.error();
  written->push_back(path.string());
  return Ok{};
}

namespace {

namespace fs = std::filesystem;

std::optional<std::string> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Single quotes for the shell: nothing inside is special except the quote itself.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool gnuplot_on_path() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

// Whether gnuplot finished the image: a full disk leaves a truncated file, and gnuplot may still
// exit 0.
bool image_complete(const std::string& bytes, const std::string& ext) {
  if (ext == ".png") {
    static const std::string iend("IEND\xAE\x42\x60\x82", 8);
    return bytes.size() >= iend.size() &&
           bytes.compare(bytes.size() - iend.size(), iend.size(), iend) == 0;
  }
  return bytes.rfind("</svg>") != std::string::npos;
}

}  // namespace

namespace {

// gnuplot processes drawing the reproduction's figures, side by side.
constexpr std::size_t kGnuplotProcesses = 2;

// A gnuplot string literal: single quotes, a quote inside doubled.
std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// What gnuplot printed for figure `index` of a batch: the text after its marker line.
constexpr const char* kFigureMarker = "staygo figure ";
std::string output_of_figure(const std::string& log, std::size_t* index) {
  const auto at = log.rfind(kFigureMarker);
  if (at == std::string::npos) {
    *index = 0;
    return log;
  }
  *index =
      std::strtoul(log.c_str() + at + std::char_traits<char>::length(kFigureMarker), nullptr, 10);
  const auto line_end = log.find('\n', at);
  return line_end == std::string::npos ? std::string() : log.substr(line_end + 1);
}

}  // namespace

// Declared in report.hpp (the benchmark draws its figures through it too). One gnuplot process
// draws the figures one after the other: starting gnuplot (linking cairo, pango and their
// fonts) costs more than drawing one of our figures (gnuplot 5.4, perf stat: 137 ms of CPU for
// one figure's PNG alone, 222 ms for all five PNGs of the reproduction in one process). Each
// figure's script (already written to dir) runs in a private folder inside dir, so its PNG and
// SVG never appear under their final names half-written; each image is then checked and
// written to dir through write_file. The error names the figure and quotes gnuplot.
Status run_gnuplot_batch(const fs::path& dir, const std::vector<std::string>& names,
                         std::vector<std::map<std::string, std::string>>* images,
                         std::vector<std::string>* written) {
  images->assign(names.size(), {});
  if (names.empty()) return Ok{};
  const fs::path staging = dir / fmt::format(".gnuplot-{}-{}", names.front(), ::getpid());
  std::error_code ec;
  fs::create_directories(staging, ec);
  if (ec)
    return Error{fmt::format("{}: cannot create the folder: {}", staging.string(), ec.message())};
  struct Cleanup {
    fs::path path;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
  } cleanup{staging};
  // The driver: each script in turn from a fresh session. A script names its data file relative
  // to its own folder: loadpath finds it there. The marker line tells which figure an error
  // message belongs to.
  std::string driver;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) {
      // gnuplot's svg terminal keeps its colour mode from one plot to the next (svg.trm,
      // SVG_color_mode): a second SVG would open its first group with stroke="black" where a
      // fresh gnuplot writes "currentColor". The svg test page ends on a linetype, which resets
      // it, so every SVG has the bytes a gnuplot of its own draws (tested).
      driver += "reset session\nset terminal svg\nset output '/dev/null'\ntest\nunset output\n";
      driver += "reset session\n";
    }
    driver += fmt::format("set loadpath '..'\nprint \"{}{}\"\nload {}\n", kFigureMarker, i,
                          gnuplot_quote("../" + names[i] + ".gp"));
  }
  if (auto status = write_output_file(staging / "figures.gp", driver); !status) return status;
  const std::string cmd =
      fmt::format("cd {} && gnuplot figures.gp >gnuplot.log 2>&1", shell_quote(staging.string()));
  const int status = std::system(cmd.c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const auto log = read_file(staging / "gnuplot.log").value_or("");
    std::size_t failed = 0;
    const std::string output = output_of_figure(log, &failed);
    const std::string first =
        output.substr(0, output.find_first_of('\n', output.find_first_not_of('\n')));
    return Error{fmt::format(
        "figure {}: gnuplot failed (status {}){}", names[std::min(failed, names.size() - 1)],
        WIFEXITED(status) ? WEXITSTATUS(status) : status, first.empty() ? "" : ": " + first)};
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (const std::string ext : {".png", ".svg"}) {
      const auto image = read_file(staging / (names[i] + ext));
      if (!image || !image_complete(*image, ext)) {
        return Error{fmt::format("{}: gnuplot could not write it (is the disk full?)",
                                 (dir / (names[i] + ext)).string())};
      }
      if (auto status = write_file(dir / (names[i] + ext), *image, written); !status) return status;
      (*images)[i][ext] = *image;
    }
  }
  return Ok{};
}

Status run_gnuplot(const fs::path& dir, const std::string& name,
                   std::map<std::string, std::string>* images, std::vector<std::string>* written) {
  std::vector<std::map<std::string, std::string>> drawn;
  if (auto status = run_gnuplot_batch(dir, {name}, &drawn, written); !status) return status;
  *images = std::move(drawn.front());
  return Ok{};
}

Expected<std::vector<std::string>> write_report(const Reproduction& reproduction,
                                                const nlohmann::json& summary,
                                                const ReportOptions& options) {
  const fs::path out = options.out_dir.empty() ? fs::path("results") : fs::path(options.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return Error{fmt::format("{}: cannot create the folder: {}", out.string(), ec.message())};
  std::vector<std::string> written;

  // The figures' gnuplot processes start first and run beside the CSV formatting (both are
  // pure functions of the reproduction, so the files do not depend on their timing).
  const fs::path figures = out / "figures";
  std::vector<FigureData> figure_list;
  std::vector<std::string> figure_written;
  // Per gnuplot process (a contiguous share of the figures), filled by its own thread: its
  // status, each figure's images and the files written.
  std::vector<Status> batch_status;
  std::vector<std::vector<std::map<std::string, std::string>>> batch_images;
  std::vector<std::vector<std::string>> batch_files;
  std::vector<std::thread> gnuplots;
  const bool draw = options.figures && gnuplot_on_path();
  auto join_gnuplots = [&] {
    for (auto& t : gnuplots) t.join();
    gnuplots.clear();
  };
  if (draw) {
    fs::create_directories(figures, ec);
    if (ec)
      return Error{fmt::format("{}: cannot create the folder: {}", figures.string(), ec.message())};
    for (std::size_t e = 0; e < reproduction.experiments.size(); ++e) {
      figure_list.push_back(figure_data(reproduction, e));
      const auto& f = figure_list.back();
      for (const auto& [ext, text] :
           {std::pair{".dat", figure_dat(f)}, std::pair{".gp", figure_script(f)}}) {
        if (auto status = write_file(figures / (f.name + ext), text, &figure_written); !status) {
          return status.error();
        }
      }
    }
    // Two processes: each gnuplot start costs about as much as drawing two figures, so two
    // halves use both cores for little more CPU than one process would.
    const std::size_t batches = std::min<std::size_t>(kGnuplotProcesses, figure_list.size());
    batch_status.assign(batches, Ok{});
    batch_images.resize(batches);
    batch_files.resize(batches);
    for (std::size_t b = 0; b < batches; ++b) {
      std::vector<std::string> names;
      for (std::size_t i = b * figure_list.size() / batches;
           i < (b + 1) * figure_list.size() / batches; ++i)
        names.push_back(figure_list[i].name);
      gnuplots.emplace_back([&, b, names = std::move(names)] {
        batch_status[b] = run_gnuplot_batch(figures, names, &batch_images[b], &batch_files[b]);
      });
    }
  }

  // The CSVs, formatted in parallel (each experiment's text in its own slot).
  std::vector<std::string> csv(reproduction.experiments.size());
  {
    std::atomic<std::size_t> next{0};
    auto format = [&] {
      for (std::size_t e = next++; e < csv.size(); e = next++)
        csv[e] = experiment_csv(reproduction, e);
    };
    std::vector<std::thread> threads;
    const unsigned helpers = std::min<unsigned>(std::max(1U, std::thread::hardware_concurrency()),
                                                static_cast<unsigned>(csv.size())) -
                             (csv.empty() ? 0 : 1);
    for (unsigned t = 0; t < helpers; ++t) threads.emplace_back(format);
    format();
    for (auto& t : threads) t.join();
  }
  for (std::size_t e = 0; e < reproduction.experiments.size(); ++e) {
    auto status = write_file(out / (reproduction.experiments[e].id + ".csv"), csv[e], &written);
    if (!status) {
      join_gnuplots();
      return status.error();
    }
  }
  if (auto status = write_file(out / "summary.json", summary.dump(2) + "\n", &written); !status) {
    join_gnuplots();
    return status.error();
  }
  if (!options.figures) return written;
  if (!draw) {
    return Error{fmt::format(
        "figure {}: gnuplot is not on PATH (install gnuplot-nox, or skip the figures and the "
        "report)",
        reproduction.experiments.empty() ? std::string("?") : figure_data(reproduction, 0).name)};
  }
  join_gnuplots();
  written.insert(written.end(), figure_written.begin(), figure_written.end());
  std::map<std::string, std::string> png_base64;
  for (std::size_t b = 0; b < batch_status.size(); ++b) {
    if (!batch_status[b]) return batch_status[b].error();
    written.insert(written.end(), batch_files[b].begin(), batch_files[b].end());
  }
  std::size_t drawn = 0;
  for (const auto& batch : batch_images)
    for (const auto& images : batch)
      png_base64[figure_list[drawn++].name] = base64(images.at(".png"));
  const std::string out_dir = options.out_dir.empty() ? "results" : options.out_dir;
  if (auto status = write_file(out / "report.md",
                               report_markdown(reproduction, summary, out_dir, true), &written);
      !status) {
    return status.error();
  }
  if (auto status = write_file(out / "report.html",
                               report_html(reproduction, summary, out_dir, png_base64), &written);
      !status) {
    return status.error();
  }
  return written;
}

}  // namespace staygo::experiments
