#include "benchmark/speed_choice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <map>

#include "flight/flight_model.hpp"
#include "flight/timings.hpp"
#include "mission/plan_io.hpp"
#include "policies/static_policies.hpp"
#include "sim/mission_setup.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace staygo::benchmark {

namespace {

// What a way of going saves when no event follows (A) and costs when one does (P), against
// waiting, at one leg: go at WPNAV_SPEED first, then the slower speeds.
struct Option {
  double speed_mps = 0;
  double save_s = 0;
  double back_s = 0;
};

struct LegOptions {
  std::vector<Option> options;  // [0]: go at WPNAV_SPEED
  // max(0, S(go)) and max(0, S(go), S(slower v)) at p: the binary and the speed oracle.
  double gain_at(double p, double* speed_mps = nullptr) const {
    const auto saved = [p](const Option& o) { return (1 - p) * o.save_s - p * o.back_s; };
    const double binary = std::max(0.0, saved(options[0]));
    double best = binary;
    double at = 0;
    for (std::size_t k = 1; k < options.size(); ++k) {
      if (const double s = saved(options[k]); s > best + 1e-9) {
        best = s;
        at = options[k].speed_mps;
      }
    }
    if (speed_mps) *speed_mps = at;
    return best - binary;
  }
};

flight::SlowGoTimes slow_go(flight::Profile profile, const flight::FlightParams& p, double leg_m,
                            double proc_s, double speed_mps) {
  return profile == flight::Profile::guided
             ? flight::guided_slow_go_times(p, leg_m, proc_s, speed_mps)
             : flight::auto_slow_go_times(p, leg_m, proc_s, speed_mps);
}

}  // namespace

Expected<std::vector<SpeedChoiceRow>> speed_choice(const SpeedChoiceRequest& request) {
  if (request.traces < 1) return Error{ErrorCode::invalid_input, "--traces: at least 1 trace"};
  if (request.days < 2)
    return Error{ErrorCode::invalid_input, "--days: at least 2 days (day 0 is not scored)"};
  if (!(request.speed_step_mps > 0))
    return Error{ErrorCode::invalid_input, "speed step must be > 0"};
  auto plan = mission::load_plan(request.setup.plan);
  if (!plan) return app::at_setting(request.setup, "mission.plan", plan.error());
  std::vector<std::string> names = request.worlds;
  if (names.empty()) names = world::builtin_world_names();
  std::vector<world::World> worlds;
  std::vector<std::vector<world::Trace>> traces;
  for (const auto& name : names) {
    auto w = world::load_world(name, *plan);
    if (!w) return w.error();
    worlds.push_back(w->extended(request.days));
    traces.emplace_back();
    for (int k = 0; k < request.traces; ++k)
      traces.back().push_back(world::generate_trace(worlds.back(), static_cast<std::uint64_t>(k)));
  }

  std::vector<SpeedChoiceRow> rows;
  for (const auto profile : {flight::Profile::guided, flight::Profile::auto_mission}) {
    app::SetupConfig setup = request.setup;
    setup.profile = profile;
    setup.calibration_file.clear();  // the kinematic model: it answers the slower legs too
    const flight::FlightParams& params = setup.params;
    auto model = app::make_flight_model(setup, "", "");
    if (!model) return model.error();
    for (const double proc_s : request.proc_times_s) {
      mission::TaskTimes tasks = setup.tasks;
      tasks.proc_s = proc_s;
      auto made = sim::MissionSetup::make(*plan, **model, tasks);
      if (!made) return made.error();
      const sim::MissionSetup& mission = **made;
      // Each distinct leg's options, timed once.
      std::map<double, LegOptions> by_leg;
      std::map<double, int> leg_count;
      for (const auto& leg : mission.legs()) {
        ++leg_count[leg.leg_m];
        if (by_leg.count(leg.leg_m)) continue;
        LegOptions o;
        o.options.push_back({params.wpnav_speed_mps, leg.gain_s, leg.penalty_s});
        for (double v = request.speed_step_mps; v < params.wpnav_speed_mps - 1e-9;
             v += request.speed_step_mps) {
          const auto t = slow_go(profile, params, leg.leg_m, proc_s, v);
          o.options.push_back(
              {v, proc_s + leg.flight_s - std::max(t.arrival_s, proc_s), t.return_s});
        }
        by_leg.emplace(leg.leg_m, std::move(o));
      }
      // Any world: each leg's largest gain over p (piecewise linear in p: a fine grid).
      constexpr int kGrid = 1000;
      std::map<double, double> bound_by_leg;
      double common_leg = mission.legs().front().leg_m;
      for (const auto& [leg_m, count] : leg_count)
        if (count > leg_count[common_leg]) common_leg = leg_m;
      SpeedChoiceRow bound_row;
      for (const auto& [leg_m, o] : by_leg) {
        double best = 0;
        for (int i = 0; i <= kGrid; ++i) {
          const double p = static_cast<double>(i) / kGrid;
          double v = 0;
          const double g = o.gain_at(p, &v);
          if (g > best) {
            best = g;
            if (leg_m == common_leg) {
              bound_row.bound_speed_mps = v;
              bound_row.bound_p = p;
            }
          }
        }
        bound_by_leg[leg_m] = best;
      }
      double bound_s = 0;
      for (const auto& leg : mission.legs()) bound_s += bound_by_leg[leg.leg_m];

      for (const auto& scenario : setup.scenarios) {
        SpeedChoiceRow row = bound_row;
        row.profile = std::string(flight::to_string(profile));
        row.scenario = scenario.name;
        row.proc_s = proc_s;
        double sum = 0;
        double shortest_s = std::numeric_limits<double>::infinity();
        long long missions = 0, visits = 0, choosing = 0;
        sim::MissionResult result;
        for (std::size_t w = 0; w < worlds.size(); ++w) {
          auto start = sim::scenario_start_clock_s(scenario, mission, worlds[w]);
          if (!start) return start.error();
          policies::OraclePolicy oracle(worlds[w]);
          for (int k = 0; k < request.traces; ++k) {
            for (int day = 1; day < request.days; ++day) {
              const sim::TraceDay events(traces[w][static_cast<std::size_t>(k)], day);
              sim::fly_mission(mission, oracle, events,
                               {*start, day, static_cast<std::uint64_t>(k), false}, result);
              double gain_s = 0;
              for (const auto& v : result.visits) {
                const auto& leg = mission.leg_after(v.poi);
                const double g = by_leg.at(leg.leg_m).gain_at(worlds[w].p(day, v.poi, v.hour));
                gain_s += g;
                ++visits;
                if (g > 1e-9) ++choosing;
              }
              const double percent = 100 * gain_s / result.mission_time_s;
              sum += percent;
              ++missions;
              if (percent > row.max_gain_percent || missions == 1) {
                row.max_gain_percent = percent;
                row.max_world = worlds[w].name();
              }
              shortest_s = std::min(shortest_s, result.mission_time_s);
            }
          }
        }
        row.mean_gain_percent = sum / static_cast<double>(missions);
        row.visits_choosing_speed_percent =
            100 * static_cast<double>(choosing) / static_cast<double>(visits);
        row.bound_percent = 100 * bound_s / shortest_s;
        rows.push_back(row);
      }
    }
  }
  return rows;
}

std::string speed_choice_markdown(const std::vector<SpeedChoiceRow>& rows) {
  std::string out =
      "| profile | scenario | procT (s) | mean gain (% of mission) | max gain (%) | world of the "
      "max | visits where a slower v pays (%) | any world: bound (%) | its v (m/s), p |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    out += fmt::format(
        "| {} | {} | {:g} | {:.4f} | {:.4f} | {} | {:.2f} | {:.3f} | {:g}, {:.3f} |\n", r.profile,
        r.scenario, r.proc_s, r.mean_gain_percent, r.max_gain_percent, r.max_world,
        r.visits_choosing_speed_percent, r.bound_percent, r.bound_speed_mps, r.bound_p);
  return out;
}

std::string speed_choice_csv(const std::vector<SpeedChoiceRow>& rows) {
  std::string out =
      "profile,scenario,proc_s,mean_gain_percent,max_gain_percent,max_world,"
      "visits_choosing_speed_percent,bound_percent,bound_speed_mps,bound_p\n";
  for (const auto& r : rows)
    out +=
        fmt::format("{},{},{:g},{:.6f},{:.6f},{},{:.6f},{:.6f},{:g},{:.3f}\n", r.profile,
                    r.scenario, r.proc_s, r.mean_gain_percent, r.max_gain_percent, r.max_world,
                    r.visits_choosing_speed_percent, r.bound_percent, r.bound_speed_mps, r.bound_p);
  return out;
}

}  // namespace staygo::benchmark
