#include "executor/calibrate.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <functional>
#include <ostream>

#include "executor/mission_transfer.hpp"
#include "mission/plan.hpp"

namespace staygo::executor {

namespace {

// GUIDED: hover-to-hover legs and aborts by position targets, from `start`.
Status guided_manoeuvres(VehicleLink& link, const ExecutorOptions& options,
                         const CalibrationPlan& plan, const Eigen::Vector3d& start,
                         std::vector<CalibrationRow>& rows) {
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
  return Ok{};
}

// The AUTO calibration mission (calibrate.hpp): home, A, a B per leg, the penalty's B; a plan
// around A whose POIs are those points, so mission_items() places them as `fly` does.
mission::Plan auto_calibration_plan(const CalibrationPlan& plan) {
  mission::Plan p;
  p.name = "AUTO calibration";
  p.home = {0, 0};
  p.pois.push_back({0, 0});                                       // A, item 1
  for (double leg_m : plan.legs_m) p.pois.push_back({0, leg_m});  // x east, y north
  p.pois.push_back({0, plan.penalty_leg_m});
  return p;
}

// AUTO: each leg and abort flown as config/calibration/README.md's AUTO rows were (calibrate.hpp).
Status auto_manoeuvres(VehicleLink& link, const ExecutorOptions& options,
                       const CalibrationPlan& plan, const Eigen::Vector3d& start,
                       std::vector<CalibrationRow>& rows) {
  constexpr uint16_t kItemA = 1;
  const auto penalty_item = static_cast<uint16_t>(plan.legs_m.size() + 2);
  // From a GUIDED hover: `seq` current, then AUTO; the vehicle time of the AUTO command.
  const auto start_auto = [&](uint16_t seq) -> Expected<double> {
    if (auto set = set_mission_current(link, seq); !set) return set.error();
    return link.set_mode(mavlink::copter_mode::auto_mission);
  };
  // Back to a GUIDED hover wherever the vehicle stopped (it holds its waypoint in AUTO).
  const auto hover_in_guided = [&]() -> Status {
    auto sent = link.set_mode(mavlink::copter_mode::guided);
    if (!sent) return sent.error();
    return link.wait_until(*sent + 1.0);
  };
  const auto leg = [&](uint16_t seq, const Eigen::Vector3d& target,
                       const std::string& what) -> Expected<double> {
    auto sent = start_auto(seq);
    if (!sent) return sent.error();
    auto at = wait_arrival(link, target, options, *sent, *sent + plan.timeout_s, what);
    if (!at) return at.error();
    if (auto s = hover_in_guided(); !s) return s.error();
    return *at - *sent;
  };
  for (std::size_t i = 0; i < plan.legs_m.size(); ++i) {
    const double leg_m = plan.legs_m[i];
    const auto item_b = static_cast<uint16_t>(i + 2);
    auto out = leg(item_b, start + Eigen::Vector3d(leg_m, 0, 0),
                   fmt::format("the {:g} m AUTO leg out", leg_m));
    if (!out) return out.error();
    auto back = leg(kItemA, start, fmt::format("the {:g} m AUTO leg back", leg_m));
    if (!back) return back.error();
    rows.push_back({"leg", leg_m, std::nullopt, (*out + *back) / 2});
  }
  for (double proc_s : plan.procs_s) {
    auto go = start_auto(penalty_item);
    if (!go) return go.error();
    if (auto s = link.wait_until(*go + proc_s); !s) return s;
    auto ret = set_mission_current(link, kItemA);
    if (!ret) return ret.error();
    auto at = wait_arrival(link, start, options, *ret, *ret + plan.timeout_s,
                           fmt::format("the AUTO return after procT {:g} s", proc_s));
    if (!at) return at.error();
    rows.push_back({"penalty", plan.penalty_leg_m, proc_s, *at - *ret});
    if (auto s = hover_in_guided(); !s) return s;
  }
  return Ok{};
}

}  // namespace

Expected<std::vector<CalibrationRow>> calibrate(VehicleLink& link, const ExecutorOptions& options,
                                                const CalibrationPlan& plan, const Logger& log) {
  std::vector<CalibrationRow> rows;
  bool airborne = false;
  const bool auto_mode = plan.mode == FlightMode::auto_mission;
  auto run = [&]() -> Status {
    std::function<Status(const TakeoffTimes&)> upload;
    if (auto_mode) {
      // On the ground before arming, as `fly --mode auto`: a refused upload flies nothing.
      upload = [&](const TakeoffTimes&) -> Status {
        auto ground = wait_global_position(link);
        if (!ground) return ground.error();
        ExecutorOptions held = options;
        held.mode = FlightMode::auto_mission;
        const auto items = mission_items(auto_calibration_plan(plan), *ground, held);
        log(
            fmt::format("uploading the AUTO calibration mission: {} items (home, A, {} legs, the "
                        "penalty's point, home; held {:g} s each)",
                        items.size(), plan.legs_m.size(), held.auto_hold_s));
        return upload_mission(link, items, options.transfer);
      };
    }
    auto takeoff = prepare_and_take_off(link, options, plan.timeout_s, log, upload);
    if (!takeoff) return takeoff.error();
    airborne = true;
    rows.push_back({"takeoff", options.mission_alt_m, std::nullopt,
                    takeoff->at_altitude_s - takeoff->command_s});
    Eigen::Vector3d start = takeoff->ground_ned_m;
    start.z() -= options.mission_alt_m;
    // Let the climb settle into a hover before the first leg: legs are hover to hover.
    if (auto s = link.wait_until(link.now_s() + 2.0); !s) return s;
    if (auto s = auto_mode ? auto_manoeuvres(link, options, plan, start, rows)
                           : guided_manoeuvres(link, options, plan, start, rows);
        !s)
      return s;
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
