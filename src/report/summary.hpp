#pragma once
// Numbers from a reproduction: per-day means over traces, and the summary.json of paper-setup §7.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "experiments/reproduce.hpp"

namespace staygo::report {

// RI (%) of each day averaged over the traces.
std::vector<double> mean_ri_by_day(const experiments::Run& run);
// Mission time (s) of each day averaged over the traces.
std::vector<double> mean_time_by_day(const experiments::Run& run);
// Average of a per-day series over days first..last (inclusive).
double mean_over_days(const std::vector<double>& by_day, int first, int last);

// When a learner has converged (paper-setup §7's "reaches the oracle's performance by day 12"),
// by a rule robust to the day-to-day noise of a mean over a few traces: the plateau is the mean
// RI over the second half of days 0..last_day; a day is above it when its mean over traces
// exceeds the plateau by more than z = 3 standard errors (of the day's mean and the plateau's,
// from the spread over traces): a one-sided test with a family-wise level of about 95 % over
// 30 days (Bonferroni: 0.05 / 31 per day gives z = 2.96). The learner has converged from the
// day after the last day above its plateau.
struct Convergence {
  int day = 0;            // first day from which no day is above the plateau
  double plateau_ri = 0;  // the plateau's mean RI (%)
  double plateau_se = 0;  // its standard error
  int plateau_first_day = 0;
};
Convergence convergence(const experiments::Run& run, int last_day);
inline constexpr double kConvergenceZ = 3.0;

// The run of experiment `id` for (policy label, scenario, procT); nullptr if not reproduced.
const experiments::Run* find_run(const experiments::Reproduction& r, const std::string& id,
                                 const std::string& policy, const std::string& scenario,
                                 double proc_s = -1);

// summary.json: the paper-setup §7 results, ours and the paper's, plus configuration and timing.
nlohmann::json summarize(const experiments::Reproduction& r);

}  // namespace staygo::report
