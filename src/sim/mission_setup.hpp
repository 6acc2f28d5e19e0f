#pragma once
// A plan flown with one flight model and one set of task times, with every flight timing the
// simulator needs computed once: the flight model may integrate trajectories, the simulator
// must not, since a sweep flies millions of visits.
#include <memory>
#include <vector>

#include "core/expected.hpp"
#include "mission/plan.hpp"

namespace staygo::flight {
class FlightModel;
}

namespace staygo::sim {

// What going costs and saves at one POI, for the leg from it to the next waypoint.
struct LegCost {
  double leg_m = 0;
  double flight_s = 0;   // flightT(wp_i, wp_i+1)
  double gain_s = 0;     // saved by going when no event: procT, or flightT when procT >= flightT
  double penalty_s = 0;  // penaltyT(wp_i, wp_i+1, procT)
  // procT >= flightT: the result arrives after the drone reached wp_i+1 (paper-setup §8).
  bool result_after_arrival = false;
};

class MissionSetup {
 public:
  // Checks first that the model answers every timing the plan needs (a calibration table only
  // inside its measured range): the error names the table and the range, no exception.
  static Expected<std::unique_ptr<MissionSetup>> make(mission::Plan plan,
                                                      const flight::FlightModel& model,
                                                      mission::TaskTimes tasks);
  // For a model that answers everything (the kinematic model) or was checked: asking a
  // calibration table outside its range here is a broken invariant (std::logic_error).
  MissionSetup(mission::Plan plan, const flight::FlightModel& model, mission::TaskTimes tasks);
  // Each leg flown by a model of its own where `leg_models` names one (index 0 the first leg,
  // i the leg after POI i; a null or missing entry: `model`, which also flies the takeoff and
  // the landing): an AUTO mission whose DO_CHANGE_SPEED items fly some legs at another speed
  // (executor/operator_mission.hpp). Checked as make() checks; the models are only read here.
  static Expected<std::unique_ptr<MissionSetup>> make(
      mission::Plan plan, const flight::FlightModel& model, mission::TaskTimes tasks,
      const std::vector<const flight::FlightModel*>& leg_models);
  MissionSetup(mission::Plan plan, const flight::FlightModel& model, mission::TaskTimes tasks,
               const std::vector<const flight::FlightModel*>& leg_models);
  // As make(plan, model, tasks with proc_s) for the plan and model `other` was made with: the
  // flight times do not depend on procT, so only the penalties are asked of the model (the
  // reproduction's six procT values integrate each leg once, not six times). Not for a setup
  // with leg models of its own (a broken invariant: std::logic_error).
  static Expected<std::unique_ptr<MissionSetup>> make_with_proc_time(
      const MissionSetup& other, const flight::FlightModel& model, double proc_s);

  const mission::Plan& plan() const { return plan_; }
  const mission::TaskTimes& tasks() const { return tasks_; }
  double takeoff_s() const { return takeoff_s_; }
  double land_s() const { return land_s_; }
  double first_leg_s() const { return first_leg_s_; }
  // poi is 1-based.
  const LegCost& leg_after(int poi) const { return legs_[static_cast<std::size_t>(poi - 1)]; }
  const std::vector<LegCost>& legs() const { return legs_; }

 private:
  // The legs' procT-dependent costs (gain, penalty, when the result arrives).
  void price_legs(const flight::FlightModel& model,
                  const std::vector<const flight::FlightModel*>& leg_models = {});

  mission::Plan plan_;
  mission::TaskTimes tasks_;
  double takeoff_s_ = 0;
  double land_s_ = 0;
  double first_leg_s_ = 0;
  std::vector<LegCost> legs_;
  bool own_leg_models_ = false;
};

}  // namespace staygo::sim
