#include "benchmark/benchmark.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "benchmark/external.hpp"
#include "core/text.hpp"
#include "mission/plan_io.hpp"
#include "policies/registry.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::benchmark {

namespace {

std::optional<Error> check_external_name(const std::string& name,
                                         const std::vector<std::string>& taken) {
  const bool well_formed =
      !name.empty() && name.size() <= 40 && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
      });
  if (!well_formed)
    return Error{ErrorCode::invalid_input,
                 fmt::format("--external: '{}' is not a policy name (letters, digits, _ and -, "
                             "at most 40)",
                             quote_value(name))};
  if (name == "oracle" || std::find(taken.begin(), taken.end(), name) != taken.end())
    return Error{ErrorCode::invalid_input, fmt::format("--external: the name '{}' is taken", name)};
  return std::nullopt;
}

// An external policy's cells, from its file: each mission scored against the oracle flown on
// the same events by the first flown policy's campaign (the oracle is the same for every
// policy of a world, scenario, trace and day).
Status fill_external(BenchResult& out, std::size_t policy) {
  const std::string& file = out.policy_sources[policy];
  auto missions = read_external_missions(file);
  if (!missions) return missions.error();
  for (std::size_t w = 0; w < out.worlds.size(); ++w) {
    for (std::size_t s = 0; s < out.scenarios.size(); ++s) {
      const BenchCell& flown = out.cell(w, s, 0);
      BenchCell& cell = out.cells[(w * out.scenarios.size() + s) * out.policies.size() + policy];
      for (std::size_t k = 0; k < flown.by_trace.size(); ++k) {
        for (const sim::DayRow& oracle : flown.by_trace[k]) {
          const auto it =
              missions->find({out.worlds[w], out.scenarios[s], oracle.trace, oracle.day});
          if (it == missions->end())
            return Error{ErrorCode::invalid_input,
                         fmt::format("{}: no mission for world {}, scenario {}, trace {}, day {} "
                                     "(the benchmark needs traces 0-{} and days 0-{} of every "
                                     "world and scenario it flies)",
                                     file, out.worlds[w], out.scenarios[s], oracle.trace,
                                     oracle.day, out.traces - 1, out.days - 1)};
          const ExternalMission& m = it->second;
          sim::DayRow row = oracle;
          row.mission_time_s = m.mission_time_s;
          row.ri_percent = sim::relative_increase_percent(m.mission_time_s, oracle.oracle_time_s);
          row.daily_penalty_s = m.daily_penalty_s;
          row.reset = m.reset;
          row.go_count = m.go_count;
          row.event_count = m.event_count;
          cell.by_trace[k].push_back(row);
        }
      }
    }
  }
  return Ok{};
}

}  // namespace

Expected<BenchResult> run_benchmark(const BenchRequest& request) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (request.traces < 1) return Error{ErrorCode::invalid_input, "--traces: at least 1 trace"};
  if (request.days < 2)
    return Error{ErrorCode::invalid_input, "--days: at least 2 days (day 0 is not scored)"};
  const auto& setup = request.setup;
  BenchResult out;
  out.traces = request.traces;
  out.days = request.days;
  out.jobs = std::max(1, request.jobs);

  auto plan = mission::load_plan(setup.plan);
  if (!plan) return app::at_setting(setup, "mission.plan", plan.error());
  auto model = app::make_flight_model(setup, request.params_file, setup.calibration_file);
  if (!model) return model.error();

  std::vector<std::string> world_names = request.worlds;
  if (world_names.empty()) world_names = world::builtin_world_names();
  std::vector<world::World> worlds;
  for (const auto& name : world_names) {
    auto w = world::load_world(name, *plan);
    if (!w) return w.error();
    out.change_days.push_back(w->change_day());
    out.worlds.push_back(w->name());
    worlds.push_back(w->extended(request.days));
  }

  std::vector<const policies::PolicyDescriptor*> kinds;
  if (request.policies.empty()) {
    for (const auto& p : policies::registered_policies())
      if (p.benchmarked) kinds.push_back(&p);
  } else {
    for (const auto& name : request.policies) {
      const auto* p = policies::find_policy(name);
      if (!p)
        return Error{ErrorCode::invalid_input, fmt::format("--policies: unknown policy '{}' ({})",
                                                           name, policies::policy_names())};
      kinds.push_back(p);
    }
  }
  for (const auto* k : kinds) {
    out.policies.emplace_back(k->name);
    out.policy_sources.emplace_back();
  }
  for (const auto& e : request.external) {
    if (auto bad = check_external_name(e.name, out.policies)) return *bad;
    out.policies.push_back(e.name);
    out.policy_sources.push_back(e.csv_file);
  }

  auto made = sim::MissionSetup::make(*plan, **model, setup.tasks);
  if (!made) return made.error();
  std::unique_ptr<sim::MissionSetup> mission_setup = std::move(*made);
  for (const auto& s : setup.scenarios) out.scenarios.push_back(s.name);

  // Cells, world-major; each scenario's start clock from day 0 of its world (its first phase).
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    for (std::size_t s = 0; s < setup.scenarios.size(); ++s) {
      auto start = sim::scenario_start_clock_s(setup.scenarios[s], *mission_setup, worlds[w]);
      if (!start) return start.error();
      for (std::size_t p = 0; p < out.policies.size(); ++p) {
        BenchCell cell;
        cell.world = w;
        cell.scenario = s;
        cell.policy = p;
        cell.start_clock_s = *start;
        cell.by_trace.resize(static_cast<std::size_t>(request.traces));
        out.cells.push_back(std::move(cell));
      }
    }
  }

  // Traces per world, shared by its cells.
  std::vector<std::vector<world::Trace>> traces(worlds.size());
  for (std::size_t w = 0; w < worlds.size(); ++w)
    for (int k = 0; k < request.traces; ++k)
      traces[w].push_back(world::generate_trace(worlds[w], static_cast<std::uint64_t>(k)));

  // Every flown (cell, trace) is one task; the external policies' cells are filled after.
  std::vector<std::size_t> flown_cells;
  for (std::size_t c = 0; c < out.cells.size(); ++c)
    if (out.cells[c].policy < kinds.size()) flown_cells.push_back(c);
  const auto trace_count = static_cast<std::size_t>(request.traces);
  const std::size_t total = flown_cells.size() * trace_count;
  // Every policy of a (world, scenario) is compared with the same oracle campaign per trace.
  sim::SharedOracle oracle(worlds.size() * setup.scenarios.size() * trace_count);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::string failure;
  std::mutex failure_mutex;
  std::exception_ptr broken;
  auto worker = [&] {
    for (std::size_t task = next++; task < total && !failed; task = next++) {
      BenchCell& cell = out.cells[flown_cells[task / trace_count]];
      const auto k = task % trace_count;
      const world::World& w = worlds[cell.world];
      try {
        const auto policy = kinds[cell.policy]->make_default({&w, setup.learning.seed});
        sim::CampaignRequest campaign;
        campaign.start_clock_s = cell.start_clock_s;
        campaign.trace_index = static_cast<int>(k);
        campaign.last_day = request.days - 1;
        const world::Trace& trace = traces[cell.world][k];
        const std::size_t oracle_key =
            (cell.world * setup.scenarios.size() + cell.scenario) * trace_count + k;
        cell.by_trace[k] =
            sim::run_campaign(*mission_setup, trace, *policy, campaign,
                              oracle.times(oracle_key, *mission_setup, w, trace, campaign));
      } catch (const std::logic_error&) {
        // A broken invariant is a bug, not a failed cell: thrown on after the join.
        std::lock_guard lock(failure_mutex);
        if (!broken) broken = std::current_exception();
        failed = true;
      } catch (const std::exception& e) {
        std::lock_guard lock(failure_mutex);
        failure = e.what();
        failed = true;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < out.jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (broken) std::rethrow_exception(broken);
  if (failed) return Error{ErrorCode::internal, failure};
  out.missions_flown = 2 * total * static_cast<std::size_t>(request.days);
  for (std::size_t e = 0; e < request.external.size(); ++e) {
    auto filled = fill_external(out, kinds.size() + e);
    if (!filled) return filled.error();
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double at = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (values[hi] - values[lo]) * (at - static_cast<double>(lo));
}

CellMetrics cell_metrics(const BenchCell& cell) { return pooled_metrics({&cell}); }

CellMetrics pooled_metrics(const std::vector<const BenchCell*>& cells) {
  return range_metrics(cells, 1, std::numeric_limits<int>::max());
}

CellMetrics range_metrics(const std::vector<const BenchCell*>& cells, int first_day, int last_day) {
  CellMetrics m;
  std::size_t days = 0, traces = 0;
  for (const auto* cell : cells) {
    traces += cell->by_trace.size();
    for (const auto& trace : cell->by_trace) days = std::max(days, trace.size());
  }
  m.mean_ri_by_day.assign(days, 0.0);
  std::vector<double> ri, minutes;
  for (const auto* cell : cells) {
    for (const auto& trace : cell->by_trace) {
      for (const auto& row : trace) {
        m.mean_ri_by_day[static_cast<std::size_t>(row.day)] += row.ri_percent;
        if (row.day < first_day || row.day > last_day) continue;
        ri.push_back(row.ri_percent);
        minutes.push_back(row.mission_time_s / 60.0);
      }
    }
  }
  for (auto& v : m.mean_ri_by_day) v /= static_cast<double>(std::max<std::size_t>(1, traces));
  m.missions = ri.size();
  if (ri.empty()) return m;
  double sum = 0;
  for (double v : ri) sum += v;
  m.mean_ri_percent = sum / static_cast<double>(ri.size());
  m.median_ri_percent = quantile(ri, 0.5);
  m.p95_ri_percent = quantile(ri, 0.95);
  m.max_ri_percent = *std::max_element(ri.begin(), ri.end());
  m.median_time_min = quantile(std::move(minutes), 0.5);
  m.max_time_min = 0;
  for (const auto* cell : cells)
    for (const auto& trace : cell->by_trace)
      for (const auto& row : trace)
        if (row.day >= first_day && row.day <= last_day)
          m.max_time_min = std::max(m.max_time_min, row.mission_time_s / 60.0);
  return m;
}

}  // namespace staygo::benchmark
