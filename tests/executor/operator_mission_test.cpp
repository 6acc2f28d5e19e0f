// The operator's own AUTO mission (issue 27.2): uploaded as a ground station would, flown by
// `fly` without replacing it, its DO items run as planned, and afterwards the same mission on
// the vehicle. The flight model's prediction for that mission (sim::fly_mission with its leg
// speeds) is the second computation the flown time is checked against.
#include <gtest/gtest.h>

#include <algorithm>

#include "executor/mission_executor.hpp"
#include "executor/mission_transfer.hpp"
#include "executor/operator_mission.hpp"
#include "fake_vehicle.hpp"
#include "flight/flight_model.hpp"
#include "policies/static_policies.hpp"
#include "sim/simulator.hpp"

namespace staygo::executor {
namespace {

namespace ml = staygo::mavlink;
using policies::Decision;
using testing::SimulatedVehicle;

ml::MissionItemInt mission_item(uint16_t command, float p1 = 0, float p2 = 0, float p3 = 0,
                                float p4 = 0, float p5 = 0) {
  ml::MissionItemInt it;
  it.command = command;
  it.frame = ml::frame::mission;
  it.autocontinue = 1;
  it.param1 = p1;
  it.param2 = p2;
  it.param3 = p3;
  it.param4 = p4;
  it.x = static_cast<int32_t>(p5);
  return it;
}

// As QGroundControl plans a survey: takeoff, a speed, POIs held 4 s with camera items between
// them, a slower leg after a CONDITION_DELAY, an ROI, the way home.
std::vector<ml::MissionItemInt> operator_items() {
  mission::Plan plan;
  plan.home = {0, 0};
  plan.pois = {{50, 0}, {100, 0}, {100, 50}, {50, 50}};
  GlobalSample ground;  // the emulator's home: 0, 0
  ExecutorOptions options;
  options.auto_hold_s = 4;
  const auto wps = mission_items(plan, ground, options);  // home, 4 POIs, home
  std::vector<ml::MissionItemInt> items;
  items.push_back(wps[0]);
  auto takeoff = mission_item(ml::cmd::nav_takeoff);
  takeoff.frame = ml::frame::global_relative_alt_int;
  takeoff.z = 10;
  items.push_back(takeoff);                                       // 1
  items.push_back(mission_item(ml::cmd::do_change_speed, 1, 6));  // 2: 6 m/s from the first leg on
  items.push_back(wps[1]);                                        // 3: POI 1
  items.push_back(mission_item(ml::cmd::do_digicam_control, 0, 0, 0, 0, 1));  // 4: a photo
  items.push_back(mission_item(ml::cmd::do_set_cam_trigg_dist, 10));          // 5: every 10 m
  items.push_back(wps[2]);                                                    // 6: POI 2
  items.push_back(mission_item(ml::cmd::do_change_speed, 1, 2.5));            // 7: slower
  items.push_back(mission_item(ml::cmd::condition_delay, 2));                 // 8
  items.push_back(mission_item(ml::cmd::do_set_cam_trigg_dist, 0));           // 9: stop, 2 s later
  items.push_back(wps[3]);                                                    // 10: POI 3
  items.push_back(mission_item(ml::cmd::do_set_roi_none));                    // 11
  items.push_back(wps[4]);                                                    // 12: POI 4
  items.push_back(wps[5]);                                                    // 13: home
  return items;
}

bool same_item(const ml::MissionItemInt& a, const ml::MissionItemInt& b) {
  return a.command == b.command && a.frame == b.frame && a.param1 == b.param1 &&
         a.param2 == b.param2 && a.param3 == b.param3 && a.param4 == b.param4 && a.x == b.x &&
         a.y == b.y && a.z == b.z && a.autocontinue == b.autocontinue;
}

TEST(OperatorMission, ItsPoisSpeedsAndKeptItemsAreRead) {
  auto m = read_operator_mission(operator_items(), {}, 10.0);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  EXPECT_EQ(m->poi_seq, (std::vector<uint16_t>{3, 6, 10, 12}));
  EXPECT_EQ(m->first_seq, 2);
  EXPECT_EQ(m->home_seq, 13);
  EXPECT_EQ(m->leg_start_seq(1), 4);
  EXPECT_EQ(m->nav_at_or_after(4), 6);
  EXPECT_EQ(m->leg_speed_mps, (std::vector<double>{6, 6, 2.5, 2.5, 2.5}));
  EXPECT_NEAR(m->plan.pois[2].x_m, 100, 0.01);
  EXPECT_NEAR(m->plan.pois[2].y_m, 50, 0.01);
  // --pois instead of the holds: items 3 and 12 only; 6 and 10 are then refused.
  auto listed = read_operator_mission(operator_items(), std::vector<int>{3, 6, 10, 12}, 10.0);
  ASSERT_TRUE(listed.has_value()) << listed.error().message;
  auto partial = read_operator_mission(operator_items(), std::vector<int>{3, 12}, 10.0);
  ASSERT_FALSE(partial.has_value());
  EXPECT_NE(partial.error().message.find("item 6 (MAV_CMD_NAV_WAYPOINT)"), std::string::npos)
      << partial.error().message;
}

TEST(OperatorMission, WhatTheFlightModelDoesNotReadIsRefusedNamingTheItem) {
  const auto refused = [](std::vector<ml::MissionItemInt> items, std::string_view what) {
    auto m = read_operator_mission(std::move(items), {}, 10.0);
    ASSERT_FALSE(m.has_value()) << what;
    EXPECT_NE(m.error().message.find(what), std::string::npos) << m.error().message;
    EXPECT_EQ(m.error().code, ErrorCode::invalid_input);
  };
  auto items = operator_items();
  items[4] = mission_item(ml::cmd::nav_delay, 5);
  refused(items, "item 4 (MAV_CMD_NAV_DELAY)");
  items = operator_items();
  items[13] = mission_item(ml::cmd::nav_return_to_launch);
  refused(items, "item 13 (MAV_CMD_NAV_RETURN_TO_LAUNCH)");
  items = operator_items();
  std::swap(items[7], items[8]);  // the speed change held back into the leg
  refused(items, "item 8 (MAV_CMD_DO_CHANGE_SPEED): after a CONDITION_DELAY");
  items = operator_items();
  items[2].param1 = 2;  // a climb speed
  refused(items, "item 2 (MAV_CMD_DO_CHANGE_SPEED): a climb or descent speed");
  items = operator_items();
  items[6].param1 = 1;  // POI 2 held 1 s
  refused(items, "item 6 (MAV_CMD_NAV_WAYPOINT): a POI held 1 s");
  items = operator_items();
  items[10].z = 25;
  refused(items, "item 10 (MAV_CMD_NAV_WAYPOINT): at 25.0 m above home");
  items = operator_items();
  items[5].command = 183;  // DO_SET_SERVO
  refused(items, "item 5 (MAV_CMD 183)");
}

struct FlownCase {
  std::string name;
  std::vector<Decision> decisions;
};

class OperatorMissionFlown : public ::testing::TestWithParam<FlownCase> {};

// Uploaded, flown with its items, downloaded again: the same mission; the flown time is the
// flight model's for that mission (its speeds), not the one at WPNAV_SPEED.
TEST_P(OperatorMissionFlown, AsUploadedWithItsSpeedAndCameraItems) {
  SimulatedVehicle vehicle;
  std::vector<std::string> lines;
  const Logger log = [&](const std::string& line) { lines.push_back(line); };
  VehicleLink vl(vehicle.connection(), {}, log, vehicle.clock());
  ASSERT_TRUE(vl.wait_heartbeat().has_value());
  const auto uploaded = operator_items();
  ASSERT_TRUE(upload_mission(vl, uploaded).has_value());

  auto items = download_mission(vl);
  ASSERT_TRUE(items.has_value()) << items.error().message;
  auto m = read_operator_mission(*items, {}, 10.0);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  const flight::FlightParams params;  // the emulator's
  const auto model = flight::make_kinematic_model(params, flight::Profile::auto_mission);
  auto legs = leg_models(*m, params, true);
  ASSERT_TRUE(legs.has_value()) << legs.error().message;
  const mission::TaskTimes tasks{1.0, 10.0, 5.0};
  auto setup = sim::MissionSetup::make(m->plan, *model, tasks, legs->legs);
  ASSERT_TRUE(setup.has_value()) << setup.error().message;

  // The model's prediction, and the same plan at WPNAV_SPEED.
  const sim::FixedEvents events({true, false, true, false});
  sim::MissionResult expected;
  policies::ScriptedPolicy sim_policy(GetParam().decisions);
  sim::fly_mission(**setup, sim_policy, events, {8 * 3600.0, 0, 0, true}, expected);
  const sim::MissionSetup plain(m->plan, *model, tasks);
  sim::MissionResult at_wpnav_speed;
  policies::ScriptedPolicy plain_policy(GetParam().decisions);
  sim::fly_mission(plain, plain_policy, events, {8 * 3600.0, 0, 0, true}, at_wpnav_speed);
  ASSERT_GT(std::abs(expected.mission_time_s - at_wpnav_speed.mission_time_s), 5.0);

  ExecutorOptions options;
  options.mode = FlightMode::auto_mission;
  MissionExecutor ex(vl, **setup, options, log);
  ex.fly_vehicle_mission(&*m);
  policies::ScriptedPolicy policy(GetParam().decisions);
  ReplayedProcessing processing(events, tasks.proc_s);
  auto flown = ex.fly(policy, processing, {8 * 3600.0, 0, 0});
  ASSERT_TRUE(flown.has_value()) << flown.error().message;
  EXPECT_NEAR(flown->mission_time_s, expected.mission_time_s, 0.001 * expected.mission_time_s);
  ASSERT_EQ(flown->visits.size(), expected.visits.size());
  for (std::size_t i = 0; i < expected.visits.size(); ++i) {
    EXPECT_EQ(flown->visits[i].decision, expected.visits[i].decision);
    EXPECT_EQ(flown->visits[i].event, expected.visits[i].event);
  }
  EXPECT_FALSE(vehicle.armed());

  // Its DO items ran as planned: each speed change and camera item at least once, in order.
  std::vector<uint16_t> done;
  for (const auto& d : vehicle.vehicle().items_done()) done.push_back(d.seq);
  for (const uint16_t seq : {2, 4, 5, 7, 8, 9, 11})
    EXPECT_NE(std::find(done.begin(), done.end(), seq), done.end()) << "item " << seq;
  EXPECT_LT(std::find(done.begin(), done.end(), 2), std::find(done.begin(), done.end(), 4));
  // The CONDITION_DELAY held item 9 back 2 s after item 8.
  const auto& log_done = vehicle.vehicle().items_done();
  for (std::size_t i = 0; i + 1 < log_done.size(); ++i)
    if (log_done[i].seq == 8 && log_done[i + 1].seq == 9) {
      EXPECT_NEAR(log_done[i + 1].at_s - log_done[i].at_s, 2.0, 0.01);
    }

  // The mission on the vehicle afterwards is the uploaded one, read back over the link.
  auto after = download_mission(vl);
  ASSERT_TRUE(after.has_value()) << after.error().message;
  ASSERT_EQ(after->size(), uploaded.size());
  for (std::size_t i = 1; i < uploaded.size(); ++i)
    EXPECT_TRUE(same_item((*after)[i], uploaded[i])) << "item " << i;
}

INSTANTIATE_TEST_SUITE_P(
    Decisions, OperatorMissionFlown,
    ::testing::Values(FlownCase{"WaitEverywhere", {Decision::wait}},
                      FlownCase{"GoEverywhere", {Decision::go}},
                      FlownCase{"GoWaitWaitGo",
                                {Decision::go, Decision::wait, Decision::wait, Decision::go}}),
    [](const ::testing::TestParamInfo<FlownCase>& info) { return info.param.name; });

}  // namespace
}  // namespace staygo::executor
