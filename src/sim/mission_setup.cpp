#include "sim/mission_setup.hpp"

#include <algorithm>
#include <map>

#include "flight/flight_model.hpp"

namespace staygo::sim {

Expected<std::unique_ptr<MissionSetup>> MissionSetup::make(mission::Plan plan,
                                                           const flight::FlightModel& model,
                                                           mission::TaskTimes tasks) {
  if (auto ok = model.check_takeoff(); !ok) return ok.error();
  if (auto ok = model.check_land(); !ok) return ok.error();
  // The legs the constructor asks for: the first, and each POI's to the next waypoint (with
  // its penalty); a zero-length leg is not asked.
  for (std::size_t i = 0; i <= plan.poi_count(); ++i) {
    const double leg_m = plan.leg_m(i);
    if (leg_m > 0)
      if (auto ok = model.check_leg(leg_m); !ok) return ok.error();
    if (i > 0)
      if (auto ok = model.check_penalty(leg_m, tasks.proc_s); !ok) return ok.error();
  }
  return std::make_unique<MissionSetup>(std::move(plan), model, tasks);
}

MissionSetup::MissionSetup(mission::Plan plan, const flight::FlightModel& model,
                           mission::TaskTimes tasks)
    : plan_(std::move(plan)), tasks_(tasks) {
  // Grid plans repeat the same few distances: ask the model once per distance.
  std::map<double, double> leg_time_cache;
  auto leg_time = [&](double leg_m) {
    auto [it, fresh] = leg_time_cache.try_emplace(leg_m, 0.0);
    // A zero-length leg (a POI at home, V1's first) has no flight at all.
    if (fresh) it->second = leg_m > 0 ? model.leg_time_s(leg_m) : 0.0;
    return it->second;
  };
  takeoff_s_ = model.takeoff_time_s();
  land_s_ = model.land_time_s();
  first_leg_s_ = leg_time(plan_.leg_m(0));
  legs_.reserve(plan_.poi_count());
  for (std::size_t i = 1; i <= plan_.poi_count(); ++i) {
    LegCost cost;
    cost.leg_m = plan_.leg_m(i);
    cost.flight_s = leg_time(cost.leg_m);
    legs_.push_back(cost);
  }
  price_legs(model);
}

void MissionSetup::price_legs(const flight::FlightModel& model) {
  std::map<double, double> penalty_cache;
  for (LegCost& cost : legs_) {
    cost.result_after_arrival = tasks_.proc_s >= cost.flight_s;
    cost.gain_s = std::min(tasks_.proc_s, cost.flight_s);
    auto [it, fresh] = penalty_cache.try_emplace(cost.leg_m, 0.0);
    if (fresh) it->second = model.penalty_time_s(cost.leg_m, tasks_.proc_s);
    cost.penalty_s = it->second;
  }
}

Expected<std::unique_ptr<MissionSetup>> MissionSetup::make_with_proc_time(
    const MissionSetup& other, const flight::FlightModel& model, double proc_s) {
  for (const LegCost& leg : other.legs_)
    if (auto ok = model.check_penalty(leg.leg_m, proc_s); !ok) return ok.error();
  auto setup = std::make_unique<MissionSetup>(other);
  setup->tasks_.proc_s = proc_s;
  setup->price_legs(model);
  return setup;
}

}  // namespace staygo::sim
