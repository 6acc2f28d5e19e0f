// A mission setup asks its flight model only what the model answers: a calibration table that
// does not cover the plan's legs is an error value naming the table and its range.
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

#include "flight/flight_model.hpp"
#include "mission/plan.hpp"
#include "sim/mission_setup.hpp"

namespace staygo::sim {
namespace {

std::unique_ptr<flight::FlightModel> table(const std::string& text) {
  std::istringstream in(text);
  auto r = flight::parse_calibration_table(in, "t.csv");
  if (!r) throw std::runtime_error(r.error().message);
  return std::move(*r);
}

TEST(MissionSetup, IsCheckedAgainstACalibrationTableFirst) {
  // Legs measured from 40 m to 80 m; the plan's legs are 50 m, 50 m and 70.7 m home.
  const auto t = table(
      "kind,leg_m,proc_s,time_s\n"
      "takeoff,10,,10\nland,10,,20\n"
      "leg,40,,14\nleg,80,,22\n"
      "penalty,40,0,1\npenalty,40,20,30\npenalty,80,0,1\npenalty,80,20,30\n");
  mission::Plan plan{"two", {0, 0}, {{50, 0}, {50, 50}}};
  auto fine = MissionSetup::make(plan, *t, {1, 10, 5});
  ASSERT_TRUE(fine) << fine.error().message;
  EXPECT_DOUBLE_EQ((*fine)->first_leg_s(), 16);  // a quarter of the way from 14 to 22
  plan.pois.push_back({50, 250});                // a 200 m leg, then 255 m home

  const auto far = MissionSetup::make(plan, *t, {1, 10, 5});
  ASSERT_FALSE(far);
  EXPECT_EQ(far.error().message,
            "calibration table t.csv: leg_m = 200 is outside the table's range [40, 80]");
  const auto no_land = table("kind,leg_m,proc_s,time_s\ntakeoff,10,,10\nleg,40,,14\n");
  const auto refused = MissionSetup::make(plan, *no_land, {1, 10, 5});
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, "calibration table t.csv: no land row");
}

}  // namespace
}  // namespace staygo::sim
