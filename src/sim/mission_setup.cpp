#include "sim/mission_setup.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>

#include "flight/flight_model.hpp"

namespace staygo::sim {

namespace {

// The model of leg i (0 the first leg, i the leg after POI i).
const flight::FlightModel& leg_model(const flight::FlightModel& model,
                                     const std::vector<const flight::FlightModel*>& leg_models,
                                     std::size_t i) {
  return i < leg_models.size() && leg_models[i] ? *leg_models[i] : model;
}

}  // namespace

Expected<std::unique_ptr<MissionSetup>> MissionSetup::make(mission::Plan plan,
                                                           const flight::FlightModel& model,
                                                           mission::TaskTimes tasks) {
  return make(std::move(plan), model, tasks, {});
}

Expected<std::unique_ptr<MissionSetup>> MissionSetup::make(
    mission::Plan plan, const flight::FlightModel& model, mission::TaskTimes tasks,
    const std::vector<const flight::FlightModel*>& leg_models) {
  if (auto ok = model.check_takeoff(); !ok) return ok.error();
  if (auto ok = model.check_land(); !ok) return ok.error();
  // The legs the constructor asks for: the first, and each POI's to the next waypoint (with
  // its penalty); a zero-length leg is not asked.
  for (std::size_t i = 0; i <= plan.poi_count(); ++i) {
    const flight::FlightModel& m = leg_model(model, leg_models, i);
    const double leg_m = plan.leg_m(i);
    if (leg_m > 0)
      if (auto ok = m.check_leg(leg_m); !ok) return ok.error();
    if (i > 0)
      if (auto ok = m.check_penalty(leg_m, tasks.proc_s); !ok) return ok.error();
  }
  return std::make_unique<MissionSetup>(std::move(plan), model, tasks, leg_models);
}

MissionSetup::MissionSetup(mission::Plan plan, const flight::FlightModel& model,
                           mission::TaskTimes tasks)
    : MissionSetup(std::move(plan), model, tasks, {}) {}

MissionSetup::MissionSetup(mission::Plan plan, const flight::FlightModel& model,
                           mission::TaskTimes tasks,
                           const std::vector<const flight::FlightModel*>& leg_models)
    : plan_(std::move(plan)), tasks_(tasks) {
  for (const auto* m : leg_models) own_leg_models_ = own_leg_models_ || m != nullptr;
  // Grid plans repeat the same few distances: ask each model once per distance.
  std::map<std::pair<const flight::FlightModel*, double>, double> leg_time_cache;
  auto leg_time = [&](std::size_t i, double leg_m) {
    const flight::FlightModel& m = leg_model(model, leg_models, i);
    auto [it, fresh] = leg_time_cache.try_emplace({&m, leg_m}, 0.0);
    // A zero-length leg (a POI at home, V1's first) has no flight at all.
    if (fresh) it->second = leg_m > 0 ? m.leg_time_s(leg_m) : 0.0;
    return it->second;
  };
  takeoff_s_ = model.takeoff_time_s();
  land_s_ = model.land_time_s();
  first_leg_s_ = leg_time(0, plan_.leg_m(0));
  legs_.reserve(plan_.poi_count());
  for (std::size_t i = 1; i <= plan_.poi_count(); ++i) {
    LegCost cost;
    cost.leg_m = plan_.leg_m(i);
    cost.flight_s = leg_time(i, cost.leg_m);
    legs_.push_back(cost);
  }
  price_legs(model, leg_models);
}

void MissionSetup::price_legs(const flight::FlightModel& model,
                              const std::vector<const flight::FlightModel*>& leg_models) {
  std::map<std::pair<const flight::FlightModel*, double>, double> penalty_cache;
  for (std::size_t i = 1; i <= legs_.size(); ++i) {
    LegCost& cost = legs_[i - 1];
    const flight::FlightModel& m = leg_model(model, leg_models, i);
    cost.result_after_arrival = tasks_.proc_s >= cost.flight_s;
    cost.gain_s = std::min(tasks_.proc_s, cost.flight_s);
    auto [it, fresh] = penalty_cache.try_emplace({&m, cost.leg_m}, 0.0);
    if (fresh) it->second = m.penalty_time_s(cost.leg_m, tasks_.proc_s);
    cost.penalty_s = it->second;
  }
}

Expected<std::unique_ptr<MissionSetup>> MissionSetup::make_with_proc_time(
    const MissionSetup& other, const flight::FlightModel& model, double proc_s) {
  if (other.own_leg_models_)
    throw std::logic_error("MissionSetup::make_with_proc_time: the setup has leg models");
  for (const LegCost& leg : other.legs_)
    if (auto ok = model.check_penalty(leg.leg_m, proc_s); !ok) return ok.error();
  auto setup = std::make_unique<MissionSetup>(other);
  setup->tasks_.proc_s = proc_s;
  setup->price_legs(model);
  return setup;
}

}  // namespace staygo::sim
