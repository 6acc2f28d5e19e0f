// staygo as a component on the vehicle (issue 27 item 1): its identity, its own acks, others'
// traffic ignored, and what the operator is told (executor/operator_report.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "executor/mission_transfer.hpp"
#include "executor/operator_report.hpp"
#include "executor/vehicle_link.hpp"
#include "mavlink/transport.hpp"
#include "vehicle/emulated_link.hpp"

namespace staygo::executor {
namespace {

namespace ml = staygo::mavlink;

// The emulated vehicle on a link it shares with another ground station (255, 190): before each
// of the vehicle's answers to staygo comes an answer addressed to that ground station (a
// COMMAND_ACK DENIED for the same command, a MISSION_COUNT of its download).
class SharedLink : public vehicle::EmulatedLink {
 public:
  using EmulatedLink::EmulatedLink;
  std::vector<std::pair<ml::Frame, ml::Message>> from_staygo;

 protected:
  void from_gcs(const ml::Message& m, uint8_t sysid, uint8_t compid,
                std::vector<ml::Message>& replies) override {
    ml::Frame f;
    f.sysid = sysid;
    f.compid = compid;
    from_staygo.emplace_back(f, m);
    if (const auto* c = std::get_if<ml::CommandLong>(&m)) {
      ml::CommandAck other;
      other.command = c->command;
      other.result = static_cast<uint8_t>(ml::MavResult::denied);
      other.target_system = 255;
      other.target_component = ml::component::missionplanner;
      replies.emplace_back(other);
    }
    if (std::holds_alternative<ml::MissionRequestList>(m)) {
      ml::MissionCount other;
      other.target_system = 255;
      other.target_component = ml::component::missionplanner;
      other.count = 9;
      replies.emplace_back(other);
    }
    EmulatedLink::from_gcs(m, sysid, compid, replies);
  }
};

struct Shared {
  SharedLink* link = nullptr;
  std::unique_ptr<ml::Connection> connection;
  std::unique_ptr<VehicleLink> vehicle;
};

Shared connect() {
  Shared s;
  auto link = std::make_unique<SharedLink>(vehicle::VehicleConfig{});
  s.link = link.get();
  const Clock& clock = link->clock();
  s.connection =
      std::make_unique<ml::Connection>(std::move(link), 255, ml::component::onboard_computer);
  s.vehicle = std::make_unique<VehicleLink>(
      *s.connection, LinkOptions{}, [](const std::string&) {}, clock);
  return s;
}

TEST(Component, TakesTheVehiclesSystemIdAndSendsItsOwnHeartbeat) {
  Shared s = connect();
  ASSERT_TRUE(s.vehicle->wait_heartbeat().has_value());
  EXPECT_EQ(s.vehicle->own_system(), 1);
  EXPECT_EQ(s.vehicle->own_component(), 191);
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(s.vehicle->pump(10).has_value());  // 3 s
  int heartbeats = 0;
  for (const auto& [frame, m] : s.link->from_staygo) {
    EXPECT_EQ(frame.sysid, 1);  // nothing went out before the vehicle's system id was known
    EXPECT_EQ(frame.compid, 191);
    if (const auto* hb = std::get_if<ml::Heartbeat>(&m)) {
      ++heartbeats;
      EXPECT_EQ(hb->type, static_cast<uint8_t>(ml::MavType::onboard_controller));
      EXPECT_EQ(hb->autopilot, static_cast<uint8_t>(ml::MavAutopilot::invalid));
    }
  }
  EXPECT_GE(heartbeats, 2);
  EXPECT_LE(heartbeats, 4);
}

TEST(Component, AnAckForAnotherGroundStationIsNotStaygos) {
  Shared s = connect();
  ASSERT_TRUE(s.vehicle->wait_heartbeat().has_value());
  auto mode = s.vehicle->set_mode(ml::copter_mode::guided);
  ASSERT_TRUE(mode.has_value()) << mode.error().message;  // the DENIED was the other's
  auto armed = s.vehicle->command(ml::cmd::component_arm_disarm, {1, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(armed.has_value()) << armed.error().message;
  EXPECT_TRUE(s.link->vehicle().armed());
  // Every command went to the autopilot's own component.
  for (const auto& [frame, m] : s.link->from_staygo)
    if (const auto* c = std::get_if<ml::CommandLong>(&m)) {
      EXPECT_EQ(c->target_system, 1);
      EXPECT_EQ(c->target_component, 1);
    }
}

TEST(Component, AnotherGroundStationsMissionDownloadIsIgnored) {
  Shared s = connect();
  ASSERT_TRUE(s.vehicle->wait_heartbeat().has_value());
  auto items = download_mission(*s.vehicle);  // the vehicle holds no mission: 0 items, not 9
  ASSERT_TRUE(items.has_value()) << items.error().message;
  EXPECT_TRUE(items->empty());
}

TEST(OperatorReport, LinesFitAStatustextAndSayWhatHappened) {
  using policies::Decision;
  EXPECT_EQ(decision_text(7, Decision::go, 0.1234), "staygo POI 7: go p=0.12");
  EXPECT_EQ(decision_text(12, Decision::wait, std::nullopt), "staygo POI 12: wait p=?");
  EXPECT_EQ(decision_text(3, Decision::wait, std::numeric_limits<double>::quiet_NaN()),
            "staygo POI 3: wait p=?");
  EXPECT_EQ(result_text(7, true), "staygo POI 7: event");
  EXPECT_EQ(result_text(7, false), "staygo POI 7: no event");
  EXPECT_EQ(return_text(10000), "staygo POI 10000: return");
  EXPECT_EQ(done_text(812.44), "staygo: mission done 812.4 s");
  EXPECT_EQ(stopped_text(Error{ErrorCode::pilot_override, "the vehicle left GUIDED"}),
            "staygo: pilot override, stopped");
  EXPECT_EQ(stopped_text(Error{ErrorCode::link_lost, "no HEARTBEAT"}), "staygo abort: link_lost");
  EXPECT_LE(decision_text(10000, Decision::wait, 0.999).size(), kStatusTextChars);
  EXPECT_LE(done_text(1e9).size(), kStatusTextChars);
}

}  // namespace
}  // namespace staygo::executor
