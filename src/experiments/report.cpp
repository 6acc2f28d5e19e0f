#include "experiments/report.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "core/output_file.hpp"
#include "experiments/report_rows.hpp"

namespace staygo::experiments {

namespace {

namespace fs = std::filesystem;

// Every output goes through core's write_output_file: a failure names the file, and nothing
// half-written is left under its name.
Status write_file(const fs::path& path, const std::string& text,
                  std::vector<std::string>* written) {
  if (auto status = write_output_file(path, text); !status) return status.error();
  written->push_back(path.string());
  return Ok{};
}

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

// Runs the figure's script (already written to dir) in a private folder inside dir, so gnuplot's
// PNG and SVG never appear under their final names half-written; each image is then checked
// and written to dir through write_file. The error names the figure and quotes gnuplot.
Status run_gnuplot(const fs::path& dir, const std::string& name,
                   std::map<std::string, std::string>* images, std::vector<std::string>* written) {
  const fs::path staging = dir / fmt::format(".gnuplot-{}-{}", name, ::getpid());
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
  // The script names its data file relative to its own folder: loadpath finds it there.
  const std::string cmd =
      fmt::format("cd {} && gnuplot -e {} {} >gnuplot.log 2>&1", shell_quote(staging.string()),
                  shell_quote("set loadpath '..'"), shell_quote("../" + name + ".gp"));
  const int status = std::system(cmd.c_str());
  const auto output = read_file(staging / "gnuplot.log").value_or("");
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string first =
        output.substr(0, output.find_first_of('\n', output.find_first_not_of('\n')));
    return Error{fmt::format("figure {}: gnuplot failed (status {}){}", name,
                             WIFEXITED(status) ? WEXITSTATUS(status) : status,
                             first.empty() ? "" : ": " + first)};
  }
  for (const std::string ext : {".png", ".svg"}) {
    const auto image = read_file(staging / (name + ext));
    if (!image || !image_complete(*image, ext)) {
      return Error{fmt::format("{}: gnuplot could not write it (is the disk full?)",
                               (dir / (name + ext)).string())};
    }
    if (auto status = write_file(dir / (name + ext), *image, written); !status) return status;
    (*images)[ext] = *image;
  }
  return Ok{};
}

}  // namespace

Expected<std::vector<std::string>> write_report(const Reproduction& reproduction,
                                                const nlohmann::json& summary,
                                                const ReportOptions& options) {
  const fs::path out = options.out_dir.empty() ? fs::path("results") : fs::path(options.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return Error{fmt::format("{}: cannot create the folder: {}", out.string(), ec.message())};
  std::vector<std::string> written;

  for (std::size_t e = 0; e < reproduction.experiments.size(); ++e) {
    auto status = write_file(out / (reproduction.experiments[e].id + ".csv"),
                             experiment_csv(reproduction, e), &written);
    if (!status) return status.error();
  }
  if (auto status = write_file(out / "summary.json", summary.dump(2) + "\n", &written); !status) {
    return status.error();
  }
  if (!options.figures) return written;

  const fs::path figures = out / "figures";
  fs::create_directories(figures, ec);
  if (ec)
    return Error{fmt::format("{}: cannot create the folder: {}", figures.string(), ec.message())};
  const bool have_gnuplot = gnuplot_on_path();
  std::map<std::string, std::string> png_base64;
  for (std::size_t e = 0; e < reproduction.experiments.size(); ++e) {
    const auto f = figure_data(reproduction, e);
    if (!have_gnuplot) {
      return Error{
          fmt::format("figure {}: gnuplot is not on PATH (install gnuplot-nox, or skip "
                      "the figures and the report)",
                      f.name)};
    }
    for (const auto& [ext, text] :
         {std::pair{".dat", figure_dat(f)}, std::pair{".gp", figure_script(f)}}) {
      if (auto status = write_file(figures / (f.name + ext), text, &written); !status) {
        return status.error();
      }
    }
    std::map<std::string, std::string> images;
    if (auto status = run_gnuplot(figures, f.name, &images, &written); !status) {
      return status.error();
    }
    png_base64[f.name] = base64(images[".png"]);
  }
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
