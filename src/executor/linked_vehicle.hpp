#pragma once
// The executor's vehicle for sim::MissionFlow (internal to the executor: mission_executor.cpp
// drives it, nothing else includes it).
#include <Eigen/Core>

#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "core/expected.hpp"
#include "executor/executor_options.hpp"
#include "executor/flight_phases.hpp"
#include "executor/operator_mission.hpp"
#include "executor/operator_report.hpp"
#include "executor/processing.hpp"
#include "executor/vehicle_link.hpp"
#include "sim/mission_flow.hpp"
#include "sim/mission_setup.hpp"

namespace staygo::executor {

// The vehicle of sim::MissionFlow (mission_flow.hpp says what each step is): every step flown
// over the link and timed on the vehicle clock. The flow's times are mission clock seconds:
// the clock at takeoff plus vehicle time since the accepted NAV_TAKEOFF. The first failure is
// kept (status()); every later step then does nothing and the flow stops.
class LinkedVehicle {
 public:
  LinkedVehicle(VehicleLink& link, const sim::MissionSetup& setup, const ExecutorOptions& options,
                const Logger& log, Processing& processing, OperatorReport& report,
                double start_clock_s, const OperatorMission* vehicle_mission = nullptr)
      : link_(link),
        setup_(setup),
        options_(options),
        log_(log),
        processing_(processing),
        report_(report),
        start_clock_s_(start_clock_s),
        vehicle_mission_(vehicle_mission) {}

  bool ok() const { return status_.has_value(); }
  // The mission clock now (the start clock before the takeoff command was accepted).
  double clock_now() const { return took_off_ ? clock_of(link_.now_s()) : start_clock_s_; }
  const Status& status() const { return status_; }
  bool airborne() const { return airborne_; }

  double take_off(double command_clock_s);
  double fly_to(int to, double depart_s, double model_s);
  double fly_back(int poi, double depart_s, double model_s);
  double arrival();
  void hold_until(double t_s);
  void start_processing(int poi, int hour, double clock_s, double start_s) {
    if (ok()) keep(processing_.start(poi, hour, clock_s, vehicle_of(start_s)));
  }
  sim::ResultSeen await_result(const sim::LegCost* flying);
  std::pair<double, double> land(double not_before_s);

 private:
  // The leg being flown: its target, when it was commanded, and (once seen) its arrival.
  struct Leg {
    std::string what;  // "the arrival at POI 2", for a timeout
    int to = 0;        // its waypoint (0 home)
    Eigen::Vector3d target;
    std::optional<ThresholdDetector> detector;
    double deadline_s = 0;
    std::optional<double> arrived_s;
  };

  double clock_of(double vehicle_s) const { return start_clock_s_ + (vehicle_s - v0_); }
  double vehicle_of(double clock_s) const { return v0_ + (clock_s - start_clock_s_); }
  void keep(const Status& s) {
    if (!s && ok()) status_ = s;
  }
  Eigen::Vector3d ned_of(int poi) const;
  bool auto_mode() const { return options_.mode == FlightMode::auto_mission; }
  Status in_flight_check();
  Status mission_check();
  Expected<double> send_leg(int to, bool back);
  void renew_hold();
  double renewal_bound(double vehicle_s) const;
  Status watched_wait(double vehicle_s, const std::function<bool()>& stop = {});
  double command_leg(int to, bool back, double model_s, std::string what);
  void feed_leg();

  VehicleLink& link_;
  const sim::MissionSetup& setup_;
  const ExecutorOptions& options_;
  const Logger& log_;
  Processing& processing_;
  OperatorReport& report_;
  double start_clock_s_;
  Status status_ = Ok{};
  bool airborne_ = false;
  bool took_off_ = false;
  double v0_ = 0;  // vehicle time of the takeoff command
  Eigen::Vector3d ground_ = Eigen::Vector3d::Zero();
  Leg leg_;
  // AUTO: the vehicle is in AUTO (from the first leg on); the item staygo made current, since.
  bool in_auto_ = false;
  std::optional<uint16_t> expected_seq_;
  double expected_since_s_ = 0;
  // The operator's mission (null: staygo's own upload): the POI item the vehicle holds at, and
  // when staygo makes it current again so that its hold does not run out.
  const OperatorMission* vehicle_mission_;
  std::optional<uint16_t> hold_seq_;
  double renew_at_s_ = 0;
};

}  // namespace staygo::executor
