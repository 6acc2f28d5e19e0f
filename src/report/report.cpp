#include "report/report.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "report/report_rows.hpp"

namespace staygo::experiments {

namespace {

namespace fs = std::filesystem;

Status write_file(const fs::path& path, const std::string& text,
                  std::vector<std::string>* written) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Error{fmt::format("{}: cannot open for writing", path.string())};
  out << text;
  out.close();
  if (!out) return Error{fmt::format("{}: write failed", path.string())};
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

// Runs the figure's script in its folder; the error names the figure and quotes gnuplot.
Status run_gnuplot(const fs::path& dir, const std::string& name) {
  const fs::path log = dir / (name + ".gnuplot.log");
  const std::string cmd =
      fmt::format("cd {} && gnuplot {} >{} 2>&1", shell_quote(dir.string()),
                  shell_quote(name + ".gp"), shell_quote(log.filename().string()));
  const int status = std::system(cmd.c_str());
  const auto output = read_file(log).value_or("");
  std::error_code ignored;
  fs::remove(log, ignored);
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string first =
        output.substr(0, output.find_first_of('\n', output.find_first_not_of('\n')));
    return Error{fmt::format("figure {}: gnuplot failed (status {}){}", name,
                             WIFEXITED(status) ? WEXITSTATUS(status) : status,
                             first.empty() ? "" : ": " + first)};
  }
  for (const char* ext : {".png", ".svg"}) {
    std::error_code ec;
    if (fs::file_size(dir / (name + ext), ec) == 0 || ec) {
      return Error{fmt::format("figure {}: gnuplot wrote no {}", name, ext)};
    }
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
    if (auto status = run_gnuplot(figures, f.name); !status) return status.error();
    const auto png = read_file(figures / (f.name + ".png"));
    if (!png) return Error{fmt::format("figure {}: cannot read {}.png", f.name, f.name)};
    png_base64[f.name] = base64(*png);
    written.push_back((figures / (f.name + ".png")).string());
    written.push_back((figures / (f.name + ".svg")).string());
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
