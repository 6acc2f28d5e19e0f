#pragma once
// What staygo bench writes: a tidy CSV (bench.csv), the metrics (bench.json), figures drawn by
// gnuplot (one per world: mean RI per day, a line per policy, a panel per scenario; one of the
// median and worst case per policy and world) and report.md, whose ranking section says per
// world which policy beats which and by how much. All text is a pure function of the result.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "benchmark/benchmark.hpp"
#include "core/expected.hpp"

namespace staygo::benchmark {

std::string bench_csv(const BenchResult& result);
nlohmann::json bench_json(const BenchResult& result);

// One gnuplot figure: its data file text and its script (reading <name>.dat, writing
// <name>.svg, and <name>.png when `png`, in its folder).
struct BenchFigure {
  std::string name;
  std::string caption;
  std::string dat;
  std::string script;
};
std::vector<BenchFigure> bench_figures(const BenchResult& result, bool png = false);

// report.md; `command` is the command line that made it.
std::string bench_report(const BenchResult& result, const nlohmann::json& metrics,
                         const std::vector<BenchFigure>& figures, const std::string& command,
                         bool with_figures);

struct BenchOutputOptions {
  std::string out_dir = "bench";
  bool figures = true;  // off: bench.csv and bench.json only
  bool png = false;     // on: each figure also as a PNG (report::image_extensions)
  std::string command;  // for the report
  int jobs = 1;         // gnuplot processes at once
};

// Files written, in order. A failed write is an error naming the file.
Expected<std::vector<std::string>> write_bench(const BenchResult& result,
                                               const BenchOutputOptions& options);

}  // namespace staygo::benchmark
