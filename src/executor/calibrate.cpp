#include "executor/calibrate.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <ostream>

namespace staygo::executor {

Expected<std::vector<CalibrationRow>> calibrate(VehicleLink& link, const ExecutorOptions& options,
                                                const CalibrationPlan& plan, const Logger& log) {
  std::vector<CalibrationRow> rows;
  bool airborne = false;
  auto run = [&]() -> Status {
    auto takeoff = prepare_and_take_off(link, options, plan.timeout_s, log);
    if (!takeoff) return takeoff.error();
    airborne = true;
    rows.push_back({"takeoff", options.mission_alt_m, std::nullopt,
                    takeoff->at_altitude_s - takeoff->command_s});
    Eigen::Vector3d start = takeoff->ground_ned_m;
    start.z() -= options.mission_alt_m;
    // Let the climb settle into a hover before the first leg: legs are hover to hover.
    if (auto s = link.wait_until(link.now_s() + 2.0); !s) return s;

    // One hover-to-hover leg from wherever the vehicle hovers now.
    const auto fly_to = [&](const Eigen::Vector3d& target,
                            const std::string& what) -> Expected<double> {
      auto sent = link.send_position_target(target);
      if (!sent) return sent.error();
      auto at = wait_arrival(link, target, options, *sent, *sent + plan.timeout_s, what);
      if (!at) return at.error();
      return *at - *sent;
    };
    for (double leg_m : plan.legs_m) {
      const Eigen::Vector3d far = start + Eigen::Vector3d(leg_m, 0, 0);
      auto out = fly_to(far, fmt::format("the {:g} m leg out", leg_m));
      if (!out) return out.error();
      auto back = fly_to(start, fmt::format("the {:g} m leg back", leg_m));
      if (!back) return back.error();
      rows.push_back({"leg", leg_m, std::nullopt, (*out + *back) / 2});
    }
    for (double proc_s : plan.procs_s) {
      const Eigen::Vector3d far = start + Eigen::Vector3d(plan.penalty_leg_m, 0, 0);
      auto go = link.send_position_target(far);
      if (!go) return go.error();
      if (auto s = link.wait_until(*go + proc_s); !s) return s;
      auto ret = link.send_position_target(start);
      if (!ret) return ret.error();
      auto at = wait_arrival(link, start, options, *ret, *ret + plan.timeout_s,
                             fmt::format("the return after procT {:g} s", proc_s));
      if (!at) return at.error();
      rows.push_back({"penalty", plan.penalty_leg_m, proc_s, *at - *ret});
    }
    auto landed = land(link, plan.timeout_s);
    if (!landed) return landed.error();
    airborne = false;
    rows.push_back({"land", options.mission_alt_m, std::nullopt, landed->second - landed->first});
    return Ok{};
  };
  if (auto s = run(); !s) {
    log(fmt::format("calibration aborted: {}", s.error().message));
    safe_action(link, airborne || !link.on_ground(), log);
    return s.error();
  }
  return rows;
}

void write_calibration_csv(std::ostream& out, const std::vector<CalibrationRow>& rows) {
  fmt::print(out, "kind,leg_m,proc_s,time_s\n");
  for (const auto& r : rows) {
    fmt::print(out, "{},{:g},{},{:.3f}\n", r.kind, r.leg_m,
               r.proc_s ? fmt::format("{:g}", *r.proc_s) : std::string(), r.time_s);
  }
}

}  // namespace staygo::executor
