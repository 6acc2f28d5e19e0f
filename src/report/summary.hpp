#pragma once
// Numbers from a reproduction: per-day means over traces, and the summary.json of paper-setup §7.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "experiments/reproduce.hpp"

namespace staygo::experiments {

// RI (%) of each day averaged over the traces.
std::vector<double> mean_ri_by_day(const Run& run);
// Mission time (s) of each day averaged over the traces.
std::vector<double> mean_time_by_day(const Run& run);
// Average of a per-day series over days first..last (inclusive).
double mean_over_days(const std::vector<double>& by_day, int first, int last);

// The run of experiment `id` for (policy label, scenario, procT); nullptr if not reproduced.
const Run* find_run(const Reproduction& r, const std::string& id, const std::string& policy,
                    const std::string& scenario, double proc_s = -1);

// summary.json: the paper-setup §7 results, ours and the paper's, plus configuration and timing.
nlohmann::json summarize(const Reproduction& r);

}  // namespace staygo::experiments
