// The staygo Python module (_staygo; the package staygo wraps it, python/staygo): the
// simulator, the policies, the experience store's advisor, the reproduction and the benchmark
// of the C++ library, called through the same functions the staygo command calls. Long calls
// release the GIL; a policy written in Python takes it back for each of its calls.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <type_traits>
#include <variant>

#include "advisor/advisor.hpp"
#include "app/setup.hpp"
#include "benchmark/benchmark.hpp"
#include "benchmark/output.hpp"
#include "cli/missions.hpp"
#include "core/input_file.hpp"
#include "core/settings.hpp"
#include "core/text.hpp"
#include "experiments/reproduce.hpp"
#include "mission/plan_io.hpp"
#include "policies/policy_settings.hpp"
#include "policies/registry.hpp"
#include "policies/static_policies.hpp"
#include "python/options.hpp"
#include "python/python_policy.hpp"
#include "report/report.hpp"
#include "report/summary.hpp"
#include "storage/store.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace staygo::python {
namespace {

// nlohmann::json -> Python, through the json module (summaries are small).
py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

py::array_t<double> doubles(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}
template <typename T>
py::array_t<T> array_of(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

// A declared setting's value (core/settings.hpp) as Python holds it: 12, 0.5, 'tree', 'inf'.
py::object to_python(const settings::Value& value) {
  return std::visit(
      [](const auto& v) -> py::object {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, settings::Value::List>) {
          py::list out;
          for (const auto& item : v) out.append(to_python(item));
          return out;
        } else {
          return py::cast(v);
        }
      },
      value.data);
}

// Every setting of `schema` by its name, as declared (the store's, a setup's [learning]).
template <typename S>
py::dict settings_of(const settings::Schema<S>& schema, const S& values) {
  py::dict out;
  for (const auto& field : schema.fields())
    out[field.info.name.c_str()] = to_python(field.get(values));
  return out;
}

// A declaration as Python reads it (staygo.settings()).
py::dict info_dict(const std::string& section, const settings::Info& info) {
  std::string keyword = info.option.empty() ? "" : info.option.substr(2);
  std::replace(keyword.begin(), keyword.end(), '-', '_');
  return py::dict("section"_a = section, "name"_a = info.name, "keyword"_a = keyword,
                  "unit"_a = info.unit, "range"_a = info.range_text(),
                  "default"_a = info.default_text, "description"_a = info.description);
}

cli::PolicyFactory policy_factory(const py::object& policy) {
  if (policy.is_none()) return {};
  const bool is_class = py::isinstance<py::type>(policy);
  // Made per trace as --policy's is: a class gets a new instance for every trace; an instance
  // or a function is the same object for every trace.
  return [policy, is_class](int) -> Expected<std::unique_ptr<policies::Policy>> {
    py::gil_scoped_acquire gil;
    py::object object = is_class ? policy() : policy;
    return std::unique_ptr<policies::Policy>(std::make_unique<PythonPolicy>(object));
  };
}

// ---- setups, plans, worlds, traces ----------------------------------------------------------

struct Setup {
  app::SetupConfig config;
  // simulate / run / Advisor options this setup stands for: its [mission] and [flight]
  // settings that have an option (--plan, --proc-time, --profile, ...), keyword-spelled.
  py::dict options() const {
    py::dict d;
    for (const char* section : {"mission", "flight"}) {
      for (const auto& field : app::setup_section(section)->fields()) {
        if (field.info.option.empty()) continue;
        const auto value = field.get(config);
        if (settings::to_text(value).empty()) continue;  // '': not given (no calibration)
        std::string keyword = field.info.option.substr(2);
        std::replace(keyword.begin(), keyword.end(), '-', '_');
        d[keyword.c_str()] = to_python(value);
      }
    }
    return d;
  }
};

Setup setup_from_toml(const std::string& path) {
  auto text = value_or_raise(read_input_file(path, "setup"));
  std::istringstream in(text);
  return {value_or_raise(app::parse_setup_toml(in, path))};
}

py::dict plan_dict(const mission::Plan& plan) {
  py::array_t<double> xy({static_cast<py::ssize_t>(plan.poi_count()), py::ssize_t{2}});
  auto a = xy.mutable_unchecked<2>();
  for (std::size_t i = 0; i < plan.poi_count(); ++i) {
    a(static_cast<py::ssize_t>(i), 0) = plan.pois[i].x_m;
    a(static_cast<py::ssize_t>(i), 1) = plan.pois[i].y_m;
  }
  return py::dict("name"_a = plan.name, "home_m"_a = py::make_tuple(plan.home.x_m, plan.home.y_m),
                  "pois_m"_a = xy, "fingerprint"_a = plan.fingerprint());
}

py::array_t<bool> trace_array(const world::Trace& trace) {
  py::array_t<bool> out({static_cast<py::ssize_t>(trace.day_count()),
                         static_cast<py::ssize_t>(trace.poi_count()), py::ssize_t{24}});
  auto a = out.mutable_unchecked<3>();
  for (int d = 0; d < trace.day_count(); ++d)
    for (int p = 1; p <= trace.poi_count(); ++p)
      for (int h = 0; h < 24; ++h) a(d, p - 1, h) = trace.event(d, p, h);
  return out;
}

// The setup (CLI options) resolved as simulate resolves it, without the world and scenario.
cli::ResolvedSetup resolve_setup(const py::dict& options, bool with_world, bool with_scenario,
                                 const std::string& what) {
  CLI::App app;
  cli::SetupOptions setup;
  setup.add_to(app, with_world, with_scenario);
  apply_options(app, options, what);
  return value_or_raise(cli::resolve(setup, with_world, with_scenario));
}

py::dict timings(const py::dict& options) {
  auto setup = resolve_setup(options, false, false, "timings");
  const auto& m = *setup.mission;
  std::vector<double> leg_m, flight_s, gain_s, penalty_s;
  std::vector<bool> after;
  for (const auto& leg : m.legs()) {
    leg_m.push_back(leg.leg_m);
    flight_s.push_back(leg.flight_s);
    gain_s.push_back(leg.gain_s);
    penalty_s.push_back(leg.penalty_s);
  }
  return py::dict("model"_a = setup.flight->describe(), "takeoff_s"_a = m.takeoff_s(),
                  "land_s"_a = m.land_s(), "first_leg_s"_a = m.first_leg_s(),
                  "sense_s"_a = m.tasks().sense_s, "proc_s"_a = m.tasks().proc_s,
                  "action_s"_a = m.tasks().action_s, "leg_m"_a = doubles(leg_m),
                  "flight_s"_a = doubles(flight_s), "gain_s"_a = doubles(gain_s),
                  "penalty_s"_a = doubles(penalty_s));
}

// ---- simulate and run -----------------------------------------------------------------------

// The traces of one world by index (trace k from seed k, paper-setup §4), each drawn once and
// kept: drawing one costs about a thousand missions. Drawn with the GIL released; the map is
// touched with it held. Past `max_traces` kept, all are dropped (a sweep of traces: start again).
class TraceCache {
 public:
  explicit TraceCache(std::size_t max_traces = std::numeric_limits<std::size_t>::max())
      : max_traces_(max_traces) {}

  std::shared_ptr<const world::Trace> trace(const world::World& world, int index) {
    auto it = traces_.find(index);
    if (it != traces_.end()) return it->second;
    std::shared_ptr<const world::Trace> drawn;
    {
      py::gil_scoped_release release;
      drawn = std::make_shared<const world::Trace>(
          world::generate_trace(world, static_cast<std::uint64_t>(index)));
    }
    if (traces_.size() >= max_traces_) traces_.clear();
    traces_.emplace(index, drawn);
    return drawn;
  }

 private:
  std::size_t max_traces_;
  std::map<int, std::shared_ptr<const world::Trace>> traces_;
};

// What simulate() resolved before, by the setup's options: resolving a setup (reading its files,
// integrating every leg) and drawing a trace cost about a thousand missions, and a notebook calls
// simulate() in loops. The key is the setup options' texts, and for a value that names a file,
// its size and modification time, so an edited file is read again.
class ResolvedCache {
 public:
  static constexpr std::size_t kMaxEntries = 64;

  struct Entry {
    std::shared_ptr<const cli::ResolvedSetup> setup;
    TraceCache traces{kMaxEntries};
  };

  // The entry of `o.setup` (resolved now if new); errors raise as resolve's. Shared, so that a
  // call keeps its entry while another thread (the GIL released) clears the cache.
  std::shared_ptr<Entry> setup_of(const py::dict& options, const cli::SimulateOptions& o) {
    const auto key = key_of(options, true);
    auto it = entries_.find(key);
    if (it != entries_.end()) return it->second;
    Expected<cli::ResolvedSetup> resolved = Error{ErrorCode::invalid_input, ""};
    {
      py::gil_scoped_release release;
      resolved = cli::resolve(o.setup);
    }
    if (entries_.size() >= kMaxEntries) entries_.clear();  // a sweep of setups: start again
    auto entry = std::make_shared<Entry>();
    entry->setup = std::make_shared<const cli::ResolvedSetup>(value_or_raise(std::move(resolved)));
    entries_[key] = entry;
    return entry;
  }

  // The trace of --trace K on this entry's world (drawn once), or --trace-file's (read each
  // call: a file is cheap to read and may change).
  std::shared_ptr<const world::Trace> trace_of(Entry& entry, const cli::SimulateOptions& o) {
    if (o.trace_file.empty()) return entry.traces.trace(*entry.setup->world, o.trace);
    Expected<world::Trace> trace = Error{ErrorCode::invalid_input, ""};
    {
      py::gil_scoped_release release;
      trace = cli::load_or_generate_trace(o.trace_file, *entry.setup->world, o.trace);
    }
    return std::make_shared<const world::Trace>(value_or_raise(std::move(trace)));
  }

  // A call's options parsed (CLI11 builds dozens of options: more than a mission costs), with
  // their setup's entry; the trace too unless it is read from --trace-file.
  struct Call {
    cli::SimulateOptions options;
    std::shared_ptr<Entry> entry;
    std::shared_ptr<const world::Trace> trace;
  };

  std::shared_ptr<const Call> call_of(const py::dict& options) {
    const auto key = key_of(options, false);
    auto it = calls_.find(key);
    if (it != calls_.end()) return it->second;
    auto call = std::make_shared<Call>();
    {
      CLI::App app;
      call->options.add_to(app);
      apply_options(app, options, "simulate");
      call->options.policy.added.clear();  // the options die with `app`; the values are kept
    }
    call->entry = setup_of(options, call->options);
    if (!call->options.trace_file.empty()) return call;  // read at each call, not kept
    call->trace = trace_of(*call->entry, call->options);
    if (calls_.size() >= kMaxEntries) calls_.clear();
    calls_[key] = call;
    return call;
  }

 private:
  // Options as a key: every option, or only the setup's (`setup_only`).
  static std::string key_of(const py::dict& options, bool setup_only) {
    static const std::set<std::string> setup_keys = [] {
      CLI::App app;
      cli::SetupOptions setup;
      setup.add_to(app);
      const auto names = keyword_names(app);
      return std::set<std::string>(names.begin(), names.end());
    }();
    std::map<std::string, std::string> items;  // sorted: the key does not depend on order
    for (const auto& [k, v] : options) {
      auto name = k.cast<std::string>();
      if (v.is_none() || (setup_only && !setup_keys.count(name))) continue;
      std::string text = py::repr(v).cast<std::string>();
      if (py::isinstance<py::str>(v)) {
        std::error_code ec;
        const std::filesystem::path path(v.cast<std::string>());
        if (std::filesystem::is_regular_file(path, ec)) {
          const auto size = std::filesystem::file_size(path, ec);
          const auto time = std::filesystem::last_write_time(path, ec).time_since_epoch().count();
          text += fmt::format(" ({} bytes, modified {})", size, time);
        }
      }
      items.emplace(std::move(name), std::move(text));
    }
    std::string key;
    for (const auto& [name, text] : items) key.append(name).append("=").append(text).append("\n");
    return key;
  }

  std::map<std::string, std::shared_ptr<Entry>> entries_;
  std::map<std::string, std::shared_ptr<const Call>> calls_;
};

ResolvedCache& resolved_cache() {
  static ResolvedCache cache;  // used with the GIL held
  return cache;
}

// A simulated mission's visits and timeline, turned into columns only when Python reads them
// (the timeline's hundreds of strings cost more than the mission).
struct MissionRecord {
  std::shared_ptr<const sim::MissionResult> result;

  py::dict decisions() const {
    std::vector<int> poi, hour, event;
    std::vector<double> clock_s, gain_s, penalty_s;
    py::list decision;
    for (const auto& v : result->visits) {
      poi.push_back(v.poi);
      hour.push_back(v.hour);
      clock_s.push_back(v.clock_s);
      decision.append(std::string(policies::to_string(v.decision)));
      event.push_back(v.event ? 1 : 0);
      gain_s.push_back(v.gain_s);
      penalty_s.push_back(v.penalty_s);
    }
    return py::dict("poi"_a = array_of(poi), "hour"_a = array_of(hour),
                    "clock_s"_a = doubles(clock_s), "decision"_a = decision,
                    "event"_a = array_of(event), "gain_s"_a = doubles(gain_s),
                    "penalty_s"_a = doubles(penalty_s));
  }

  py::dict timeline() const {
    std::vector<double> t_s, at_s;
    std::vector<int> at_poi;
    py::list kind, clock, detail;
    for (const auto& e : result->timeline) {
      t_s.push_back(e.clock_s - result->start_clock_s);
      at_s.push_back(e.clock_s);
      clock.append(format_clock(e.clock_s));
      kind.append(std::string(sim::to_string(e.kind)));
      at_poi.push_back(e.poi);
      detail.append(std::string(e.detail));
    }
    return py::dict("t_s"_a = doubles(t_s), "clock_s"_a = doubles(at_s), "clock"_a = clock,
                    "kind"_a = kind, "poi"_a = array_of(at_poi), "detail"_a = detail);
  }
};

py::dict simulate(const py::dict& options, const py::object& policy) {
  const auto call = resolved_cache().call_of(options);
  const auto& o = call->options;
  const auto factory = policy_factory(policy);
  const auto trace = call->trace ? call->trace : resolved_cache().trace_of(*call->entry, o);
  const auto& setup = call->entry->setup;
  Expected<cli::SimulatedMission> flown = Error{ErrorCode::invalid_input, ""};
  {
    py::gil_scoped_release release;
    flown = cli::simulate_resolved(*setup, *trace, o, factory);
  }
  auto m = value_or_raise(std::move(flown));
  const auto& r = m.result;
  return py::dict(
      "policy"_a = m.policy, "plan"_a = m.plan.name, "world"_a = m.world,
      "scenario"_a = o.setup.scenario, "trace"_a = o.trace, "day"_a = o.day,
      "proc_time_s"_a = o.setup.tasks().proc_s, "start_clock_s"_a = r.start_clock_s,
      "end_clock_s"_a = r.end_clock_s, "mission_time_s"_a = r.mission_time_s,
      "daily_penalty_s"_a = r.daily_penalty_s,
      "record"_a = MissionRecord{std::make_shared<const sim::MissionResult>(std::move(m.result))});
}

py::dict run(const py::dict& options, const py::object& policy) {
  CLI::App app;
  cli::RunOptions o;
  o.add_to(app);
  apply_options(app, options, "run");
  const auto factory = policy_factory(policy);
  Expected<cli::CampaignRows> ran = Error{ErrorCode::invalid_input, ""};
  {
    py::gil_scoped_release release;
    ran = cli::run_campaigns(o, {}, factory);
  }
  const auto c = value_or_raise(std::move(ran));
  const std::size_t n = c.rows.size();
  std::vector<int> trace, day, reset, go_count, event_count;
  std::vector<double> start, time, oracle, ri, penalty;
  for (const auto& row : c.rows) {
    trace.push_back(row.trace);
    day.push_back(row.day);
    start.push_back(row.start_clock_s);
    time.push_back(row.mission_time_s);
    oracle.push_back(row.oracle_time_s);
    ri.push_back(row.ri_percent);
    penalty.push_back(row.daily_penalty_s);
    reset.push_back(row.reset ? 1 : 0);
    go_count.push_back(row.go_count);
    event_count.push_back(row.event_count);
  }
  // The columns of `staygo run`'s CSV, in its order.
  py::dict d;
  d["policy"] = py::list(py::cast(std::vector<std::string>(n, c.policy)));
  d["world"] = py::list(py::cast(std::vector<std::string>(n, c.world)));
  d["scenario"] = py::list(py::cast(std::vector<std::string>(n, c.scenario)));
  d["proc_time_s"] = doubles(std::vector<double>(n, c.proc_time_s));
  d["trace"] = array_of(trace);
  d["day"] = array_of(day);
  d["start_clock_s"] = doubles(start);
  d["mission_time_s"] = doubles(time);
  d["oracle_time_s"] = doubles(oracle);
  d["ri"] = doubles(ri);
  d["daily_penalty_s"] = doubles(penalty);
  d["reset"] = array_of(reset);
  d["go_count"] = array_of(go_count);
  d["event_count"] = array_of(event_count);
  return d;
}

// ---- a simulator kept between missions (no setup to resolve per call) ------------------------

class Simulator {
 public:
  explicit Simulator(const py::dict& options) {
    CLI::App app;
    cli::SetupOptions o;
    o.add_to(app);
    apply_options(app, options, "Simulator");
    setup_ = value_or_raise(cli::resolve(o));
  }

  // One mission of (trace, day) by `policy`: a name (a new policy each call) or a Python
  // policy (kept: it learns across calls). Returns (mission_time_s, decisions 0 wait / 1 go).
  py::tuple fly(const py::object& policy, int trace, int day) {
    if (trace < 0) throw py::value_error("trace: trace indices start at 0");
    if (day < 0 || day >= setup_.world->day_count())
      throw py::value_error(fmt::format("day {} is outside the world's days 0..{}", day,
                                        setup_.world->day_count() - 1));
    const auto events = traces_.trace(*setup_.world, trace);
    std::unique_ptr<policies::Policy> owned;
    if (py::isinstance<py::str>(policy)) {
      // A name's options are read once (building the CLI11 options costs more than a mission).
      const auto name = policy.cast<std::string>();
      auto it = policy_options_.find(name);
      if (it == policy_options_.end()) {
        auto o = std::make_unique<cli::PolicyOptions>();
        CLI::App app;
        o->add_to(app);
        py::dict options;
        options["policy"] = policy;
        apply_options(app, options, "Simulator.fly");
        o->added.clear();  // the options die with `app`; only the settings are kept
        it = policy_options_.emplace(name, std::move(o)).first;
      }
      owned = value_or_raise(cli::make_policy(*it->second, *setup_.world));
    } else {
      owned = std::make_unique<PythonPolicy>(policy);
    }
    const sim::TraceDay today(*events, day);
    {
      py::gil_scoped_release release;
      sim::fly_mission(*setup_.mission, *owned, today,
                       {setup_.start_clock_s, day, static_cast<std::uint64_t>(trace), false},
                       result_);
      owned->end_mission({day, result_.start_clock_s, result_.mission_time_s,
                          result_.daily_penalty_s, result_.visits});
    }
    py::array_t<std::uint8_t> decisions(static_cast<py::ssize_t>(result_.visits.size()));
    auto d = decisions.mutable_unchecked<1>();
    for (std::size_t i = 0; i < result_.visits.size(); ++i)
      d(static_cast<py::ssize_t>(i)) = result_.visits[i].decision == policies::Decision::go;
    return py::make_tuple(result_.mission_time_s, decisions);
  }

  // The same mission flown n times in C++ alone (the wait policy): seconds per mission, for
  // the Python-vs-C++ speed ratio measured in one process (python/examples/speed.py).
  double time_cpp_mission(int trace, int day, int n) {
    const auto events = traces_.trace(*setup_.world, trace);
    const sim::TraceDay today(*events, day);
    policies::WaitPolicy wait;
    py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      sim::fly_mission(*setup_.mission, wait, today,
                       {setup_.start_clock_s, day, static_cast<std::uint64_t>(trace), false},
                       result_);
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / n;
  }

 private:
  cli::ResolvedSetup setup_;
  TraceCache traces_;  // every trace flown, kept
  std::map<std::string, std::unique_ptr<cli::PolicyOptions>> policy_options_;
  sim::MissionResult result_;
};

// ---- reproduce and the benchmark ------------------------------------------------------------

int default_jobs() { return static_cast<int>(std::max(1U, std::thread::hardware_concurrency())); }

py::dict reproduce(const std::optional<Setup>& setup, int traces, int jobs,
                   const std::vector<std::string>& only, const std::string& plan,
                   const std::string& world, const std::string& changing_world,
                   const std::string& params, const std::string& calibration,
                   const std::string& out, bool figures, bool png) {
  experiments::ReproduceRequest request;
  request.setup = setup ? setup->config : app::paper_setup();
  if (traces != 0) {  // 0: the setup's; else checked as the CLI's --traces and the TOML's
    const auto& experiments_section = *app::setup_section("experiments");
    if (auto ok = experiments_section.set(request.setup, "traces",
                                          settings::Value(static_cast<std::int64_t>(traces)));
        !ok)
      throw py::value_error("--traces: " + ok.error().message);
  }
  request.traces = request.setup.traces;
  request.jobs = jobs > 0 ? jobs : default_jobs();
  for (const auto& id : only) request.only.insert(id);
  request.plan_override = plan;
  request.world_override = world;
  request.changing_override = changing_world;
  request.params_file = params;
  request.calibration_file = calibration;
  Expected<experiments::Reproduction> result = Error{ErrorCode::invalid_input, ""};
  nlohmann::json summary;
  Expected<std::vector<std::string>> written = std::vector<std::string>{};
  {
    py::gil_scoped_release release;
    result = experiments::reproduce(request);
    if (result) {
      summary = report::summarize(*result);
      if (!out.empty()) written = report::write_report(*result, summary, {out, figures, png});
    }
  }
  if (!result) raise_error(result.error());
  if (!written) {
    PyErr_SetString(PyExc_OSError, written.error().message.c_str());
    throw py::error_already_set();
  }
  auto d = to_python(summary).cast<py::dict>();
  d["missions_flown"] = result->missions_flown;
  if (!out.empty()) d["written"] = *written;
  return d;
}

py::dict bench(const std::optional<Setup>& setup, const std::vector<std::string>& worlds,
               const std::vector<std::string>& policies, int traces, int days, int jobs,
               const std::string& plan, const std::string& params, const std::string& calibration,
               const std::string& out, bool figures, bool png,
               const std::map<std::string, std::string>& external) {
  benchmark::BenchRequest request;
  for (const auto& [name, file] : external) request.external.push_back({name, file});
  request.setup = setup ? setup->config : app::paper_setup();
  if (!plan.empty()) request.setup.plan = plan;
  if (!params.empty()) request.params_file = params;
  if (!calibration.empty()) request.setup.calibration_file = calibration;
  request.worlds = worlds;
  request.policies = policies;
  if (traces < 1) throw py::value_error("--traces: a number of traces is at least 1");
  if (days < 2) throw py::value_error("--days: at least 2 days");
  request.traces = traces;
  request.days = days;
  request.jobs = jobs > 0 ? jobs : default_jobs();
  Expected<benchmark::BenchResult> result = Error{ErrorCode::invalid_input, ""};
  nlohmann::json metrics;
  Expected<std::vector<std::string>> written = std::vector<std::string>{};
  {
    py::gil_scoped_release release;
    result = benchmark::run_benchmark(request);
    if (result) {
      metrics = benchmark::bench_json(*result);
      if (!out.empty())
        written =
            benchmark::write_bench(*result, {out, figures, png, "staygo.bench()", request.jobs});
    }
  }
  if (!result) raise_error(result.error());
  if (!written) {
    PyErr_SetString(PyExc_OSError, written.error().message.c_str());
    throw py::error_already_set();
  }
  auto d = to_python(metrics).cast<py::dict>();
  if (!out.empty()) d["written"] = *written;
  return d;
}

// ---- the onboard advisor ---------------------------------------------------------------------

struct PyAdvisor {
  std::optional<advisor::Advisor> advisor;
  std::optional<cli::ResolvedSetup> setup;  // of the mission begun

  advisor::Advisor& get() {
    if (!advisor) throw py::value_error("the advisor is closed");
    return *advisor;
  }
};

std::unique_ptr<PyAdvisor> advisor_open(const std::string& path, const py::dict& options) {
  CLI::App app;
  cli::PolicyOptions o;
  o.add_to(app, policies::PolicyKind::learned);
  apply_options(app, options, "Advisor.open");
  auto out = std::make_unique<PyAdvisor>();
  Expected<advisor::Advisor> opened = Error{ErrorCode::invalid_input, ""};
  {
    py::gil_scoped_release release;
    opened = cli::open_store_advisor(path, o);
  }
  out->advisor.emplace(value_or_raise(std::move(opened)));
  return out;
}

py::dict advisor_begin(PyAdvisor& a, const py::object& start, const std::optional<int>& day,
                       std::uint64_t trace, const py::dict& options) {
  double start_clock_s = 0;
  if (py::isinstance<py::str>(start)) {
    auto clock = parse_clock(start.cast<std::string>());
    if (!clock) throw py::value_error("start: " + clock.error().message);
    start_clock_s = *clock;
  } else {
    start_clock_s = start.cast<double>();
  }
  a.setup.emplace(resolve_setup(options, false, false, "Advisor.begin_mission"));
  auto estimates =
      value_or_raise(a.get().begin_mission(*a.setup->mission, start_clock_s, day, trace));
  std::vector<int> poi, hour;
  std::vector<double> p;
  py::list decision;
  for (const auto& e : estimates.estimates) {
    poi.push_back(e.poi);
    hour.push_back(e.hour);
    p.push_back(e.p);
    decision.append(std::string(policies::to_string(e.decision)));
  }
  return py::dict("day"_a = estimates.day, "missions"_a = estimates.missions,
                  "has_experience"_a = estimates.has_experience, "hours"_a = estimates.hours,
                  "estimates"_a = py::dict("poi"_a = array_of(poi), "hour"_a = array_of(hour),
                                           "p"_a = doubles(p), "decision"_a = decision));
}

py::dict advice_dict(const advisor::Advice& a) {
  return py::dict("decision"_a = std::string(policies::to_string(a.decision)), "hour"_a = a.hour,
                  "p"_a = a.p, "gain_s"_a = a.gain_s, "penalty_s"_a = a.penalty_s,
                  "expected_gain_s"_a = a.expected_gain_s);
}

}  // namespace

void bind_env(py::module_& m);  // env_bindings.cpp

}  // namespace staygo::python

PYBIND11_MODULE(_staygo, m) {
  using namespace staygo;
  using namespace staygo::python;
  m.doc() = "staygo's C++ core: the simulator, policies, advisor, reproduction and benchmark.";

  py::class_<Visit>(m, "Visit", "What a policy knows at a POI when it decides.")
      .def_readonly("poi", &Visit::poi, "POI, 1-based in visiting order")
      .def_readonly("hour", &Visit::hour, "hour of day when sensing started")
      .def_readonly("clock_s", &Visit::clock_s, "seconds since midnight when sensing started")
      .def_readonly("gain_s", &Visit::gain_s, "time saved by going when no event follows")
      .def_readonly("penalty_s", &Visit::penalty_s, "penaltyT: time lost by going on an event")
      .def_readonly("proc_s", &Visit::proc_s, "procT of the mission")
      .def_readonly("day", &Visit::day, "campaign day, 0-based")
      .def_readonly("x_m", &Visit::x_m, "POI position east of home, metres")
      .def_readonly("y_m", &Visit::y_m, "POI position north of home, metres")
      .def_readonly("results", &Visit::results, "this mission's Outcomes so far")
      .def("__repr__", [](const Visit& v) {
        return fmt::format(
            "Visit(poi={}, hour={}, clock_s={:.3f}, gain_s={:.3f}, penalty_s={:.3f})", v.poi,
            v.hour, v.clock_s, v.gain_s, v.penalty_s);
      });
  py::class_<Outcome>(m, "Outcome", "A visit's decision and whether its result was an event.")
      .def_readonly("poi", &Outcome::poi)
      .def_readonly("hour", &Outcome::hour)
      .def_readonly("clock_s", &Outcome::clock_s)
      .def_readonly("decision", &Outcome::decision, "'wait' or 'go'")
      .def_readonly("event", &Outcome::event)
      .def_readonly("gain_s", &Outcome::gain_s)
      .def_readonly("penalty_s", &Outcome::penalty_s)
      .def("__repr__", [](const Outcome& o) {
        return fmt::format("Outcome(poi={}, hour={}, decision='{}', event={})", o.poi, o.hour,
                           o.decision, o.event);
      });

  py::class_<Setup>(m, "Setup", "An experiment setup (config/paper.toml's shape).")
      .def_static(
          "paper", [] { return Setup{app::paper_setup()}; },
          "The built-in paper setup (config/paper.toml).")
      .def_static("from_toml", &setup_from_toml, py::arg("path"),
                  "A setup TOML file of config/paper.toml's shape.")
      .def("options", &Setup::options,
           "The simulate/run options this setup stands for (plan, profile, calibration, task "
           "times); its [flight.params] and scenarios apply to reproduce() and bench().")
      .def_property_readonly("plan", [](const Setup& s) { return s.config.plan; })
      .def_property_readonly("profile", [](const Setup& s) { return s.config.profile; })
      .def_property_readonly("traces", [](const Setup& s) { return s.config.traces; })
      .def_property_readonly("source", [](const Setup& s) { return s.config.source; })
      .def_property_readonly("tasks",
                             [](const Setup& s) {
                               return py::dict("sense_s"_a = s.config.tasks.sense_s,
                                               "proc_s"_a = s.config.tasks.proc_s,
                                               "action_s"_a = s.config.tasks.action_s);
                             })
      .def_property_readonly("learner",
                             [](const Setup& s) {
                               return settings_of(policies::learner_settings(), s.config.learning);
                             })
      .def_property_readonly("scenarios",
                             [](const Setup& s) {
                               py::list out;
                               for (const auto& sc : s.config.scenarios) out.append(sc.name);
                               return out;
                             })
      .def("__repr__", [](const Setup& s) { return fmt::format("Setup('{}')", s.config.source); });

  py::class_<world::World>(m, "World", "True event probabilities per POI, hour and day.")
      .def_property_readonly("name", &world::World::name)
      .def_property_readonly("day_count", &world::World::day_count)
      .def_property_readonly("poi_count", &world::World::poi_count)
      .def_property_readonly("change_day", &world::World::change_day,
                             "first day that differs from day 0, or -1")
      .def(
          "p",
          [](const world::World& w, int poi, int hour, int day) {
            if (poi < 1 || poi > w.poi_count() || hour < 0 || hour > 23 || day < 0 ||
                day >= w.day_count())
              throw py::index_error(fmt::format("p({}, {}, {}): POI 1..{}, hour 0..23, day 0..{}",
                                                poi, hour, day, w.poi_count(), w.day_count() - 1));
            return w.p(day, poi, hour);
          },
          py::arg("poi"), py::arg("hour"), py::arg("day") = 0,
          "Probability of an event at a POI (1-based), hour (0-23) and day.")
      .def(
          "table",
          [](const world::World& w) {
            py::array_t<double> out({static_cast<py::ssize_t>(w.day_count()),
                                     static_cast<py::ssize_t>(w.poi_count()), py::ssize_t{24}});
            auto a = out.mutable_unchecked<3>();
            for (int d = 0; d < w.day_count(); ++d)
              for (int p = 1; p <= w.poi_count(); ++p)
                for (int h = 0; h < 24; ++h) a(d, p - 1, h) = w.p(d, p, h);
            return out;
          },
          "Every p as an array [day, poi - 1, hour].")
      .def(
          "trace",
          [](const world::World& w, std::uint64_t seed) {
            return trace_array(world::generate_trace(w, seed));
          },
          py::arg("seed"),
          "The trace of seed k (staygo traces --seed k): events as a bool array [day, poi - 1, "
          "hour].")
      .def_property_readonly(
          "parameters",
          [](const world::World& w) {
            py::dict out;
            for (const auto& p : w.parameters()) out[py::str(p.name)] = p.value;
            return out;
          },
          "The parameters the world file declares, with the values this world was built with.")
      .def("__repr__", [](const world::World& w) {
        return fmt::format("World('{}', days={}, pois={})", w.name(), w.day_count(), w.poi_count());
      });

  m.def(
      "load_world",
      [](const std::string& name, const std::string& plan,
         const std::map<std::string, double>& parameters) {
        auto p = value_or_raise(mission::load_plan(plan));
        const world::WorldParameterValues values(parameters.begin(), parameters.end());
        return value_or_raise(world::load_world(name, p, values));
      },
      py::arg("name"), py::arg("plan") = "paper",
      py::arg("parameters") = std::map<std::string, double>{},
      "A built-in world (stable, changing, flip7, drift, seasonal, moving) or a TOML world file "
      "on a plan; parameters sets the probabilities the file declares (built-in worlds: "
      "{'high': 0.6, 'low': 0.1}).");
  m.def(
      "settings",
      [] {
        py::list out;
        for (const auto& section : app::setup_settings())
          for (const auto& field : section.fields())
            out.append(info_dict(section.section(), field.info));
        // The policies' own (--policy, the perceptron's, the adaptive policy's): not a setup's.
        out.append(info_dict("policy", policies::policy_settings().find("policy")->info));
        for (const auto& field : policies::perceptron_settings().fields())
          out.append(info_dict("perceptron", field.info));
        for (const auto& field : policies::adaptive_settings().fields())
          out.append(info_dict("adaptive", field.info));
        return out;
      },
      "Every declared setting of a setup (section, name, keyword, unit, range, default, "
      "description): the declarations TOML, the CLI, the store and these keywords are read "
      "through.");
  m.def("builtin_worlds", &world::builtin_world_names, "The built-in worlds' names.");
  m.def("policy_names", &policies::policy_names,
        "The registered policies, as --policy lists them.");
  m.def(
      "load_plan",
      [](const std::string& plan) { return plan_dict(value_or_raise(mission::load_plan(plan))); },
      py::arg("plan") = "paper",
      "A plan ('paper', CSV, QGC .plan, QGC WPL 110): name, home_m, pois_m [n, 2], fingerprint.");
  m.def(
      "trace_from_csv",
      [](const std::string& path) {
        auto text = value_or_raise(read_input_file(path, "trace"));
        std::istringstream in(text);
        return trace_array(value_or_raise(world::parse_trace_csv(in, path)));
      },
      py::arg("path"), "A trace CSV (day,poi,hour,event) as a bool array [day, poi - 1, hour].");
  m.def("_timings", &timings, py::arg("options"));
  py::class_<MissionRecord>(m, "_MissionRecord",
                            "A simulated mission's visits and timeline (columns on demand).")
      .def("decisions", &MissionRecord::decisions)
      .def("timeline", &MissionRecord::timeline);
  m.def("_simulate", &simulate, py::arg("options"), py::arg("policy"));
  m.def("_run", &run, py::arg("options"), py::arg("policy"));
  m.def("_reproduce", &reproduce, py::arg("setup"), py::arg("traces"), py::arg("jobs"),
        py::arg("only"), py::arg("plan"), py::arg("world"), py::arg("changing_world"),
        py::arg("params"), py::arg("calibration"), py::arg("out"), py::arg("figures"),
        py::arg("png"));
  m.def("_bench", &bench, py::arg("setup"), py::arg("worlds"), py::arg("policies"),
        py::arg("traces"), py::arg("days"), py::arg("jobs"), py::arg("plan"), py::arg("params"),
        py::arg("calibration"), py::arg("out"), py::arg("figures"), py::arg("png"),
        py::arg("external"));

  py::class_<Simulator>(m, "Simulator",
                        "A setup, world and scenario resolved once, to fly many missions fast.")
      .def(py::init<const py::dict&>(), py::arg("options"))
      .def("fly", &Simulator::fly, py::arg("policy"), py::arg("trace") = 0, py::arg("day") = 0,
           "One mission of (trace, day): (mission_time_s, decisions as uint8, 1 = go). A "
           "policy name makes a new policy per call; a Python policy is kept (it learns "
           "across calls).")
      .def("_time_cpp_mission", &Simulator::time_cpp_mission, py::arg("trace"), py::arg("day"),
           py::arg("n"));

  py::class_<PyAdvisor>(m, "Advisor",
                        "The onboard advisor on an experience store (the CLI's store format).")
      .def_static("_open", &advisor_open, py::arg("path"), py::arg("options"))
      .def_property_readonly(
          "settings",
          [](PyAdvisor& a) { return settings_of(storage::store_settings(), a.get().settings()); })
      .def_property_readonly("path", [](PyAdvisor& a) { return a.get().path(); })
      .def_property_readonly("mission_count", [](PyAdvisor& a) { return a.get().mission_count(); })
      .def_property_readonly("warnings", [](PyAdvisor& a) { return a.get().warnings(); })
      .def("_begin_mission", &advisor_begin, py::arg("start"), py::arg("day"), py::arg("trace"),
           py::arg("options"))
      .def(
          "decide",
          [](PyAdvisor& a, int poi, double clock_s) {
            return advice_dict(value_or_raise(a.get().decide(poi, clock_s)));
          },
          py::arg("poi"), py::arg("clock_s"),
          "Stay or go at a POI (1-based), sensing having started at clock_s (seconds since "
          "midnight): decision 'wait' | 'go', hour, p, gain_s, penalty_s, expected_gain_s.")
      .def(
          "record_visit",
          [](PyAdvisor& a, int poi, double clock_s, const py::object& decision, bool event) {
            if (auto ok = a.get().record_visit(poi, clock_s, parse_decision(decision), event); !ok)
              raise_error(ok.error());
          },
          py::arg("poi"), py::arg("clock_s"), py::arg("decision"), py::arg("event"),
          "What happened at the POI, in visiting order.")
      .def(
          "end_mission",
          [](PyAdvisor& a, double end_clock_s) {
            Expected<advisor::MissionSummary> s = Error{ErrorCode::invalid_input, ""};
            {
              py::gil_scoped_release release;
              s = a.get().end_mission(end_clock_s);
            }
            auto summary = value_or_raise(std::move(s));
            return py::dict("id"_a = summary.id, "day"_a = summary.day, "visits"_a = summary.visits,
                            "daily_penalty_s"_a = summary.daily_penalty_s,
                            "reset"_a = summary.reset);
          },
          py::arg("end_clock_s"),
          "Closes the mission and stores it in one transaction: id, day, visits, "
          "daily_penalty_s, reset.")
      .def("abandon_mission", [](PyAdvisor& a) { a.get().abandon_mission(); })
      .def(
          "close", [](PyAdvisor& a) { a.advisor.reset(); }, "Closes the store.");

  bind_env(m);
}
