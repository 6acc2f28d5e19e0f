#include "report/report.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "report/report_rows.hpp"

namespace staygo::experiments {

// Declared in report.hpp: the benchmark's output uses it too.
Status write_file(const std::filesystem::path& path, const std::string& text,
                  std::vector<std::string>* written) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Error{fmt::format("{}: cannot open for writing", path.string())};
  out << text;
  out.close();
  if (!out) return Error{fmt::format("{}: write failed", path.string())};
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

}  // namespace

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
  std::vector<Status> figure_status;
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
    figure_status.assign(figure_list.size(), Ok{});
    for (std::size_t i = 0; i < figure_list.size(); ++i) {
      gnuplots.emplace_back(
          [&, i] { figure_status[i] = run_gnuplot(figures, figure_list[i].name); });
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
  for (std::size_t i = 0; i < figure_list.size(); ++i) {
    const auto& f = figure_list[i];
    if (!figure_status[i]) return figure_status[i].error();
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
