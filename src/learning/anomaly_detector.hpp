#pragma once
// The memory-reset detectors of paper §V-B (paper-setup §5). The window holds the daily penalties
// since the start or the last reset, the first of them included. Each day:
//  1. if the window holds at least H days, check today's penalty:
//     reset1: anomaly iff today > max of the window's first H days;
//     reset2: fit an Isolation Forest (100 trees, contamination 0.01) on the window's last H
//             days; anomaly iff it labels today an outlier;
//  2. on an anomaly the window restarts as [today]; otherwise today joins the window.
// With H = infinite (nullopt) the window never holds H days, so no detector ever fires.
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/expected.hpp"
#include "learning/isolation_forest.hpp"

namespace staygo::learning {

enum class ResetMethod { none, reset1, reset2 };
std::string_view to_string(ResetMethod method);
Expected<ResetMethod> parse_reset_method(std::string_view text);  // none | reset1 | reset2

class AnomalyDetector {
 public:
  AnomalyDetector(ResetMethod method, std::optional<int> history_days);

  ResetMethod method() const { return method_; }
  // Today's check (step 1) and window update (step 2). seed: the Isolation Forest's stream.
  bool observe(double daily_penalty_s, std::uint64_t seed);
  // The current window, oldest first (for storing the detector's state).
  std::span<const double> window() const { return window_; }
  // Makes this the detector it would be had it been created with (method, history_days) and
  // observed the same days: refused, unchanged, unless that is certain (this one never fired,
  // and the other would not have checked a day yet: it holds at most H days). For runs that
  // share their first days (reproduce flies them once).
  Status change_method(ResetMethod method, std::optional<int> history_days);

 private:
  ResetMethod method_;
  std::optional<int> history_days_;
  std::vector<double> window_;
  std::size_t observed_days_ = 0;  // the window never restarted iff it holds them all
  IsolationForest forest_;         // refitted each reset2 check; kept to reuse its buffers
  Matrix last_;                    // the window's last H days, the forest's samples
};

}  // namespace staygo::learning
