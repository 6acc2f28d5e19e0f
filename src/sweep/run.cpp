// Shards and cells: the cost-balanced split, flying one cell, a shard's result file.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>
#include <queue>
#include <system_error>
#include <thread>

#include "benchmark/benchmark.hpp"
#include "core/output_file.hpp"
#include "core/splitmix64.hpp"
#include "core/text.hpp"
#include "flight/flight_model.hpp"
#include "mission/plan_io.hpp"
#include "policies/registry.hpp"
#include "sim/campaign.hpp"
#include "sim/mission_setup.hpp"
#include "sim/scenario.hpp"
#include "sweep/sweep.hpp"
#include "sweep/sweep_internal.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

#ifndef STAYGO_VERSION
#define STAYGO_VERSION "unknown"
#endif

namespace staygo::sweep {

namespace fs = std::filesystem;

std::string_view version() { return STAYGO_VERSION; }

std::string hash_text(const Grid& grid) { return fmt::format("{:016x}", grid.hash); }

// ---- shards ------------------------------------------------------------------------------

namespace {

Expected<int> whole(std::string_view text, std::string_view what) {
  int value = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end)
    return Error{ErrorCode::invalid_input,
                 fmt::format("{} '{}' is not a whole number", what, text)};
  return value;
}

}  // namespace

Expected<ShardId> parse_shard(std::string_view text) {
  const auto slash = text.find('/');
  if (slash == std::string_view::npos)
    return Error{ErrorCode::invalid_input,
                 fmt::format("'{}': write I/N (shard I of N, 0 <= I < N) or auto", text)};
  auto i = whole(text.substr(0, slash), "I");
  if (!i) return i.error();
  auto n = whole(text.substr(slash + 1), "N");
  if (!n) return n.error();
  if (*n < 1 || *n > 100000)
    return Error{ErrorCode::invalid_input, fmt::format("N = {} is outside 1..100000", *n)};
  if (*i < 0 || *i >= *n)
    return Error{ErrorCode::invalid_input, fmt::format("I = {} is outside 0..{}", *i, *n - 1)};
  return ShardId{*i, *n};
}

Expected<ShardId> shard_from_environment(const std::function<const char*(const char*)>& getenv) {
  const auto read = [&](const char* name) -> Expected<std::optional<int>> {
    const char* v = getenv(name);
    if (v == nullptr || *v == '\0') return std::optional<int>();
    auto n = whole(v, name);
    if (!n) return n.error();
    return std::optional<int>(*n);
  };
  auto id = read("SLURM_ARRAY_TASK_ID");
  auto count = read("SLURM_ARRAY_TASK_COUNT");
  auto min = read("SLURM_ARRAY_TASK_MIN");
  auto max = read("SLURM_ARRAY_TASK_MAX");
  for (const auto* e : {&id, &count, &min, &max})
    if (!*e) return e->error();
  if (!*id)
    return Error{ErrorCode::invalid_input,
                 "auto: SLURM_ARRAY_TASK_ID is not set (not a Slurm array task)"};
  const int first = min->value_or(0);
  int n = 0;
  if (*count) {
    n = **count;
  } else if (*max) {
    n = **max - first + 1;
  } else {
    return Error{ErrorCode::invalid_input,
                 "auto: neither SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MAX is set"};
  }
  if (*max && *count && **max - first + 1 != **count)
    return Error{ErrorCode::invalid_input,
                 fmt::format("auto: the array {}-{} has {} tasks: give it a step of 1", first,
                             **max, **count)};
  return parse_shard(fmt::format("{}/{}", **id - first, n));
}

namespace {

// Missions of a static policy per mission of `kind`, as measured (README: "Cost balance").
double policy_weight(policies::PolicyKind kind) {
  using policies::PolicyKind;
  switch (kind) {
    case PolicyKind::learned:
    case PolicyKind::adaptive:
      return 6.5;
    case PolicyKind::perceptron:
      return 12;
    default:
      return 1;
  }
}

}  // namespace

double estimated_cost(const Grid& grid, std::size_t cell) {
  const auto indices = grid.value_indices(cell);
  policies::PolicyKind kind = grid.base.policy.policy;
  if (auto a = grid.axis_index("policy.policy")) {
    policies::PolicySettings p;
    (void)policies::policy_settings().set(p, "policy", grid.axes[*a].values[indices[*a]]);
    kind = p.policy;
  }
  std::size_t pois = grid.plan_pois.empty() ? 50 : grid.plan_pois.front();
  if (auto a = grid.axis_index("mission.plan"); a && indices[*a] < grid.plan_pois.size())
    pois = grid.plan_pois[indices[*a]];
  // The policy's missions and the oracle's on the same events; the baseline's and its oracle's.
  double per_day = policy_weight(kind) + 1;
  if (grid.baseline) per_day += policy_weight(*grid.baseline) + 1;
  return static_cast<double>(grid.traces) * grid.days * per_day * static_cast<double>(pois);
}

std::vector<std::size_t> shard_cells(const Grid& grid, ShardId shard) {
  const std::size_t n = grid.cell_count();
  if (shard.count == 1) {
    std::vector<std::size_t> all(n);
    std::iota(all.begin(), all.end(), std::size_t{0});
    return all;
  }
  std::vector<double> cost(n);
  for (std::size_t c = 0; c < n; ++c) cost[c] = estimated_cost(grid, c);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Longest processing time first: the costliest cell to the least loaded shard. Cells of equal
  // estimated cost are taken in an order scrambled by SplitMix64 of their index (then by index),
  // so that what the estimate leaves out (memory H, procT) does not alias with the axes' order
  // (dealing a product's cells in turn would give one shard every other memory value). Ties
  // between shards go to the lower one: every shard computes the same split.
  std::vector<std::uint64_t> scramble(n);
  for (std::size_t c = 0; c < n; ++c) scramble[c] = SplitMix64(c).next();
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (cost[a] != cost[b]) return cost[a] > cost[b];
    if (scramble[a] != scramble[b]) return scramble[a] < scramble[b];
    return a < b;
  });
  using Load = std::pair<double, int>;
  std::priority_queue<Load, std::vector<Load>, std::greater<>> loads;
  for (int s = 0; s < shard.count; ++s) loads.emplace(0.0, s);
  std::vector<std::size_t> mine;
  for (const auto c : order) {
    auto [load, s] = loads.top();
    loads.pop();
    if (s == shard.index) mine.push_back(c);
    loads.emplace(load + cost[c], s);
  }
  std::sort(mine.begin(), mine.end());
  return mine;
}

// ---- one cell ----------------------------------------------------------------------------

namespace {

// The flight model's answers kept per question: cells that differ in procT (or the plan) ask
// the same legs again, and a kinematic leg is a 400 Hz integration. The answers are the
// model's own, so a memoised model flies exactly as the model does.
class MemoizedFlightModel final : public flight::FlightModel {
 public:
  explicit MemoizedFlightModel(std::unique_ptr<flight::FlightModel> model)
      : model_(std::move(model)) {}
  double takeoff_time_s() const override {
    if (!takeoff_s_) takeoff_s_ = model_->takeoff_time_s();
    return *takeoff_s_;
  }
  double land_time_s() const override {
    if (!land_s_) land_s_ = model_->land_time_s();
    return *land_s_;
  }
  double leg_time_s(double distance_m) const override {
    auto [at, added] = legs_.try_emplace(distance_m, 0.0);
    if (added) at->second = model_->leg_time_s(distance_m);
    return at->second;
  }
  double penalty_time_s(double leg_m, double proc_s) const override {
    auto [at, added] = penalties_.try_emplace({leg_m, proc_s}, 0.0);
    if (added) at->second = model_->penalty_time_s(leg_m, proc_s);
    return at->second;
  }
  std::string describe() const override { return model_->describe(); }
  Status check_takeoff() const override { return model_->check_takeoff(); }
  Status check_land() const override { return model_->check_land(); }
  Status check_leg(double distance_m) const override { return model_->check_leg(distance_m); }
  Status check_penalty(double leg_m, double proc_s) const override {
    return model_->check_penalty(leg_m, proc_s);
  }

 private:
  std::unique_ptr<flight::FlightModel> model_;
  mutable std::optional<double> takeoff_s_, land_s_;
  mutable std::map<double, double> legs_;
  mutable std::map<std::pair<double, double>, double> penalties_;
};

}  // namespace

// One worker's setup of the cell before, each part with the axis values it was made from.
struct CellCache {
  std::optional<std::string> plan_key;
  mission::Plan plan;
  std::optional<std::string> flight_key;
  std::unique_ptr<flight::FlightModel> flight;
  std::optional<std::string> mission_key;
  std::unique_ptr<sim::MissionSetup> mission;
  std::optional<std::string> world_key;
  std::optional<world::World> world;
  std::vector<world::Trace> traces;
  std::optional<std::string> start_key;
  double start_clock_s = 0;
};

void CellCacheDeleter::operator()(CellCache* cache) const { delete cache; }

std::unique_ptr<CellCache, CellCacheDeleter> make_cell_cache() {
  return std::unique_ptr<CellCache, CellCacheDeleter>(new CellCache());
}

namespace {

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// The value indices of the axes that decide a part of the setup, as a key.
std::string key_of(const Grid& grid, const std::vector<std::size_t>& indices,
                   const std::function<bool(const std::string&)>& decides) {
  std::string key;
  for (std::size_t a = 0; a < grid.axes.size(); ++a)
    if (decides(grid.axes[a].qualified)) key += fmt::format("{}:{},", a, indices[a]);
  return key;
}

Status prepare(const Grid& grid, const CellConfig& config, const std::vector<std::size_t>& indices,
               CellCache& cache) {
  const auto plan_key =
      key_of(grid, indices, [](const std::string& q) { return q == "mission.plan"; });
  const auto flight_key =
      key_of(grid, indices, [](const std::string& q) { return starts_with(q, "flight."); });
  const auto mission_key = key_of(grid, indices, [](const std::string& q) {
    return starts_with(q, "mission.") || starts_with(q, "flight.");
  });
  const auto world_key = key_of(grid, indices, [](const std::string& q) {
    return q == "mission.plan" || q == "run.world" || starts_with(q, kWorldParameterPrefix);
  });
  const auto start_key = mission_key + "|" + world_key + "|" + config.run.scenario;
  if (cache.plan_key != plan_key) {
    cache.mission_key.reset();
    cache.world_key.reset();
    auto plan = mission::load_plan(config.setup.plan);
    if (!plan) return plan.error();
    cache.plan = std::move(*plan);
    cache.plan_key = plan_key;
  }
  if (cache.flight_key != flight_key) {
    cache.mission_key.reset();
    auto model = app::make_flight_model(config.setup);
    if (!model) return model.error();
    cache.flight = std::make_unique<MemoizedFlightModel>(std::move(*model));
    cache.flight_key = flight_key;
  }
  if (cache.mission_key != mission_key) {
    cache.start_key.reset();
    auto made = sim::MissionSetup::make(cache.plan, *cache.flight, config.setup.tasks);
    if (!made) return made.error();
    cache.mission = std::move(*made);
    cache.mission_key = mission_key;
  }
  if (cache.world_key != world_key) {
    cache.start_key.reset();
    auto w = world::load_world(config.run.world, cache.plan, config.run.world_parameters);
    if (!w) return w.error();
    cache.world = w->extended(grid.days);
    cache.traces.clear();
    for (int k = 0; k < grid.traces; ++k)
      cache.traces.push_back(world::generate_trace(*cache.world, static_cast<std::uint64_t>(k)));
    cache.world_key = world_key;
  }
  if (cache.start_key != start_key) {
    auto scenario = sim::find_scenario(config.setup.scenarios, config.run.scenario);
    if (!scenario) return scenario.error();
    auto start = sim::scenario_start_clock_s(*scenario, *cache.mission, *cache.world);
    if (!start) return start.error();
    cache.start_clock_s = *start;
    cache.start_key = start_key;
  }
  return Ok{};
}

// Every trace's campaign of `settings`' policy.
Expected<benchmark::BenchCell> fly(const Grid& grid, policies::PolicySettings settings,
                                   const CellConfig& config, CellCache& cache, double& seconds) {
  settings.learner = config.setup.learning;
  benchmark::BenchCell out;
  out.start_clock_s = cache.start_clock_s;
  for (int k = 0; k < grid.traces; ++k) {
    auto policy = policies::make_policy(settings, *cache.world);
    if (!policy) return policy.error();
    sim::CampaignRequest request;
    request.start_clock_s = cache.start_clock_s;
    request.trace_index = k;
    request.last_day = grid.days - 1;
    const auto t0 = std::chrono::steady_clock::now();
    out.by_trace.push_back(sim::run_campaign(*cache.mission, *cache.world,
                                             cache.traces[static_cast<std::size_t>(k)], **policy,
                                             request));
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return out;
}

}  // namespace

Expected<CellResult> run_cell(const Grid& grid, std::size_t cell, CellCache& cache) {
  const auto indices = grid.value_indices(cell);
  auto config = grid.cell_config(cell);
  if (!config) return config.error();
  const auto named = [&](const Error& e) {
    std::string values;
    for (std::size_t a = 0; a < grid.axes.size(); ++a)
      values += fmt::format("{}{} = {}", values.empty() ? "" : ", ", grid.axes[a].name,
                            grid.axes[a].labels[indices[a]]);
    return Error{e.code, fmt::format("{}: cell {} ({}): {}", grid.source, cell, values, e.message)};
  };
  if (auto ok = prepare(grid, *config, indices, cache); !ok) return named(ok.error());
  CellResult result;
  result.cell = cell;
  auto flown = fly(grid, config->policy, *config, cache, result.campaign_s);
  if (!flown) return named(flown.error());
  std::optional<benchmark::BenchCell> baseline;
  if (grid.baseline) {
    auto settings = config->policy;
    settings.policy = *grid.baseline;
    auto b = fly(grid, settings, *config, cache, result.campaign_s);
    if (!b) return named(b.error());
    baseline = std::move(*b);
  }
  const int first = grid.first_metric_day, last = grid.last_metric_day;
  const auto m = benchmark::range_metrics({&*flown}, first, last);
  for (const auto metric : grid.metrics) {
    double v = 0;
    switch (metric) {
      case Metric::mean_ri:
        v = m.mean_ri_percent;
        break;
      case Metric::median_ri:
        v = m.median_ri_percent;
        break;
      case Metric::p95_ri:
        v = m.p95_ri_percent;
        break;
      case Metric::worst_ri:
        v = m.max_ri_percent;
        break;
      case Metric::gain: {
        // The mission time saved over the baseline's on the same events, in % of its time.
        double sum = 0;
        std::size_t n = 0;
        for (std::size_t k = 0; k < flown->by_trace.size(); ++k) {
          const auto& rows = flown->by_trace[k];
          const auto& base_rows = baseline->by_trace[k];
          for (std::size_t d = 0; d < rows.size(); ++d) {
            if (rows[d].day < first || rows[d].day > last) continue;
            sum += 100.0 * (base_rows[d].mission_time_s - rows[d].mission_time_s) /
                   base_rows[d].mission_time_s;
            ++n;
          }
        }
        v = n ? sum / static_cast<double>(n) : 0;
        break;
      }
      case Metric::resets: {
        // Resets per trace over the metric days.
        std::size_t resets = 0;
        for (const auto& rows : flown->by_trace)
          for (const auto& row : rows)
            if (row.day >= first && row.day <= last && row.reset) ++resets;
        v = static_cast<double>(resets) / static_cast<double>(grid.traces);
        break;
      }
    }
    result.values.push_back(v);
  }
  return result;
}

// ---- a shard's file ----------------------------------------------------------------------

fs::path shard_file(const fs::path& dir, ShardId shard) {
  return dir / "shards" / fmt::format("shard-{}-of-{}.tsv", shard.index, shard.count);
}

namespace {

std::string manifest_line(const Grid& grid, ShardId shard, std::size_t cells) {
  nlohmann::ordered_json m;
  m["staygo_sweep_shard"] = 1;
  m["grid_hash"] = hash_text(grid);
  m["shard"] = shard.index;
  m["shards"] = shard.count;
  m["cells"] = cells;
  std::vector<std::string> metrics;
  for (auto metric : grid.metrics) metrics.emplace_back(to_string(metric));
  m["metrics"] = metrics;
  m["staygo_version"] = std::string(version());
  return m.dump() + "\n";
}

std::vector<std::string_view> split_tabs(std::string_view line) {
  std::vector<std::string_view> out;
  for (std::size_t at = 0;;) {
    const auto tab = line.find('\t', at);
    out.push_back(
        line.substr(at, tab == std::string_view::npos ? std::string_view::npos : tab - at));
    if (tab == std::string_view::npos) return out;
    at = tab + 1;
  }
}

std::string cell_line(const CellResult& r) {
  std::string line = fmt::format("{}", r.cell);
  // Shortest text that reads back to the same double: merge writes the same bytes.
  for (double v : r.values) line += fmt::format("\t{}", v);
  line += "\n";
  return line;
}

}  // namespace

Status read_shard(const Grid& grid, const fs::path& file, ShardId shard,
                  std::vector<std::vector<double>>* values) {
  std::ifstream in(file);
  if (!in) return Error{ErrorCode::not_found, fmt::format("{}: missing", file.string())};
  const auto bad = [&](const std::string& what) {
    return Error{ErrorCode::invalid_input, fmt::format("{}: {}", file.string(), what)};
  };
  std::string line;
  if (!std::getline(in, line)) return bad("empty");
  nlohmann::json m = nlohmann::json::parse(line, nullptr, false);
  if (m.is_discarded() || !m.is_object() || !m.contains("grid_hash"))
    return bad("no manifest on its first line");
  if (m.value("grid_hash", std::string()) != hash_text(grid))
    return bad(fmt::format("made from another grid (hash {}, this grid {})",
                           m.value("grid_hash", std::string()), hash_text(grid)));
  if (m.value("shard", -1) != shard.index || m.value("shards", -1) != shard.count)
    return bad("its manifest names another shard");
  const auto cells = shard_cells(grid, shard);
  if (m.value("cells", std::size_t{0}) != cells.size())
    return bad(fmt::format("its manifest says {} cells, the grid's shard has {}",
                           m.value("cells", std::size_t{0}), cells.size()));
  std::size_t i = 0;
  while (std::getline(in, line)) {
    if (line.rfind("end\t", 0) == 0) {
      if (i != cells.size() || line != fmt::format("end\t{}", cells.size()))
        return bad("its end line does not match its cells");
      if (std::getline(in, line)) return bad("text after its end line");
      return Ok{};
    }
    const auto fields = split_tabs(line);
    if (i >= cells.size() || fields.size() != grid.metrics.size() + 1 ||
        fields[0] != std::to_string(cells[i]))
      return bad(fmt::format("line {}: not the result of cell {}", i + 2,
                             i < cells.size() ? cells[i] : cells.size()));
    if (values) {
      auto& slot = (*values)[cells[i]];
      slot.clear();
      for (std::size_t f = 1; f < fields.size(); ++f) {
        double v = 0;
        const auto& t = fields[f];
        const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || ptr != t.data() + t.size())
          return bad(fmt::format("line {}: '{}' is not a number", i + 2, t));
        slot.push_back(v);
      }
    }
    ++i;
  }
  return bad("incomplete (no end line)");
}

Status check_shard(const Grid& grid, const fs::path& file, ShardId shard) {
  return read_shard(grid, file, shard, nullptr);
}

Expected<ShardRun> run_shard(const Grid& grid, const fs::path& dir, ShardId shard, int jobs,
                             const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(dir / "shards", ec);
  if (ec)
    return Error{ErrorCode::io_error, fmt::format("{}: cannot create the folder: {}",
                                                  (dir / "shards").string(), ec.message())};
  // The grid beside its results, so merge reads the same grid; another grid's folder is refused.
  const fs::path grid_copy = dir / "grid.toml";
  if (fs::exists(grid_copy)) {
    std::ifstream in(grid_copy, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text != grid.text)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}: holds the results of another grid ({} differs from {}); use "
                               "another --out",
                               dir.string(), grid_copy.string(), grid.source)};
  } else if (auto ok = write_output_file(grid_copy, grid.text); !ok) {
    return Error{ErrorCode::io_error, ok.error().message};
  }
  ShardRun run;
  const auto file = shard_file(dir, shard);
  const auto cells = shard_cells(grid, shard);
  run.cells = cells.size();
  // A run of this shard killed on this host left its temporary: this run replaces it.
  auto removed = remove_stale_temporaries(file);
  if (!removed) return removed.error();
  run.stale_temporaries_removed = *removed;
  if (fs::exists(file) && check_shard(grid, file, shard)) {
    run.skipped = true;
    return run;
  }
  auto out = StreamedOutputFile::create(file);
  if (!out) return out.error();
  if (auto ok = out->write(manifest_line(grid, shard, cells.size())); !ok) return ok.error();

  // Threads take cells in order; results are written in order as they become contiguous.
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::map<std::size_t, CellResult> done;
  std::size_t written = 0;
  std::optional<Error> failure;
  std::atomic<bool> failed{false};
  auto worker = [&] {
    auto cache = make_cell_cache();
    for (std::size_t i = next++; i < cells.size() && !failed; i = next++) {
      auto result = run_cell(grid, cells[i], *cache);
      std::lock_guard lock(mutex);
      if (!result) {
        if (!failure) failure = result.error();
        failed = true;
        return;
      }
      run.campaign_s += result->campaign_s;
      done.emplace(i, std::move(*result));
      while (!done.empty() && done.begin()->first == written) {
        if (auto ok = out->write(cell_line(done.begin()->second)); !ok) {
          if (!failure) failure = ok.error();
          failed = true;
          return;
        }
        done.erase(done.begin());
        ++written;
        if (progress) progress(written, cells.size());
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::max(1, jobs); ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (failure) return *failure;
  if (cells.empty() && progress) progress(0, 0);
  if (auto ok = out->write(fmt::format("end\t{}\n", cells.size())); !ok) return ok.error();
  if (auto ok = out->commit(); !ok) return ok.error();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return run;
}

}  // namespace staygo::sweep
