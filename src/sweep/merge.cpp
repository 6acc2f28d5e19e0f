// merge: every shard of a grid into sweep.csv and sweep.json, the same bytes for any split.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <map>
#include <regex>
#include <set>
#include <system_error>
#include <thread>

#include "core/output_file.hpp"
#include "report/report.hpp"
#include "sweep/sweep.hpp"
#include "sweep/sweep_internal.hpp"

namespace staygo::sweep {

namespace fs = std::filesystem;

namespace {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out(1, '"');
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string sweep_csv(const Grid& grid, const std::vector<std::vector<double>>& values) {
  std::string out = "cell";
  for (const auto& a : grid.axes) {
    out += ',';
    out += csv_field(a.name);
  }
  for (auto m : grid.metrics) out += fmt::format(",{}", to_string(m));
  out += "\n";
  for (std::size_t c = 0; c < values.size(); ++c) {
    const auto indices = grid.value_indices(c);
    out += fmt::format("{}", c);
    for (std::size_t a = 0; a < grid.axes.size(); ++a) {
      out += ',';
      out += csv_field(grid.axes[a].labels[indices[a]]);
    }
    for (double v : values[c]) out += fmt::format(",{:.6f}", v);
    out += "\n";
  }
  return out;
}

nlohmann::ordered_json sweep_json(const Grid& grid,
                                  const std::vector<std::vector<double>>& values) {
  nlohmann::ordered_json j;
  j["grid_hash"] = hash_text(grid);
  j["cells"] = values.size();
  j["traces"] = grid.traces;
  j["days"] = grid.days;
  j["metric_days"] = {grid.first_metric_day, grid.last_metric_day};
  j["baseline"] = grid.baseline
                      ? nlohmann::ordered_json(std::string(policies::to_string(*grid.baseline)))
                      : nlohmann::ordered_json(nullptr);
  auto& axes = j["axes"] = nlohmann::ordered_json::array();
  for (const auto& a : grid.axes)
    axes.push_back({{"name", a.name}, {"setting", a.qualified}, {"values", a.labels}});
  std::vector<std::string> metrics;
  for (auto m : grid.metrics) metrics.emplace_back(to_string(m));
  j["metrics"] = metrics;
  auto& results = j["results"] = nlohmann::ordered_json::array();
  for (std::size_t c = 0; c < values.size(); ++c) {
    const auto indices = grid.value_indices(c);
    nlohmann::ordered_json row;
    row["cell"] = c;
    for (std::size_t a = 0; a < grid.axes.size(); ++a)
      row[grid.axes[a].name] = grid.axes[a].labels[indices[a]];
    for (std::size_t m = 0; m < metrics.size(); ++m) row[metrics[m]] = values[c][m];
    results.push_back(std::move(row));
  }
  return j;
}

Status write_figures(const fs::path& dir, const Grid& grid,
                     const std::vector<std::vector<double>>& values, int jobs, bool png,
                     std::vector<std::string>* written) {
  const auto figures = sweep_figures(grid, values, png);
  if (figures.empty()) return Ok{};
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    return Error{ErrorCode::io_error,
                 fmt::format("{}: cannot create the folder: {}", dir.string(), ec.message())};
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    return Error{ErrorCode::not_found,
                 "figures: gnuplot is not on PATH (install gnuplot-nox, or merge --no-figures)"};
  for (const auto& f : figures) {
    for (const auto& [ext, text] : {std::pair{".dat", &f.dat}, std::pair{".gp", &f.script}}) {
      const auto path = dir / (f.name + ext);
      if (auto ok = write_output_file(path, *text); !ok)
        return Error{ErrorCode::io_error, ok.error().message};
      written->push_back(path.string());
    }
  }
  // gnuplot processes in parallel, each figure's status and files in its own slot.
  std::vector<Status> status(figures.size(), Ok{});
  std::vector<std::map<std::string, std::string>> images(figures.size());
  std::vector<std::vector<std::string>> files(figures.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < figures.size(); i = next++)
      status[i] = report::run_gnuplot(dir, figures[i].name, png, &images[i], &files[i]);
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::max(1, jobs); ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < figures.size(); ++i) {
    if (!status[i]) return Error{ErrorCode::io_error, status[i].error().message};
    written->insert(written->end(), files[i].begin(), files[i].end());
  }
  return Ok{};
}

}  // namespace

Expected<std::vector<std::string>> merge(const fs::path& dir, const MergeOptions& options) {
  const fs::path grid_file = dir / "grid.toml";
  if (!fs::exists(grid_file))
    return Error{ErrorCode::not_found,
                 fmt::format("{}: no grid.toml: not a sweep's folder (run staygo sweep GRID.toml "
                             "--out {} first)",
                             dir.string(), dir.string())};
  auto grid = load_grid(grid_file);
  if (!grid) return grid.error();
  // The splits present: N of every shard-I-of-N.tsv.
  const std::regex name(R"(shard-(\d+)-of-(\d+)\.tsv)");
  std::map<int, std::set<int>> splits;  // N -> the I present
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir / "shards", ec)) {
    std::smatch m;
    const std::string file = entry.path().filename().string();
    if (!std::regex_match(file, m, name)) continue;
    splits[std::stoi(m[2].str())].insert(std::stoi(m[1].str()));
  }
  if (splits.empty())
    return Error{ErrorCode::not_found,
                 fmt::format("{}: no shard results (staygo sweep {} --out {} [--shard I/N])",
                             (dir / "shards").string(), grid_file.string(), dir.string())};
  // The first complete split; else the one with the most shards present, its missing named.
  std::vector<std::vector<double>> values(grid->cell_count());
  std::string missing_report;
  std::size_t best_present = 0;
  for (const auto& [count, present] : splits) {
    std::vector<std::string> missing;
    std::string reason;
    for (int i = 0; i < count; ++i) {
      const ShardId shard{i, count};
      if (auto ok = read_shard(*grid, shard_file(dir, shard), shard, &values); !ok) {
        missing.push_back(fmt::format("{}/{}", i, count));
        if (reason.empty() && ok.error().code != ErrorCode::not_found)
          reason = fmt::format(" ({})", ok.error().message);
      }
    }
    if (missing.empty()) {
      std::vector<std::string> written;
      const auto csv = dir / "sweep.csv";
      if (auto ok = write_output_file(csv, sweep_csv(*grid, values)); !ok)
        return Error{ErrorCode::io_error, ok.error().message};
      written.push_back(csv.string());
      const auto json = dir / "sweep.json";
      if (auto ok = write_output_file(json, sweep_json(*grid, values).dump(1) + "\n"); !ok)
        return Error{ErrorCode::io_error, ok.error().message};
      written.push_back(json.string());
      if (options.figures) {
        if (auto ok =
                write_figures(dir / "figures", *grid, values, options.jobs, options.png, &written);
            !ok)
          return ok.error();
      }
      return written;
    }
    if (present.size() >= best_present) {
      best_present = present.size();
      missing_report = fmt::format(
          "{}: shard{} {} missing or incomplete{}; rerun: staygo sweep {} --out {} --shard {}",
          dir.string(), missing.size() > 1 ? "s" : "", fmt::join(missing, ", "), reason,
          grid_file.string(), dir.string(), missing.front());
    }
  }
  return Error{ErrorCode::not_found, missing_report};
}

}  // namespace staygo::sweep
