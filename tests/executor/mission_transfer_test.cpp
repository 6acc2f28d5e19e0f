// The mission protocol's GCS side (executor/mission_transfer.hpp) against the emulated
// ArduCopter in simulated time: a round trip, a refusal, a request that never comes, a link
// lost half-way. Every wait is simulated, so none of this depends on the machine's load.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "executor/mission_executor.hpp"
#include "executor/mission_transfer.hpp"
#include "fake_vehicle.hpp"
#include "flight/timings.hpp"

namespace staygo::executor {
namespace {

namespace ml = staygo::mavlink;
using testing::SimulatedVehicle;

std::vector<ml::MissionItemInt> some_items(int n) {
  std::vector<ml::MissionItemInt> items(static_cast<std::size_t>(n) + 1);
  for (int i = 1; i <= n; ++i) {
    auto& it = items[static_cast<std::size_t>(i)];
    it.command = ml::cmd::nav_waypoint;
    it.frame = ml::frame::global_relative_alt_int;
    it.param1 = static_cast<float>(i);  // hold s
    it.x = 1000 * i;
    it.y = -700 * i;
    it.z = 10.0f + static_cast<float>(i);
  }
  items[0].command = ml::cmd::nav_waypoint;
  items[0].frame = ml::frame::global_int;
  return items;
}

struct Gcs {
  explicit Gcs(SimulatedVehicle& v, LinkOptions o = {})
      : link(
            v.connection(), o, [this](const std::string& l) { log.push_back(l); }, v.clock()) {
    EXPECT_TRUE(link.wait_heartbeat().has_value());
  }
  std::vector<std::string> log;
  VehicleLink link;
};

TEST(MissionTransfer, UploadThenDownloadGivesTheSameItems) {
  vehicle::VehicleConfig config;
  config.home_lat_deg = 47.3977419;
  config.home_lon_deg = 8.5455938;
  config.home_alt_msl_m = 488.0;
  SimulatedVehicle vehicle({}, config);
  Gcs gcs(vehicle);
  const auto items = some_items(12);
  ASSERT_TRUE(upload_mission(gcs.link, items).has_value());
  // What the vehicle stored, field by field.
  const auto& stored = vehicle.vehicle().mission();
  ASSERT_EQ(stored.size(), items.size());
  for (std::size_t i = 1; i < items.size(); ++i) {
    EXPECT_EQ(stored[i].seq, i);
    EXPECT_EQ(stored[i].x, items[i].x);
    EXPECT_EQ(stored[i].param1, items[i].param1);
  }
  auto back = download_mission(gcs.link);
  ASSERT_TRUE(back.has_value()) << back.error().message;
  ASSERT_EQ(back->size(), items.size());
  // Item 0 is home, as ArduPilot answers it.
  EXPECT_EQ((*back)[0].x, std::lround(config.home_lat_deg * 1e7));
  EXPECT_EQ((*back)[0].y, std::lround(config.home_lon_deg * 1e7));
  EXPECT_FLOAT_EQ((*back)[0].z, 488.0f);
  for (std::size_t i = 1; i < items.size(); ++i) {
    SCOPED_TRACE(i);
    const auto& a = items[i];
    const auto& b = (*back)[i];
    EXPECT_EQ(b.seq, i);
    EXPECT_EQ(b.command, a.command);
    EXPECT_EQ(b.frame, a.frame);
    EXPECT_EQ(b.x, a.x);
    EXPECT_EQ(b.y, a.y);
    EXPECT_EQ(b.z, a.z);
    EXPECT_EQ(b.param1, a.param1);
    EXPECT_EQ(b.current, i == 1 ? 1 : 0);  // a new mission starts at item 1
  }
  // A second upload replaces the first.
  ASSERT_TRUE(upload_mission(gcs.link, some_items(3)).has_value());
  EXPECT_EQ(vehicle.vehicle().mission().size(), 4u);
}

TEST(MissionTransfer, AVehicleThatDropsRequestsIsAskedAgainThenReported) {
  // Half of the vehicle's requests are lost: the upload still completes (timeouts, resends).
  SimulatedVehicle vehicle;
  int n = 0;
  vehicle.drop([&](const ml::Message& m) {
    return std::holds_alternative<ml::MissionRequestInt>(m) && (n++ % 2 == 0);
  });
  Gcs gcs(vehicle);
  const auto items = some_items(6);
  ASSERT_TRUE(upload_mission(gcs.link, items).has_value());
  EXPECT_EQ(vehicle.vehicle().mission().size(), items.size());
}

TEST(MissionTransfer, RefusedUploadIsAClearError) {
  vehicle::VehicleConfig config;
  config.max_mission_items = 4;
  SimulatedVehicle vehicle({}, config);
  Gcs gcs(vehicle);
  ASSERT_TRUE(upload_mission(gcs.link, some_items(2)).has_value());
  auto s = upload_mission(gcs.link, some_items(6));
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().code, ErrorCode::vehicle_refused);
  EXPECT_NE(s.error().message.find("mission upload refused by the vehicle: MAV_MISSION_NO_SPACE"),
            std::string::npos)
      << s.error().message;
  EXPECT_EQ(vehicle.vehicle().mission().size(), 3u);  // the old mission stays

  // An item it cannot fly (a local frame) is refused too, naming the item.
  auto items = some_items(2);
  items[2].frame = ml::frame::local_ned;
  s = upload_mission(gcs.link, items);
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().code, ErrorCode::vehicle_refused);
  EXPECT_NE(s.error().message.find("MAV_MISSION_UNSUPPORTED_FRAME"), std::string::npos)
      << s.error().message;
}

TEST(MissionTransfer, ARequestThatNeverComesTimesOutAfterTheRetries) {
  SimulatedVehicle vehicle;
  vehicle.drop(
      [](const ml::Message& m) { return std::holds_alternative<ml::MissionRequestInt>(m); });
  Gcs gcs(vehicle);
  const double start_s = vehicle.clock().now_s();
  auto s = upload_mission(gcs.link, some_items(3));
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().code, ErrorCode::link_timeout);
  EXPECT_EQ(s.error().message,
            "mission upload: no MISSION_REQUEST_INT for item 0 from the vehicle within 1.5 s, "
            "sent 6 times");
  // Six sends of MISSION_COUNT, 1.5 s apart (simulated time).
  const double took_s = vehicle.clock().now_s() - start_s;
  EXPECT_GE(took_s, 6 * 1.5);
  EXPECT_LT(took_s, 6 * 1.5 + 0.1);

  // A download whose items never come.
  SimulatedVehicle v2;
  Gcs g2(v2);
  ASSERT_TRUE(upload_mission(g2.link, some_items(3)).has_value());
  v2.drop([](const ml::Message& m) { return std::holds_alternative<ml::MissionItemInt>(m); });
  auto d = download_mission(g2.link);
  ASSERT_FALSE(d.has_value());
  EXPECT_EQ(d.error().code, ErrorCode::link_timeout);
  EXPECT_EQ(d.error().message,
            "mission download: no MISSION_ITEM_INT 0 of 4 from the vehicle within 0.25 s, sent 6 "
            "times");
}

TEST(MissionTransfer, LinkLostDuringTheUploadIsReportedAsSuch) {
  SimulatedVehicle vehicle;
  LinkOptions o;
  o.heartbeat_timeout_s = 2.0;
  Gcs gcs(vehicle, o);
  // The link dies after the first two requests.
  int requests = 0;
  auto items = some_items(8);
  vehicle.drop([&](const ml::Message& m) {
    if (std::holds_alternative<ml::MissionRequestInt>(m)) ++requests;
    return requests > 2;
  });
  auto s = upload_mission(gcs.link, items);
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().code, ErrorCode::link_lost);
  EXPECT_NE(s.error().message.find("mission upload: link lost"), std::string::npos)
      << s.error().message;
}

TEST(MissionTransfer, SetCurrentIsAcknowledgedAndReported) {
  SimulatedVehicle vehicle;
  Gcs gcs(vehicle);
  ASSERT_TRUE(upload_mission(gcs.link, some_items(4)).has_value());
  ASSERT_TRUE(set_mission_current(gcs.link, 3).has_value());
  EXPECT_EQ(vehicle.vehicle().mission_current(), 3);
  for (int i = 0; i < 50 && gcs.link.mission_current() != 3; ++i) ASSERT_TRUE(gcs.link.pump(5));
  EXPECT_EQ(gcs.link.mission_current(), 3);
  auto bad = set_mission_current(gcs.link, 9);  // no such item
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().code, ErrorCode::vehicle_refused);
}

}  // namespace
}  // namespace staygo::executor

namespace staygo::executor {
namespace {

// An AUTO leg on the emulator is the flight model's AUTO leg (one code path: flight::AutoMotion),
// timed from the AUTO command to the arrival rule; an abort by DO_SET_MISSION_CURRENT back to
// the start replans from the stopping point, as the model's penalty does.
TEST(AutoMission, LegAndAbortOnTheEmulatorAreTheFlightModels) {
  SimulatedVehicle vehicle;
  Gcs gcs(vehicle);
  const ExecutorOptions options;
  auto takeoff = prepare_and_take_off(gcs.link, options, 120.0, [](const std::string&) {});
  ASSERT_TRUE(takeoff.has_value()) << takeoff.error().message;
  // Home (0, 0), a waypoint 50 m north with a long hold, and home again.
  constexpr double kMetresPerE7 = 0.011131884502145034;  // ArduPilot's LOCATION_SCALING_FACTOR
  auto items = some_items(2);
  items[1].x = static_cast<int32_t>(std::lround(50.0 / kMetresPerE7));
  items[1].y = 0;
  items[1].z = 10.0f;
  items[1].param1 = 60.0f;
  items[2].x = 0;
  items[2].y = 0;
  items[2].z = 10.0f;
  items[2].param1 = 60.0f;
  ASSERT_TRUE(upload_mission(gcs.link, items).has_value());
  const Eigen::Vector3d start = takeoff->ground_ned_m + Eigen::Vector3d(0, 0, -10.0);
  const Eigen::Vector3d b = start + Eigen::Vector3d(50.0, 0, 0);
  auto sent = gcs.link.set_mode(ml::copter_mode::auto_mission);
  ASSERT_TRUE(sent.has_value()) << sent.error().message;
  auto at_b = wait_arrival(gcs.link, b, options, *sent, *sent + 60, "B");
  ASSERT_TRUE(at_b.has_value()) << at_b.error().message;
  const flight::FlightParams params;
  EXPECT_NEAR(*at_b - *sent, flight::auto_leg_time_s(params, 50.0), 0.03);
  // Holding at B (60 s): no MISSION_ITEM_REACHED yet, the current item is still B.
  EXPECT_EQ(vehicle.vehicle().mission_current(), 1);
  // The leg to home, aborted 6 s after its command: back to B.
  auto go = set_mission_current(gcs.link, 2);
  ASSERT_TRUE(go.has_value());
  ASSERT_TRUE(gcs.link.wait_until(*go + 6.0).has_value());
  auto back = set_mission_current(gcs.link, 1);
  ASSERT_TRUE(back.has_value());
  auto again = wait_arrival(gcs.link, b, options, *back, *back + 60, "B again");
  ASSERT_TRUE(again.has_value()) << again.error().message;
  // The leg's start delay: the vehicle has flown 6 s − STAYGO_AUTO_START_DELAY when aborted,
  // which the mission's penalty (procT from the go command) counts.
  EXPECT_NEAR(*again - *back, flight::auto_penalty_time_s(params, 50.0, 6.0), 0.1);
  EXPECT_NEAR(*again - *back,
              flight::auto_penalty_after_leaving_s(params, 50.0, 6.0 - params.auto_start_delay_s),
              0.1);
  for (const auto seq : gcs.link.take_items_reached()) EXPECT_NE(seq, 1) << "B's hold ended";
}

// The operator's items on the emulator as ArduCopter runs them: a NAV_DELAY holds where the
// vehicle is for its seconds, a DO_CHANGE_SPEED before a leg flies it at that speed (the flight
// model's leg at WPNAV_SPEED = that speed), a CONDITION_DELAY holds back the DO item after it.
TEST(AutoMission, DelaysAndSpeedChangesRunAsArduCopterRunsThem) {
  SimulatedVehicle vehicle;
  Gcs gcs(vehicle);
  const ExecutorOptions options;
  auto takeoff = prepare_and_take_off(gcs.link, options, 120.0, [](const std::string&) {});
  ASSERT_TRUE(takeoff.has_value()) << takeoff.error().message;
  constexpr double kMetresPerE7 = 0.011131884502145034;  // ArduPilot's LOCATION_SCALING_FACTOR
  auto items = some_items(2);  // home, B 50 m north (hold 2 s), then home (C)
  items[1].x = static_cast<int32_t>(std::lround(50.0 / kMetresPerE7));
  items[1].y = 0;
  items[1].z = 10.0f;
  items[1].param1 = 2.0f;
  ml::MissionItemInt c = items[2];
  c.x = 0;
  c.y = 0;
  c.z = 10.0f;
  c.param1 = 0;
  ml::MissionItemInt delay;
  delay.command = ml::cmd::nav_delay;
  delay.param1 = 5;
  ml::MissionItemInt speed;
  speed.command = ml::cmd::do_change_speed;
  speed.param1 = 1;
  speed.param2 = 8;
  ml::MissionItemInt wait = delay;
  wait.command = ml::cmd::condition_delay;
  wait.param1 = 3;
  ml::MissionItemInt camera;
  camera.command = ml::cmd::do_digicam_control;
  items = {items[0], items[1], delay, speed, wait, camera, c};
  ASSERT_TRUE(upload_mission(gcs.link, items).has_value());
  auto sent = gcs.link.set_mode(ml::copter_mode::auto_mission);
  ASSERT_TRUE(sent.has_value()) << sent.error().message;
  // When each item completes (MISSION_ITEM_REACHED), on the vehicle clock.
  std::vector<std::pair<uint16_t, double>> reached;
  const Eigen::Vector3d home = takeoff->ground_ned_m + Eigen::Vector3d(0, 0, -10.0);
  auto at_c = wait_for(
      gcs.link,
      [&]() -> Expected<bool> {
        for (const auto seq : gcs.link.take_items_reached())
          reached.emplace_back(seq, gcs.link.now_s());
        return reached.size() >= 2;
      },
      *sent + 120, "the delay's end");
  ASSERT_TRUE(at_c.has_value()) << at_c.error().message;
  ASSERT_EQ(reached[0].first, 1);
  ASSERT_EQ(reached[1].first, 2);
  EXPECT_NEAR(reached[1].second - reached[0].second, 5.0, 0.05);  // NAV_DELAY 5 s
  const double left = reached[1].second;
  auto back = wait_arrival(gcs.link, home, options, left, left + 60, "C");
  ASSERT_TRUE(back.has_value()) << back.error().message;
  flight::FlightParams fast;
  fast.wpnav_speed_mps = 8;  // the DO_CHANGE_SPEED's
  EXPECT_NEAR(*back - left, flight::auto_leg_time_s(fast, 50.0), 0.1);
  EXPECT_GT(*back - left, flight::auto_leg_time_s(fast, 50.0) - 0.1);
  const flight::FlightParams plain;
  EXPECT_GT(flight::auto_leg_time_s(plain, 50.0) - flight::auto_leg_time_s(fast, 50.0), 2.0);
  // Items 3, 4 at once when the leg to C started, 5 held back 3 s by the CONDITION_DELAY.
  const auto& done = vehicle.vehicle().items_done();
  ASSERT_EQ(done.size(), 3u);
  EXPECT_EQ(done[0].seq, 3);
  EXPECT_EQ(done[1].seq, 4);
  EXPECT_EQ(done[2].seq, 5);
  EXPECT_NEAR(done[2].at_s - done[1].at_s, 3.0, 0.01);
  EXPECT_NEAR(done[0].at_s, done[1].at_s, 1e-9);
}

}  // namespace
}  // namespace staygo::executor
