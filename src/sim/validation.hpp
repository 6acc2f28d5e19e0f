#pragma once
// The paper's validation scenarios (§V, paper-setup §6), flown by the simulator:
//  V1: back and forth between two waypoints 50 m apart, 10 times: go-then-return at WP1
//      (processing always raises an event there), wait at WP2; for several procT.
//  V2: 8 POIs, wait at half and go at half, half of the decisions wrong (2 wrong goes,
//      2 wrong waits), procT 10 s: the full event timeline.
#include <string>
#include <vector>
#include "core/expected.hpp"

#include "sim/simulator.hpp"

namespace staygo::flight {
class FlightModel;
}

namespace staygo::sim {

struct ValidationRun {
  std::string name;
  mission::Plan plan;
  mission::TaskTimes tasks;
  std::vector<policies::Decision> decisions;
  std::vector<bool> events;
  MissionResult result;
  double penalty_s = 0;  // penaltyT of one wrong go (V1)
};

struct V1Settings {
  double spacing_m = 50;
  int repeats = 10;
  double sense_s = 1;
  double action_s = 0;  // the field test only flew back
};

// A calibration table that does not cover a run's legs: the error names the table and range.
Expected<std::vector<ValidationRun>> run_v1(const flight::FlightModel& model,
                                            const std::vector<double>& proc_s,
                                            const V1Settings& settings = {});
Expected<ValidationRun> run_v2(const flight::FlightModel& model,
                               const mission::TaskTimes& tasks = {});

}  // namespace staygo::sim
