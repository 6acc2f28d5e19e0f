#pragma once
// Is the speed of going worth choosing? (src/benchmark/README.md, "The speed of going")
//
// Besides wait and go (at WPNAV_SPEED), a third decision: go at a slower speed v until the
// result is in, then on at WPNAV_SPEED (no event) or back at WPNAV_SPEED (an event), timed by
// the flight model's own kinematics (flight::guided_slow_go_times / auto_slow_go_times, the
// speed changes' ramps included). With the true p (the oracle), each visit's expected time
// saved against waiting is S(v, p) = (1 - p) A(v) - p P(v): A(v) what going at v saves when
// no event follows (procT + flightT - max(the slow leg, procT)), P(v) the way back. The binary
// oracle takes max(0, S(WPNAV_SPEED, p)); the speed oracle max over v of S(v, p); the gain is
// the difference, summed over a mission's visits, as a share of the binary oracle's mission.
#include <string>
#include <vector>

#include "app/setup.hpp"
#include "core/expected.hpp"

namespace staygo::benchmark {

struct SpeedChoiceRequest {
  app::SetupConfig setup;
  std::vector<std::string> worlds;  // names or TOML files; empty: every built-in world
  std::vector<double> proc_times_s = {2, 4, 6, 8, 10, 12, 14};
  double speed_step_mps = 0.25;  // the speeds tried: step, 2 step, ... below WPNAV_SPEED
  int traces = 5;
  int days = 61;
};

struct SpeedChoiceRow {
  std::string profile;  // guided | auto
  std::string scenario;
  double proc_s = 0;
  // Over every world, trace and day >= 1: the expected time the speed oracle saves against
  // the binary oracle on the binary oracle's missions, in % of the mission time.
  double mean_gain_percent = 0;
  double max_gain_percent = 0;
  // Where that maximum is: world and, at its largest single visit, the speed chosen.
  std::string max_world;
  double visits_choosing_speed_percent = 0;  // visits where some slower v beats both
  // Any world: every visit at the p that makes the speed choice worth most (its largest gain
  // over p, at each leg), as a share of the shortest binary-oracle mission flown.
  double bound_percent = 0;
  double bound_speed_mps = 0;  // the speed chosen there (at the plan's most common leg)
  double bound_p = 0;
};

Expected<std::vector<SpeedChoiceRow>> speed_choice(const SpeedChoiceRequest& request);

// The table as markdown (a header, one row per profile, scenario and procT) and as CSV.
std::string speed_choice_markdown(const std::vector<SpeedChoiceRow>& rows);
std::string speed_choice_csv(const std::vector<SpeedChoiceRow>& rows);

}  // namespace staygo::benchmark
