#pragma once
// The flight phases the executor and calibration share (calibrate.hpp flies the V1 manoeuvres
// with them): takeoff, the arrival rule, landing, the safe action, and the watched waits they
// are made of. Every time is the vehicle's (VehicleLink::now_s).
#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "core/expected.hpp"
#include "executor/executor_options.hpp"
#include "executor/vehicle_link.hpp"

namespace staygo::executor {

// Detects the first moment a pair of quantities (a distance, a speed) are both below their
// thresholds, from samples; the moment is interpolated linearly between the last sample
// where the rule failed and the first where it held. Samples before `not_before_s` are
// ignored.
class ThresholdDetector {
 public:
  ThresholdDetector(double distance_max, double speed_max, double not_before_s)
      : distance_max_(distance_max), speed_max_(speed_max), not_before_s_(not_before_s) {}
  // Returns the crossing time once the rule holds.
  std::optional<double> feed(double t_s, double distance, double speed);

 private:
  double distance_max_, speed_max_, not_before_s_;
  bool have_prev_ = false;
  double prev_t_ = 0, prev_d_ = 0, prev_v_ = 0;
};

// Shared by the executor and calibration: GUIDED, telemetry rates, arm, takeoff.
struct TakeoffTimes {
  double command_s = 0;      // vehicle time the accepted NAV_TAKEOFF was sent
  double at_altitude_s = 0;  // vehicle time the takeoff rule held
  Eigen::Vector3d ground_ned_m = Eigen::Vector3d::Zero();
};
// `before_arming` (if given) runs once the ground position is known, before arming: the AUTO
// mission's upload, so a refused upload aborts on the ground.
Expected<TakeoffTimes> prepare_and_take_off(
    VehicleLink& link, const ExecutorOptions& options, double timeout_s, const Logger& log,
    const std::function<Status(const TakeoffTimes&)>& before_arming = {});
// Waits until the arrival rule holds at `target_ned_m`, for samples from not_before_s on.
Expected<double> wait_arrival(VehicleLink& link, const Eigen::Vector3d& target_ned_m,
                              const ExecutorOptions& options, double not_before_s,
                              double deadline_s, const std::string& what);
// LAND (mode 9) now; returns (command time, landed time).
Expected<std::pair<double, double>> land(VehicleLink& link, double deadline_after_s);
// The safe action after a failure: BRAKE then RTL in the air, disarm on the ground.
void safe_action(VehicleLink& link, bool airborne, const Logger& log);
// The vehicle must still be in `mode` (the one staygo set) and armed; another mode is the
// pilot's or another GCS's choice (pilot_override), which staygo must not fight.
Status still_in(const VehicleLink& link, uint32_t mode);
// Pumps the link until `done` holds; fails at the vehicle-time deadline or when `check` fails.
Status wait_for(VehicleLink& link, const std::function<Expected<bool>()>& done, double deadline_s,
                const std::string& what, const std::function<Status()>& check = {});

}  // namespace staygo::executor
