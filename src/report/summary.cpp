#include "report/summary.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace staygo::report {

std::vector<double> mean_ri_by_day(const experiments::Run& run) {
  std::vector<double> mean;
  for (const auto& trace : run.by_trace) {
    if (mean.empty()) mean.assign(trace.size(), 0.0);
    for (std::size_t d = 0; d < trace.size(); ++d) mean[d] += trace[d].ri_percent;
  }
  for (auto& m : mean) m /= static_cast<double>(run.by_trace.size());
  return mean;
}

std::vector<double> mean_time_by_day(const experiments::Run& run) {
  std::vector<double> mean;
  for (const auto& trace : run.by_trace) {
    if (mean.empty()) mean.assign(trace.size(), 0.0);
    for (std::size_t d = 0; d < trace.size(); ++d) mean[d] += trace[d].mission_time_s;
  }
  for (auto& m : mean) m /= static_cast<double>(run.by_trace.size());
  return mean;
}

double mean_over_days(const std::vector<double>& by_day, int first, int last) {
  double sum = 0;
  int n = 0;
  for (int d = first; d <= last && d < static_cast<int>(by_day.size()); ++d, ++n) {
    sum += by_day[static_cast<std::size_t>(d)];
  }
  return n ? sum / n : std::nan("");
}

namespace {
// Mean and standard error of the mean over traces.
std::pair<double, double> mean_and_se(const std::vector<double>& v) {
  const auto n = static_cast<double>(v.size());
  if (v.empty()) return {std::nan(""), std::nan("")};
  double sum = 0;
  for (double x : v) sum += x;
  const double mean = sum / n;
  if (v.size() < 2) return {mean, 0.0};
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / (n - 1) / n)};
}
}  // namespace

Convergence convergence(const experiments::Run& run, int last_day) {
  Convergence c;
  c.plateau_first_day = (last_day + 1) / 2;
  std::vector<double> per_trace;
  for (const auto& trace : run.by_trace) {
    double sum = 0;
    int n = 0;
    for (int d = c.plateau_first_day; d <= last_day && d < static_cast<int>(trace.size()); ++d, ++n)
      sum += trace[static_cast<std::size_t>(d)].ri_percent;
    if (n) per_trace.push_back(sum / n);
  }
  std::tie(c.plateau_ri, c.plateau_se) = mean_and_se(per_trace);
  int last_above = -1;
  for (int d = 0; d <= last_day; ++d) {
    std::vector<double> day;
    for (const auto& trace : run.by_trace)
      if (d < static_cast<int>(trace.size()))
        day.push_back(trace[static_cast<std::size_t>(d)].ri_percent);
    const auto [mean, se] = mean_and_se(day);
    if (mean - c.plateau_ri > kConvergenceZ * std::sqrt(se * se + c.plateau_se * c.plateau_se))
      last_above = d;
  }
  c.day = last_above + 1;
  return c;
}

const experiments::Run* find_run(const experiments::Reproduction& r, const std::string& id,
                                 const std::string& policy, const std::string& scenario,
                                 double proc_s) {
  for (std::size_t e = 0; e < r.experiments.size(); ++e) {
    if (r.experiments[e].id != id) continue;
    for (const auto& c : r.cells[e]) {
      if (c.policy == policy && c.scenario == scenario && (proc_s < 0 || c.proc_s == proc_s)) {
        return &r.runs[c.run];
      }
    }
  }
  return nullptr;
}

namespace {

// A run the summary needs; a custom setup that lacks it (experiments.memories without
// learning.memory, say) is told so instead of reading a null pointer.
const experiments::Run& need(const experiments::Reproduction& r, const std::string& id,
                             const std::string& policy, const std::string& scenario,
                             double proc_s = -1) {
  const experiments::Run* run = find_run(r, id, policy, scenario, proc_s);
  if (!run) {
    throw std::runtime_error(fmt::format(
        "summary: {} has no run of '{}' in scenario {}{} (check experiments.memories and "
        "experiments.proc_times_s against [learning] and [mission] in the setup)",
        id, policy, scenario, proc_s < 0 ? std::string() : fmt::format(" at procT {} s", proc_s)));
  }
  return *run;
}

bool has(const experiments::Reproduction& r, const std::string& id) {
  return std::any_of(r.experiments.begin(), r.experiments.end(),
                     [&](const auto& e) { return e.id == id; });
}

double round_to(double v, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::round(v * s) / s;
}

std::string memory_label(const std::string& m) { return m; }

nlohmann::json paper_values() {
  return {
      {"ri_tree_by_memory", {{"8", 1.8}, {"12", 0.7}, {"16", 0.7}, {"20", 0.6}}},
      {"convergence_day", 12},
      {"fpr", {{"reset1", 0.1}, {"reset2", 3.1}}},
      {"ri_after_day12_reset",
       {{"out", {{"reset1", 0.7}, {"reset2", 1.3}}},
        {"out-in", {{"reset1", 0.3}, {"reset2", 0.7}}},
        {"in-out", {{"reset1", 1.0}, {"reset2", 1.7}}}}},
      {"ri_by_regressor", {{"tree", 0.7}, {"bayes", 4.8}, {"linear", 4.4}}},
      {"gain_vs",
       {{"wait", {{"percent", 25.8}, {"minutes", 5.2}}},
        {"go", {{"percent", 14.0}, {"minutes", 3.5}}},
        {"random", {{"percent", 13.6}, {"minutes", 2.8}}}}},
      {"claims",
       {"stable world, out scenario: Go better than Wait",
        "stable world, in-out scenario: Wait better than Go (before the change)",
        "changing world: reset variants adapt faster than H = 8; H = inf fails to adapt"}},
  };
}

}  // namespace

namespace {

// What every part of the summary reads.
struct SummaryContext {
  explicit SummaryContext(const experiments::Reproduction& reproduction)
      : r(reproduction),
        setup(reproduction.setup),
        last_stable(reproduction.stable_days - 1),  // 30 in the paper setup
        scenarios(reproduction.scenario_names),
        chosen_h(policies::memory_text(reproduction.setup.learning.memory)),
        proc(reproduction.setup.tasks.proc_s) {
    for (const auto& m : setup.memories) memories.push_back(policies::memory_text(m));
  }
  // The learned policy's label for memory h and a reset ("" for none), as E1 names it.
  std::string label(const std::string& h, const std::string& reset) const {
    return fmt::format("{}-H{}{}", learning::to_string(setup.learning.regressor), h,
                       reset.empty() ? "" : "-" + reset);
  }

  const experiments::Reproduction& r;
  const app::SetupConfig& setup;
  int last_stable;
  const std::vector<std::string>& scenarios;
  std::string chosen_h;
  std::vector<std::string> memories;
  double proc;
};

// E1: RI by memory size, convergence, the resets' false positive rate.
void summarize_memories(const SummaryContext& c, nlohmann::json& s) {
  const experiments::Reproduction& r = c.r;
  const app::SetupConfig& setup = c.setup;
  const int last_stable = c.last_stable;
  const auto& scenarios = c.scenarios;
  auto& by_memory = s["ri_tree_by_memory"];
  auto& after12 = s["ri_tree_by_memory_after_day12"];
  for (const auto& m : c.memories) {
    double all = 0, late = 0;
    for (const auto& sc : scenarios) {
      const auto ri = mean_ri_by_day(need(r, "E1", c.label(m, ""), sc));
      all += mean_over_days(ri, 1, last_stable);
      late += mean_over_days(ri, 12, last_stable);
    }
    by_memory[memory_label(m)] = round_to(all / static_cast<double>(scenarios.size()), 4);
    after12[memory_label(m)] = round_to(late / static_cast<double>(scenarios.size()), 4);
  }
  for (const auto& sc : scenarios) {
    const experiments::Run& run = need(r, "E1", c.label(c.chosen_h, ""), sc);
    // The noise-robust rule (convergence()), and the plain threshold rule beside it: the
    // first day after which the mean RI stays below convergence_ri_percent.
    const auto c = convergence(run, last_stable);
    s["convergence_day"][sc] = c.day;
    s["convergence_plateau_ri"][sc] = round_to(c.plateau_ri, 4);
    const auto ri = mean_ri_by_day(run);
    int day = -1;
    for (int d = last_stable; d >= 0; --d) {
      if (ri[static_cast<std::size_t>(d)] < setup.convergence_ri_percent)
        day = d;
      else
        break;
    }
    s["convergence_day_below_threshold"][sc] = day;
  }
  s["convergence_ri_percent"] = setup.convergence_ri_percent;
  for (const std::string reset : {"reset1", "reset2"}) {
    int resets = 0, days = 0;
    for (const auto& sc : scenarios) {
      const experiments::Run* run = &need(r, "E1", c.label(c.chosen_h, reset), sc);
      for (const auto& trace : run->by_trace) {
        for (const auto& row : trace) {
          if (row.day < 1 || row.day > last_stable) continue;
          ++days;
          resets += row.reset;
        }
      }
      s["ri_after_day12_reset"][sc][reset] =
          round_to(mean_over_days(mean_ri_by_day(*run), 12, last_stable), 4);
    }
    s["fpr"][reset] = round_to(100.0 * resets / std::max(1, days), 4);
  }
}

// E3: RI by probability estimator.
void summarize_regressors(const SummaryContext& c, nlohmann::json& s) {
  const experiments::Reproduction& r = c.r;
  const int last_stable = c.last_stable;
  const auto& scenarios = c.scenarios;
  for (const std::string reg : {"tree", "bayes", "linear"}) {
    double all = 0;
    for (const auto& sc : scenarios) {
      all += mean_over_days(mean_ri_by_day(need(r, "E3", reg, sc)), 1, last_stable);
    }
    s["ri_by_regressor"][reg] = round_to(all / static_cast<double>(scenarios.size()), 4);
  }
}

// E5: RI by policy and the learned policy's time gain against each static one.
void summarize_policies(const SummaryContext& c, nlohmann::json& s) {
  const experiments::Reproduction& r = c.r;
  const app::SetupConfig& setup = c.setup;
  const int last_stable = c.last_stable;
  const auto& scenarios = c.scenarios;
  for (const auto& sc : scenarios) {
    // The paper's four, and the adaptive policy beyond the paper where the run has it.
    for (const std::string p : {"wait", "go", "random", "learned", "adaptive"}) {
      const experiments::Run* run = find_run(r, "E5", p, sc, c.proc);
      if (run)
        s["policy_ri"][sc][p] = round_to(mean_over_days(mean_ri_by_day(*run), 12, last_stable), 4);
    }
  }
  for (const std::string b : {"wait", "go", "random"}) {
    nlohmann::json best = {{"percent", -1e300}};
    double best_minutes = -1e300;
    for (const auto& sc : scenarios) {
      for (double pt : setup.proc_times_s) {
        const double tb =
            mean_over_days(mean_time_by_day(need(r, "E5", b, sc, pt)), 12, last_stable);
        const double tl =
            mean_over_days(mean_time_by_day(need(r, "E5", "learned", sc, pt)), 12, last_stable);
        const double percent = 100.0 * (tb - tl) / tb;
        if (percent > best["percent"].get<double>()) {
          best = {{"percent", round_to(percent, 4)},
                  {"minutes", round_to((tb - tl) / 60.0, 4)},
                  {"scenario", sc},
                  {"proc_time_s", pt}};
        }
        best_minutes = std::max(best_minutes, (tb - tl) / 60.0);
      }
    }
    best["max_minutes"] = round_to(best_minutes, 4);
    s["gain_vs"][b] = best;
  }
}

// E2: RI after the change, by memory.
void summarize_adaptation(const SummaryContext& c, nlohmann::json& s) {
  const experiments::Reproduction& r = c.r;
  const int first = std::max(0, r.change_day);
  const int last = r.changing_days - 1;
  for (std::size_t e = 0; e < r.experiments.size(); ++e) {
    if (r.experiments[e].id != "E2") continue;
    for (const auto& c : r.cells[e]) {
      s["adaptation"][c.policy][c.scenario] =
          round_to(mean_over_days(mean_ri_by_day(r.runs[c.run]), first, last), 4);
    }
  }
}

// E4: RI by policy before and after the change.
void summarize_changing_world(const SummaryContext& c, nlohmann::json& s) {
  const experiments::Reproduction& r = c.r;
  const auto& scenarios = c.scenarios;
  const int last = r.changing_days - 1;
  for (const auto& sc : scenarios) {
    for (const std::string p : {"wait", "go", "random", "learned", "adaptive"}) {
      const experiments::Run* run =
          p == "adaptive" ? find_run(r, "E4", p, sc) : &need(r, "E4", p, sc);
      if (run == nullptr) continue;
      const auto ri = mean_ri_by_day(*run);
      s["policy_ri_changing"][sc][p] = {
          {"before_change", round_to(mean_over_days(ri, 1, std::max(1, r.change_day) - 1), 4)},
          {"after_change", round_to(mean_over_days(ri, std::max(0, r.change_day), last), 4)}};
      // The change day itself, the hardest mission for a policy that learns during it.
      if (p == "adaptive" || p == "learned")
        s["policy_ri_changing"][sc][p]["change_day"] =
            round_to(r.change_day >= 0 && static_cast<std::size_t>(r.change_day) < ri.size()
                         ? ri[static_cast<std::size_t>(r.change_day)]
                         : 0.0,
                     4);
    }
  }
}

// The setup the numbers come from, the seeds, and the run's size and wall time.
void summarize_configuration(const SummaryContext& c, nlohmann::json& s) {
  const experiments::Reproduction& r = c.r;
  const app::SetupConfig& setup = c.setup;
  s["paper"] = paper_values();
  auto& config = s["configuration"];
  config["source"] = setup.source;
  config["plan"] = setup.plan;
  config["sense_time_s"] = setup.tasks.sense_s;
  config["proc_time_s"] = setup.tasks.proc_s;
  config["action_time_s"] = setup.tasks.action_s;
  config["flight"] = r.flight_description;
  config["profile"] = std::string(flight::to_string(setup.profile));
  config["regressor"] = std::string(learning::to_string(setup.learning.regressor));
  config["memory"] = c.chosen_h;
  config["reset"] = std::string(learning::to_string(setup.learning.reset));
  config["op_time_s"] = setup.learning.op_time_s;
  config["memories"] = c.memories;
  config["proc_times_s"] = setup.proc_times_s;
  config["experiments"] = nlohmann::json::array();
  for (const auto& e : r.experiments) config["experiments"].push_back(e.id);
  for (const auto& run : r.runs) {
    if (run.proc_s == c.proc && !run.changing_world)
      config["start_clock_s"][run.scenario] = run.start_clock_s;
  }
  s["seeds"] = {
      {"traces",
       fmt::format("trace k from SplitMix64(k), k = 0..{}",
                   r.runs.empty() ? 0 : static_cast<int>(r.runs.front().by_trace.size()) - 1)},
      {"random_policy", "SplitMix64(k * 1000003 + day + (0x5EED << 32))"},
      {"learning_seed", setup.learning.seed}};
  // The one field that differs between two identical runs.
  s["wall_time_s"] = round_to(r.wall_s, 3);
  s["missions_simulated"] = r.missions_flown;
}

}  // namespace

nlohmann::json summarize(const experiments::Reproduction& r) {
  const SummaryContext c(r);
  nlohmann::json s;
  if (has(r, "E1")) summarize_memories(c, s);
  if (has(r, "E3")) summarize_regressors(c, s);
  if (has(r, "E5")) summarize_policies(c, s);
  if (has(r, "E2")) summarize_adaptation(c, s);
  if (has(r, "E4")) summarize_changing_world(c, s);
  summarize_configuration(c, s);
  return s;
}

}  // namespace staygo::report
