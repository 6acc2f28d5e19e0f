#include "experiments/reproduce.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <future>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <tuple>

#include "mission/plan_io.hpp"
#include "policies/adaptive_policy.hpp"
#include "policies/static_policies.hpp"
#include "world/trace.hpp"

namespace staygo::experiments {

namespace {

using policies::memory_label;

// What makes two runs the same computation, whatever an experiment calls them.
std::string canonical_key(const PolicySpec& p) {
  if (p.kind != policies::PolicyKind::learned) return std::string(policies::to_string(p.kind));
  return fmt::format("{}-{}-{}-op{}-seed{}", learning::to_string(p.learned.regressor),
                     memory_label(p.learned.memory), learning::to_string(p.learned.reset),
                     p.learned.op_time_s, p.learned.seed);
}

PolicySpec learned_spec(const app::SetupConfig& setup, learning::RegressorKind regressor,
                        std::optional<int> memory, policies::ResetMethod reset,
                        const std::string& label = {}) {
  PolicySpec p;
  p.kind = policies::PolicyKind::learned;
  p.learned = setup.learning;
  p.learned.regressor = regressor;
  p.learned.memory = memory;
  p.learned.reset = reset;
  const auto r = learning::to_string(regressor);
  if (!label.empty()) {
    p.label = label;
  } else if (reset == policies::ResetMethod::none) {
    p.label = fmt::format("{}-{}", r, memory_label(memory));
  } else {
    p.label = fmt::format("{}-{}-{}", r, memory_label(memory), learning::to_string(reset));
  }
  return p;
}

PolicySpec static_spec(policies::PolicyKind kind) {
  return {std::string(policies::to_string(kind)), kind, {}};
}

Expected<std::unique_ptr<policies::Policy>> make_run_policy(const PolicySpec& spec,
                                                            const world::World& world) {
  if (spec.kind == policies::PolicyKind::learned) {
    auto made = policies::LearnedPolicy::make(spec.learned);
    if (!made) return made.error();
    return std::unique_ptr<policies::Policy>(std::move(*made));
  }
  if (spec.kind == policies::PolicyKind::adaptive)  // its declared defaults
    return std::unique_ptr<policies::Policy>(std::make_unique<policies::AdaptivePolicy>());
  return policies::make_static_policy(policies::to_string(spec.kind), world);
}

}  // namespace

Expected<std::vector<ExperimentDef>> paper_experiments(const app::SetupConfig& setup) {
  using policies::PolicyKind;
  const auto& chosen_settings = setup.learning;
  const std::optional<int> chosen_memory = chosen_settings.memory;
  const auto chosen_reset = chosen_settings.reset;
  const auto regressor = chosen_settings.regressor;
  std::vector<PolicySpec> memories;
  for (const auto& m : setup.memories) {
    memories.push_back(learned_spec(setup, regressor, m, policies::ResetMethod::none));
  }
  memories.push_back(learned_spec(setup, regressor, chosen_memory, policies::ResetMethod::reset1));
  memories.push_back(learned_spec(setup, regressor, chosen_memory, policies::ResetMethod::reset2));
  const auto chosen = learned_spec(setup, regressor, chosen_memory, chosen_reset);
  auto versus = [&](const PolicySpec& learned) {
    PolicySpec renamed = learned;
    renamed.label = "learned";
    // The paper's four, then the adaptive policy (issue 10, beyond the paper) last, so the
    // paper's rows and series come first and unchanged.
    return std::vector<PolicySpec>{renamed, static_spec(PolicyKind::wait),
                                   static_spec(PolicyKind::go), static_spec(PolicyKind::random),
                                   static_spec(PolicyKind::adaptive)};
  };
  std::vector<PolicySpec> regressors;
  for (auto r : {learning::RegressorKind::tree, learning::RegressorKind::bayes,
                 learning::RegressorKind::linear}) {
    regressors.push_back(
        learned_spec(setup, r, chosen_memory, chosen_reset, std::string(learning::to_string(r))));
  }
  const double proc = setup.tasks.proc_s;
  return std::vector<ExperimentDef>{
      {"E1", "past_fixed", "Experience memory comparison, stable world", false, memories, {proc}},
      {"E2", "past_chng", "Experience memory comparison, changing world", true, memories, {proc}},
      {"E3",
       "prob_prediction",
       "Probability estimation algorithms, stable world",
       false,
       regressors,
       {proc}},
      {"E4", "policy_chng", "Policy comparison, changing world", true, versus(chosen), {proc}},
      {"E5", "comp_policy", "Different computation times, stable world", false, versus(chosen),
       setup.proc_times_s},
  };
}

namespace {

// The request's experiments, in E1..E5 order; refuses an id that names none (V1/V2 are not
// experiments but validations).
Status select_experiments(const ReproduceRequest& request,
                          const std::vector<ExperimentDef>& experiments, Reproduction& out) {
  for (const auto& e : experiments) {
    if (request.only.empty() || request.only.count(e.id)) out.experiments.push_back(e);
  }
  for (const auto& id : request.only) {
    if (id != "V1" && id != "V2" &&
        std::none_of(experiments.begin(), experiments.end(),
                     [&](const auto& e) { return e.id == id; })) {
      return Error{ErrorCode::invalid_input,
                   fmt::format("--only: unknown experiment '{}' (E1..E5, V1, V2)", id)};
    }
  }
  return Ok{};
}

bool wanted(const ReproduceRequest& request, const char* id) {
  return request.only.empty() || request.only.count(id) > 0;
}

// The validations V1 (leg times) and V2 (one mission's timeline) on the flight model.
Status run_validations(const ReproduceRequest& request, const flight::FlightModel& model,
                       Reproduction& out) {
  if (wanted(request, "V1")) {
    auto v1 = sim::run_v1(model, {8, 10, 12});
    if (!v1) return v1.error();
    out.v1 = std::move(*v1);
  }
  if (wanted(request, "V2")) {
    auto v2 = sim::run_v2(model, request.setup.tasks);
    if (!v2) return v2.error();
    out.v2.push_back(std::move(*v2));
  }
  return Ok{};
}

// The stable world, and the changing one if an experiment flies in it.
struct Worlds {
  world::World stable;
  std::optional<world::World> changing;
};

Expected<Worlds> load_worlds(const ReproduceRequest& request, const mission::Plan& plan,
                             Reproduction& out) {
  const auto& setup = request.setup;
  bool need_changing = false;
  for (const auto& e : out.experiments) need_changing |= e.changing_world;
  auto stable = world::load_world(
      request.world_override.empty() ? setup.stable_world : request.world_override, plan);
  if (!stable)
    return request.world_override.empty() ? app::at_setting(setup, "worlds.stable", stable.error())
                                          : stable.error();
  std::optional<world::World> changing;
  if (need_changing) {
    auto w = world::load_world(
        request.changing_override.empty() ? setup.changing_world : request.changing_override, plan);
    if (!w) {
      const Error error{w.error().code,
                        fmt::format("the changing world for E2/E4: {} (give one, or leave E2 "
                                    "and E4 out with --only)",
                                    w.error().message)};
      return request.changing_override.empty() ? app::at_setting(setup, "worlds.changing", error)
                                               : error;
    }
    changing = std::move(*w);
    out.change_day = changing->change_day();
    out.changing_days = changing->day_count();
  }
  out.stable_days = stable->day_count();
  return Worlds{std::move(*stable), std::move(changing)};
}

// A mission setup per procT, and the start clock of each (scenario, procT) from the first
// phase.
struct MissionSetups {
  std::map<double, std::unique_ptr<sim::MissionSetup>> by_proc;
  std::map<std::pair<std::string, double>, double> start_clock_s;
};

Expected<MissionSetups> make_mission_setups(const app::SetupConfig& setup,
                                            const mission::Plan& plan,
                                            const flight::FlightModel& model,
                                            const world::World& stable, const Reproduction& out) {
  std::vector<double> procs;  // in order of first use
  for (const auto& e : out.experiments)
    for (double proc : e.proc_times_s)
      if (std::find(procs.begin(), procs.end(), proc) == procs.end()) procs.push_back(proc);
  MissionSetups made_setups;
  if (procs.empty()) return made_setups;
  // The first procT's setup integrates the legs; every other procT takes its flight times and
  // asks only its penalties, each on a thread of its own, with its scenarios' start clocks.
  struct Made {
    std::unique_ptr<sim::MissionSetup> setup;
    std::vector<double> start_clock_s;  // per scenario
  };
  const auto start_clocks = [&](Made& made) -> Status {
    for (const auto& s : setup.scenarios) {
      auto start = sim::scenario_start_clock_s(s, *made.setup, stable);
      if (!start) return start.error();
      made.start_clock_s.push_back(*start);
    }
    return Ok{};
  };
  auto tasks = setup.tasks;
  tasks.proc_s = procs.front();
  auto first = sim::MissionSetup::make(plan, model, tasks);
  if (!first) return first.error();
  std::vector<Made> made(procs.size());
  made.front().setup = std::move(*first);
  std::vector<std::future<Status>> pending;
  for (std::size_t i = 1; i < procs.size(); ++i) {
    pending.push_back(std::async(std::launch::async, [&, i]() -> Status {
      auto other = sim::MissionSetup::make_with_proc_time(*made.front().setup, model, procs[i]);
      if (!other) return other.error();
      made[i].setup = std::move(*other);
      return start_clocks(made[i]);
    }));
  }
  Status first_clocks = start_clocks(made.front());
  // The first error in procT order, as when they were made one after the other.
  std::vector<Status> statuses{std::move(first_clocks)};
  for (auto& p : pending) statuses.push_back(p.get());
  for (std::size_t i = 0; i < procs.size(); ++i) {
    if (!statuses[i]) return statuses[i].error();
    for (std::size_t k = 0; k < setup.scenarios.size(); ++k)
      made_setups.start_clock_s[{setup.scenarios[k].name, procs[i]}] = made[i].start_clock_s[k];
    made_setups.by_proc[procs[i]] = std::move(made[i].setup);
  }
  return made_setups;
}

// The unique runs, in the order experiments first ask for them, and each experiment's cells
// pointing at them; returns each run's owner (the first experiment that asks for it).
std::vector<std::string> plan_runs(const ReproduceRequest& request, const MissionSetups& setups,
                                   Reproduction& out) {
  std::map<std::string, std::size_t> run_index;
  std::vector<std::string> run_owner;
  for (const auto& e : out.experiments) {
    auto& cells = out.cells.emplace_back();
    for (const auto& p : e.policies) {
      for (const auto& s : request.setup.scenarios) {
        for (double proc : e.proc_times_s) {
          const auto key =
              fmt::format("{}|{}|{}|{}", e.changing_world, s.name, proc, canonical_key(p));
          auto [it, fresh] = run_index.try_emplace(key, out.runs.size());
          if (fresh) {
            Run run;
            run.changing_world = e.changing_world;
            run.scenario = s.name;
            run.proc_s = proc;
            run.policy = p;
            run.start_clock_s = setups.start_clock_s.at({s.name, proc});
            run.by_trace.resize(static_cast<std::size_t>(request.traces));
            out.runs.push_back(std::move(run));
            run_owner.push_back(e.id);
          }
          cells.push_back({p.label, s.name, proc, it->second});
        }
      }
    }
  }
  return run_owner;
}

// Every run's policy is checked here, so the workers have nothing left to refuse.
Status check_run_policies(const Reproduction& out, const world::World& stable) {
  for (const auto& run : out.runs) {
    auto policy = make_run_policy(run.policy, stable);
    if (!policy) return policy.error().prefixed(fmt::format("policy {}", run.policy.label));
  }
  return Ok{};
}

// Traces 0..count-1 of each world, shared by every run of that world.
struct Traces {
  std::vector<world::Trace> stable;
  std::vector<world::Trace> changing;
};

Traces generate_traces(const Worlds& worlds, int count) {
  Traces traces;
  for (int k = 0; k < count; ++k) {
    traces.stable.push_back(world::generate_trace(worlds.stable, static_cast<std::uint64_t>(k)));
    if (worlds.changing)
      traces.changing.push_back(
          world::generate_trace(*worlds.changing, static_cast<std::uint64_t>(k)));
  }
  return traces;
}

// Runs that fly in the same world, scenario and procT share their oracle campaigns: each run's
// group, numbered in order of first use.
struct OracleGroups {
  std::vector<std::size_t> of_run;
  std::size_t count = 0;
  // Per group of the changing world: the stable world's group of the same scenario and procT,
  // if any (its first days are the changing world's, see shared_world_days).
  std::vector<std::optional<std::size_t>> stable_twin;
};

OracleGroups group_oracles(const std::vector<Run>& runs) {
  std::map<std::tuple<bool, std::string, double>, std::size_t> index;
  OracleGroups groups;
  for (const auto& run : runs) {
    auto it = index.try_emplace({run.changing_world, run.scenario, run.proc_s}, index.size()).first;
    groups.of_run.push_back(it->second);
  }
  groups.count = index.size();
  groups.stable_twin.resize(groups.count);
  for (const auto& [key, group] : index) {
    const auto& [changing, scenario, proc] = key;
    if (!changing) continue;
    if (auto twin = index.find({false, scenario, proc}); twin != index.end())
      groups.stable_twin[group] = twin->second;
  }
  return groups;
}

// How many first days the stable and changing worlds share: the same p everywhere and the same
// events in every trace (0 without a changing world).
int shared_world_days(const Worlds& worlds, const Traces& traces) {
  if (!worlds.changing) return 0;
  const world::World& a = worlds.stable;
  const world::World& b = *worlds.changing;
  if (a.poi_count() != b.poi_count()) return 0;
  const int days = std::min(a.day_count(), b.day_count());
  for (int day = 0; day < days; ++day) {
    for (int poi = 1; poi <= a.poi_count(); ++poi) {
      for (int hour = 0; hour < 24; ++hour) {
        if (a.p(day, poi, hour) != b.p(day, poi, hour)) return day;
        for (std::size_t k = 0; k < traces.stable.size(); ++k)
          if (traces.stable[k].event(day, poi, hour) != traces.changing[k].event(day, poi, hour))
            return day;
      }
    }
  }
  return days;
}

// Learned runs that fly the same first days are flown once: a run forks from its parent's state
// at its fork day (LearnedPolicy::fork, which refuses anything inexact) and copies the parent's
// rows before it. Two learned runs of one scenario and procT with the same settings but memory H
// and reset method share their first days
//  - in the same world, up to the smaller H of the two that differ (until then no key holds
//    more than H entries and no detector has checked a day);
//  - across the stable and changing worlds, while the worlds and traces agree (the changing world
//    is the stable one until its change day), given the same settings.
// Each run's parent is the more general run (stable world first, then larger H, then fewer resets)
// sharing the most days with it; that order keeps the forks a forest. The other policies' runs
// in the changing world fork from their stable runs (E4's from E5's at procT 10) when the policy
// can be copied (Policy::clone).
struct Forks {
  std::vector<std::optional<std::size_t>> parent;  // per run
  std::vector<int> day;                            // per run: its first own day
  std::vector<std::vector<std::size_t>> children;  // per run, by fork day
};

// Whether a run's policy can be copied at a fork (CampaignTasks::fork): the policy says.
bool copyable(const PolicySpec& spec, const world::World& world) {
  const auto made = make_run_policy(spec, world);
  return made && (*made)->clone() != nullptr;
}

Forks plan_forks(const std::vector<Run>& runs, const Worlds& worlds, int world_days) {
  const std::size_t n = runs.size();
  Forks forks{std::vector<std::optional<std::size_t>>(n), std::vector<int>(n, 0),
              std::vector<std::vector<std::size_t>>(n)};
  static constexpr int kAll = std::numeric_limits<int>::max();
  auto days_of = [&](const Run& r) {
    return r.changing_world ? worlds.changing->day_count() : worlds.stable.day_count();
  };
  // Larger is more general.
  auto rank = [](const Run& r) {
    const auto& l = r.policy.learned;
    return std::make_tuple(!r.changing_world, l.memory.value_or(kAll), -static_cast<int>(l.reset));
  };
  auto shared_days = [&](const Run& a, const Run& b) {
    if (a.scenario != b.scenario || a.proc_s != b.proc_s) return 0;
    policies::LearnerSettings la = a.policy.learned, lb = b.policy.learned;
    const bool same_learning = la == lb;
    la.memory = lb.memory;
    la.reset = lb.reset;
    if (!(la == lb)) return 0;
    int shared = std::min(days_of(a), days_of(b));
    if (a.changing_world != b.changing_world) {
      if (!same_learning) return 0;
      shared = std::min(shared, world_days);
    }
    if (!same_learning) {
      shared = std::min(shared, a.policy.learned.memory.value_or(kAll));
      shared = std::min(shared, b.policy.learned.memory.value_or(kAll));
    }
    return shared;
  };
  for (std::size_t b = 0; b < n; ++b) {
    if (runs[b].policy.kind != policies::PolicyKind::learned) {
      // A copyable policy flies the changing world as the stable one until the worlds differ:
      // such a run forks from the same policy's stable run (a copy, see fork()).
      if (!runs[b].changing_world || world_days <= 0 || !copyable(runs[b].policy, *worlds.changing))
        continue;
      for (std::size_t a = 0; a < n; ++a) {
        if (runs[a].changing_world || runs[a].policy.kind != runs[b].policy.kind ||
            runs[a].scenario != runs[b].scenario || runs[a].proc_s != runs[b].proc_s)
          continue;
        forks.parent[b] = a;
        forks.day[b] = std::min({world_days, days_of(runs[a]), days_of(runs[b])});
        forks.children[a].push_back(b);
        break;
      }
      continue;
    }
    int best = 0;
    for (std::size_t a = 0; a < n; ++a) {
      if (a == b || runs[a].policy.kind != policies::PolicyKind::learned) continue;
      if (!(rank(runs[b]) < rank(runs[a]) || (rank(runs[b]) == rank(runs[a]) && a < b))) continue;
      const int shared = shared_days(runs[a], runs[b]);
      // Ties go to the most general parent, so siblings fork from one root.
      if (shared > best || (shared == best && shared > 0 && forks.parent[b] &&
                            rank(runs[*forks.parent[b]]) < rank(runs[a]))) {
        best = shared;
        forks.parent[b] = a;
      }
    }
    if (best > 0) {
      forks.day[b] = best;
      forks.children[*forks.parent[b]].push_back(b);
    } else {
      forks.parent[b].reset();
    }
  }
  for (auto& c : forks.children)
    std::stable_sort(c.begin(), c.end(),
                     [&](std::size_t x, std::size_t y) { return forks.day[x] < forks.day[y]; });
  return forks;
}

// Every (family, trace) is a task, a family being a run that forks from no other and the runs
// that fork from it (plan_forks); each writes only its own runs' slots of that trace, so the
// result does not depend on the number of threads or their timing. The oracle campaign a run
// needs is flown by the first task that needs it (SharedOracle).
class CampaignTasks {
 public:
  CampaignTasks(Reproduction& out, int traces, const Worlds& worlds, const Traces& trace_sets,
                const MissionSetups& setups,
                std::function<void(const Reproduction&, std::size_t)> on_experiment_flown)
      : out_(out),
        runs_(out.runs),
        traces_(static_cast<std::size_t>(traces)),
        worlds_(worlds),
        trace_sets_(trace_sets),
        setups_(setups),
        total_(runs_.size() * traces_),
        oracle_groups_(group_oracles(runs_)),
        oracle_(oracle_groups_.count * traces_),
        world_days_(shared_world_days(worlds, trace_sets)),
        forks_(plan_forks(runs_, worlds, world_days_)),
        on_experiment_flown_(std::move(on_experiment_flown)),
        traces_left_(runs_.size()),
        runs_left_(out.cells.size()),
        experiments_of_run_(runs_.size()) {
    for (auto& left : traces_left_) left = traces_;
    for (std::size_t e = 0; e < out.cells.size(); ++e) {
      std::vector<std::size_t> shown;
      for (const auto& cell : out.cells[e]) shown.push_back(cell.run);
      std::sort(shown.begin(), shown.end());
      shown.erase(std::unique(shown.begin(), shown.end()), shown.end());
      runs_left_[e] = shown.size();
      for (std::size_t r : shown) experiments_of_run_[r].push_back(e);
    }
    order_runs();
    // Families in the order of their first run.
    for (std::size_t r : order_) {
      std::size_t root = r;
      while (forks_.parent[root]) root = *forks_.parent[root];
      if (std::find(roots_.begin(), roots_.end(), root) == roots_.end()) roots_.push_back(root);
    }
  }

  // The run flown in the position-th place.
  std::size_t run_in_order(std::size_t position) const { return order_[position]; }

  // Before the workers start: experiments that show no run (nothing to wait for).
  void report_empty_experiments() {
    if (!on_experiment_flown_) return;
    for (std::size_t e = 0; e < runs_left_.size(); ++e)
      if (runs_left_[e].load() == 0) on_experiment_flown_(out_, e);
  }

  // One worker: flies tasks until none is left, then wakes wait_for_progress.
  void work() {
    const std::size_t tasks = roots_.size() * traces_;
    for (std::size_t task = next_++; task < tasks; task = next_++)
      fly_family(roots_[task / traces_], static_cast<int>(task % traces_));
    std::lock_guard lock(progress_mutex_);
    progress_.notify_all();
  }

  // Waits up to `period` or until a worker has run out of tasks (the last one to finish ends
  // the wait at once, instead of the end of a period).
  void wait_for_progress(std::chrono::milliseconds period) {
    std::unique_lock lock(progress_mutex_);
    progress_.wait_for(lock, period, [&] { return done() == total(); });
  }

 private:
  struct Flying {
    std::size_t run;
    std::unique_ptr<policies::Policy> policy;
    int from_day;  // the days before it are the parent's rows
  };

  void fail(const Error& error) {
    std::lock_guard lock(failure_mutex_);
    if (!failure_) failure_ = error;
  }

  // Flies a family's runs on trace k, each from its fork day on.
  void fly_family(std::size_t root, int k) {
    std::vector<Flying> flying;
    auto made = make_run_policy(runs_[root].policy, world_of(root));
    if (made) {
      flying.push_back({root, std::move(*made), 0});
    } else {
      fail(made.error());  // checked before the workers started; kept as a value all the same
      count_done(root);    // the progress loop counts every task
    }
    while (!flying.empty()) {
      Flying node = std::move(flying.back());
      flying.pop_back();
      Run& run = runs_[node.run];
      const world::World& w = world_of(node.run);
      const world::Trace& trace = run.changing_world
                                      ? trace_sets_.changing[static_cast<std::size_t>(k)]
                                      : trace_sets_.stable[static_cast<std::size_t>(k)];
      sim::CampaignRequest campaign;
      campaign.start_clock_s = run.start_clock_s;
      campaign.trace_index = k;
      campaign.last_day = w.day_count() - 1;
      const sim::MissionSetup& setup = *setups_.by_proc.at(run.proc_s);
      const auto oracle_times = oracle_times_of(node.run, k, setup, campaign);
      auto& rows = run.by_trace[static_cast<std::size_t>(k)];
      // Days from..last_day flown onto rows.
      auto fly = [&](int from, int last_day) {
        if (last_day < from) return;
        sim::CampaignRequest part = campaign;
        part.first_day = from;
        part.last_day = last_day;
        const auto flown =
            sim::run_campaign(setup, trace, *node.policy, part,
                              std::span<const double>(oracle_times)
                                  .subspan(static_cast<std::size_t>(from),
                                           static_cast<std::size_t>(last_day - from) + 1));
        rows.insert(rows.end(), flown.begin(), flown.end());
      };
      int day = node.from_day;
      for (std::size_t child : forks_.children[node.run]) {
        const int fork_day = forks_.day[child];
        fly(day, fork_day - 1);
        day = std::max(day, fork_day);
        auto forked = fork(*node.policy, run.policy, runs_[child].policy);
        if (!forked) {
          fail(forked.error().prefixed(fmt::format("policy {}", runs_[child].policy.label)));
          count_done(child);
          continue;
        }
        auto& child_rows = runs_[child].by_trace[static_cast<std::size_t>(k)];
        child_rows.assign(rows.begin(), rows.begin() + fork_day);
        flying.push_back({child, std::move(*forked), fork_day});
      }
      fly(day, campaign.last_day);
      // Each mission and its oracle comparison, as the experiments define them (a shared
      // oracle campaign or first days shared with another run count once per run).
      missions_ += 2 * static_cast<std::size_t>(w.day_count());
      finished(node.run);
      ++done_;
    }
  }

  // A policy's fork for another run: the learned policy's for the child's settings; the others
  // (plan_forks: the same policy in the other world) are its clone().
  static Expected<std::unique_ptr<policies::Policy>> fork(const policies::Policy& policy,
                                                          const PolicySpec& parent,
                                                          const PolicySpec& child) {
    if (const auto* learned = dynamic_cast<const policies::LearnedPolicy*>(&policy)) {
      auto forked = learned->fork(child.learned);
      if (!forked) return forked.error();
      return std::unique_ptr<policies::Policy>(std::move(*forked));
    }
    if (auto copy = policy.clone(); copy && child.kind == parent.kind) return copy;
    return Error{ErrorCode::invalid_input, fmt::format("fork: the {} policy cannot fork into {}",
                                                       policy.name(), child.label)};
  }

  // The oracle's times for run r on trace k (campaign: its request). In the changing world, the
  // days it shares with the stable world are the stable oracle's (the same p and events on
  // those days; shared_world_days), so only the later days are flown.
  std::span<const double> oracle_times_of(std::size_t r, int k, const sim::MissionSetup& setup,
                                          const sim::CampaignRequest& campaign) {
    const auto trace_k = static_cast<std::size_t>(k);
    const std::size_t group = oracle_groups_.of_run[r];
    const world::World& w = world_of(r);
    const world::Trace& trace =
        runs_[r].changing_world ? trace_sets_.changing[trace_k] : trace_sets_.stable[trace_k];
    const auto& twin = oracle_groups_.stable_twin[group];
    const int shared = std::min(world_days_, worlds_.stable.day_count());
    if (!runs_[r].changing_world || !twin || shared <= 0)
      return oracle_.times(group * traces_ + trace_k, setup, w, trace, campaign);
    return oracle_.times(group * traces_ + trace_k, [&] {
      sim::CampaignRequest stable_days = campaign;
      stable_days.first_day = 0;
      stable_days.last_day = worlds_.stable.day_count() - 1;
      const auto head = oracle_.times(*twin * traces_ + trace_k, setup, worlds_.stable,
                                      trace_sets_.stable[trace_k], stable_days);
      sim::CampaignRequest later = campaign;
      later.first_day = shared;
      std::vector<double> times(head.begin(), head.begin() + shared);
      const auto flown = sim::oracle_campaign(setup, w, trace, later);
      times.insert(times.end(), flown.begin(), flown.end());
      return times;
    });
  }

  // A run that will not be flown, and every run that forks from it, count as done.
  void count_done(std::size_t r) {
    for (std::size_t child : forks_.children[r]) count_done(child);
    ++done_;
  }

  const world::World& world_of(std::size_t r) const {
    return runs_[r].changing_world ? *worlds_.changing : worlds_.stable;
  }

 public:
  // Counts a (run, trace) done; the worker that completes an experiment's last run reports it
  // (acq_rel: it sees every other worker's writes to those runs).
  void finished(std::size_t r) {
    if (!on_experiment_flown_) return;
    if (traces_left_[r].fetch_sub(1, std::memory_order_acq_rel) != 1) return;
    for (std::size_t e : experiments_of_run_[r])
      if (runs_left_[e].fetch_sub(1, std::memory_order_acq_rel) == 1) on_experiment_flown_(out_, e);
  }

  // The order the runs are flown in (it changes no result, only when each experiment is
  // complete): experiment by experiment, always the one with the least left to fly next, so
  // experiments complete one after the other and their figures are drawn while the rest flies
  // (only the last one's is left at the end). Cost: days flown, a learned policy's mission
  // counted as kLearnedMissionCost static ones (it fits a model each day).
  void order_runs() {
    constexpr double kLearnedMissionCost = 20;
    std::vector<double> cost(runs_.size());
    for (std::size_t r = 0; r < runs_.size(); ++r) {
      const world::World& w = runs_[r].changing_world ? *worlds_.changing : worlds_.stable;
      cost[r] = static_cast<double>(w.day_count()) *
                (runs_[r].policy.kind == policies::PolicyKind::learned ? kLearnedMissionCost : 1);
    }
    std::vector<bool> placed(runs_.size(), false);
    std::vector<bool> done(out_.cells.size(), false);
    auto left_to_fly = [&](std::size_t e) {
      double left = 0;
      for (const auto& cell : out_.cells[e])
        if (!placed[cell.run]) left += cost[cell.run];
      return left;
    };
    for (std::size_t round = 0; round < out_.cells.size(); ++round) {
      std::size_t next = out_.cells.size();
      double least = 0;
      for (std::size_t e = 0; e < out_.cells.size(); ++e) {
        if (done[e]) continue;
        const double left = left_to_fly(e);
        if (next == out_.cells.size() || left < least) {
          next = e;
          least = left;
        }
      }
      done[next] = true;
      for (const auto& cell : out_.cells[next]) {
        if (placed[cell.run]) continue;
        placed[cell.run] = true;
        order_.push_back(cell.run);
      }
    }
    for (std::size_t r = 0; r < runs_.size(); ++r)
      if (!placed[r]) order_.push_back(r);
  }

  std::size_t total() const { return total_; }
  std::size_t done() const { return done_.load(); }
  std::size_t missions() const { return missions_.load(); }
  const std::optional<Error>& failure() const { return failure_; }

 private:
  Reproduction& out_;
  std::vector<Run>& runs_;
  std::size_t traces_;
  const Worlds& worlds_;
  const Traces& trace_sets_;
  const MissionSetups& setups_;
  std::size_t total_;
  OracleGroups oracle_groups_;
  sim::SharedOracle oracle_;  // [group * traces + trace]
  int world_days_;            // the first days the stable and changing worlds share
  Forks forks_;
  std::vector<std::size_t> roots_;  // the families' first runs, in the order they are flown
  std::atomic<std::size_t> next_{0};
  std::atomic<std::size_t> done_{0};
  std::atomic<std::size_t> missions_{0};
  std::optional<Error> failure_;
  std::mutex failure_mutex_;
  std::function<void(const Reproduction&, std::size_t)> on_experiment_flown_;
  std::vector<std::atomic<std::size_t>> traces_left_;  // per run
  std::vector<std::atomic<std::size_t>> runs_left_;    // per experiment
  std::vector<std::vector<std::size_t>> experiments_of_run_;
  std::vector<std::size_t> order_;  // runs in the order they are flown
  std::mutex progress_mutex_;
  std::condition_variable progress_;
};

// Runs the tasks on request.jobs threads; with on_progress, the calling thread reports the
// progress (naming the experiment that owns the last finished run) and works in between.
void fly_campaigns(const ReproduceRequest& request, const std::vector<std::string>& run_owner,
                   CampaignTasks& tasks) {
  const int jobs = std::max(1, request.jobs);
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back([&tasks] { tasks.work(); });
  if (request.on_progress) {
    std::thread last([&tasks] { tasks.work(); });
    const std::size_t total = tasks.total();
    std::size_t reported = 0;
    while (reported < total) {
      tasks.wait_for_progress(std::chrono::milliseconds(50));
      const std::size_t now = tasks.done();
      if (now != reported) {
        reported = now;
        const std::size_t r = tasks.run_in_order(std::min(reported, total - 1) /
                                                 static_cast<std::size_t>(request.traces));
        request.on_progress({run_owner[r], reported, total});
      }
    }
    last.join();
  } else {
    tasks.work();
  }
  for (auto& t : threads) t.join();
}

Expected<mission::Plan> load_request_plan(const ReproduceRequest& request) {
  auto plan = mission::load_plan(request.plan_override.empty() ? request.setup.plan
                                                               : request.plan_override);
  if (!plan)
    return request.plan_override.empty()
               ? app::at_setting(request.setup, "mission.plan", plan.error())
               : plan.error();
  return plan;
}

}  // namespace

Expected<Reproduction> reproduce(const ReproduceRequest& request) {
  const auto wall_start = std::chrono::steady_clock::now();
  Reproduction out;
  out.setup = request.setup;
  const auto& setup = request.setup;

  auto experiments = paper_experiments(setup);
  if (!experiments) return experiments.error();
  if (auto selected = select_experiments(request, *experiments, out); !selected)
    return selected.error();

  // The environment: plan, flight model (and its validations), worlds, traces.
  auto plan = load_request_plan(request);
  if (!plan) return plan.error();
  auto made_model = app::make_flight_model(setup, request.params_file, request.calibration_file);
  if (!made_model) return made_model.error();
  std::unique_ptr<flight::FlightModel> model = std::move(*made_model);
  out.flight_description = model->describe();
  // The validations need only the flight model, and the traces only the worlds: each runs on a
  // thread of its own beside the mission setups (they write parts of `out` nothing else
  // touches meanwhile), and both are joined before any campaign flies. An error of the
  // validations still comes first, as when they ran before the rest.
  Status validated = Ok{};
  std::jthread validations([&] { validated = run_validations(request, *model, out); });
  const auto validated_first = [&](const Error& later) -> Error {
    if (validations.joinable()) validations.join();
    return validated ? later : validated.error();
  };
  auto worlds = load_worlds(request, *plan, out);
  if (!worlds) return validated_first(worlds.error());
  Traces traces;
  std::jthread tracing([&] { traces = generate_traces(*worlds, request.traces); });
  auto setups = make_mission_setups(setup, *plan, *model, worlds->stable, out);
  if (!setups) return validated_first(setups.error());
  for (const auto& s : setup.scenarios) out.scenario_names.push_back(s.name);

  const std::vector<std::string> run_owner = plan_runs(request, *setups, out);
  if (auto checked = check_run_policies(out, worlds->stable); !checked)
    return validated_first(checked.error());
  validations.join();
  if (!validated) return validated.error();
  tracing.join();

  CampaignTasks tasks(out, request.traces, *worlds, traces, *setups, request.on_experiment_flown);
  tasks.report_empty_experiments();
  fly_campaigns(request, run_owner, tasks);
  if (tasks.failure()) return *tasks.failure();
  out.missions_flown = tasks.missions();
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

}  // namespace staygo::experiments
