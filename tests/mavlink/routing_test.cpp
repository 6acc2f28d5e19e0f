// mavlink/routing.hpp against the rules of ArduPilot's MAVLink_routing.cpp (its comment's 1a-1e,
// 2a-2d), for a vehicle (1, 1) with a ground station (255, 190) on link 1 and a companion
// (1, 191) on link 0.
#include <gtest/gtest.h>

#include <vector>

#include "mavlink/routing.hpp"

namespace staygo::mavlink {
namespace {

using Links = std::vector<std::size_t>;

CommandLong command_to(uint8_t sys, uint8_t comp) {
  CommandLong c;
  c.target_system = sys;
  c.target_component = comp;
  return c;
}

class Routing : public ::testing::Test {
 protected:
  void SetUp() override {
    // Both introduce themselves: each HEARTBEAT goes to the other link.
    EXPECT_EQ(table.route(0, 3, 1, 191, Heartbeat{}).forward_to, (Links{1, 2}));
    EXPECT_EQ(table.route(1, 3, 255, 190, Heartbeat{}).forward_to, (Links{0, 2}));
  }
  RoutingTable table{1, 1};
};

TEST(RoutingTargets, MessagesWithAndWithoutTargets) {
  EXPECT_FALSE(targets_of(Heartbeat{}).system.has_value());
  EXPECT_FALSE(targets_of(StatusText{}).component.has_value());
  const Targets t = targets_of(command_to(3, 4));
  ASSERT_TRUE(t.system && t.component);
  EXPECT_EQ(*t.system, 3);
  EXPECT_EQ(*t.component, 4);
  SetMode m;  // a target system, no target component
  m.target_system = 7;
  EXPECT_EQ(targets_of(m).system, 7);
  EXPECT_FALSE(targets_of(m).component.has_value());
}

TEST_F(Routing, AHeartbeatSkipsTheLinksItsSenderIsOn) {
  // The ground station heard again on link 1: links 0 and 2, never back to 1.
  EXPECT_EQ(table.route(1, 3, 255, 190, Heartbeat{}).forward_to, (Links{0, 2}));
  // The same ground station also seen on link 2: now only link 0 hears it from link 1.
  table.route(2, 3, 255, 190, Heartbeat{});
  EXPECT_EQ(table.route(1, 3, 255, 190, Heartbeat{}).forward_to, (Links{0}));
}

TEST_F(Routing, BroadcastsGoToEveryOtherLinkWithSomeoneOnItAndAreHandled) {
  const auto r = table.route(0, 3, 1, 191, StatusText{});  // no target (2a)
  EXPECT_TRUE(r.process_locally);
  EXPECT_EQ(r.forward_to, (Links{1}));                           // link 2: nobody seen there
  const auto z = table.route(1, 3, 255, 190, command_to(0, 0));  // target 0 (2b)
  EXPECT_TRUE(z.process_locally);
  EXPECT_EQ(z.forward_to, (Links{0}));
}

TEST_F(Routing, ForTheVehicleAloneIsHandledNotForwarded) {
  const auto r = table.route(1, 3, 255, 190, command_to(1, 1));  // 1d
  EXPECT_TRUE(r.process_locally);
  EXPECT_TRUE(r.forward_to.empty());
  const auto any = table.route(0, 3, 1, 191, command_to(1, 0));  // any component of ours
  EXPECT_TRUE(any.process_locally);
  EXPECT_EQ(any.forward_to, (Links{}));  // the companion's own link excluded; nobody else of 1
}

TEST_F(Routing, ForAnotherComponentGoesToItsLinkOnly) {
  // The ground station commands the companion: forwarded to link 0 (2d), not handled.
  const auto r = table.route(1, 3, 255, 190, command_to(1, 191));
  EXPECT_FALSE(r.process_locally);
  EXPECT_EQ(r.forward_to, (Links{0}));
  // A component nobody has seen: handled here (1e), forwarded nowhere.
  const auto unknown = table.route(1, 3, 255, 190, command_to(1, 100));
  EXPECT_TRUE(unknown.process_locally);
  EXPECT_TRUE(unknown.forward_to.empty());
}

TEST_F(Routing, ForAnotherSystemGoesWhereThatSystemWasSeen) {
  // The companion answers the ground station (any component of 255): link 1 only (2c).
  const auto r = table.route(0, 3, 1, 191, command_to(255, 0));
  EXPECT_FALSE(r.process_locally);
  EXPECT_EQ(r.forward_to, (Links{1}));
  // Component 7 of system 255 was never seen, but system 255 was: forwarded there as well.
  EXPECT_EQ(table.route(0, 3, 1, 191, command_to(255, 7)).forward_to, (Links{1}));
  // A system never seen: nowhere, and not for us.
  const auto lost = table.route(0, 3, 1, 191, command_to(42, 1));
  EXPECT_FALSE(lost.process_locally);
  EXPECT_TRUE(lost.forward_to.empty());
}

TEST_F(Routing, OurOwnFramesAreNeitherLearnedNorForwarded) {
  const auto r = table.route(2, 3, 1, 1, StatusText{});
  EXPECT_TRUE(r.process_locally);
  EXPECT_TRUE(r.forward_to.empty());
  EXPECT_FALSE(table.seen(1, 1, 2));
}

TEST_F(Routing, RepliesGoToTheLinkOfTheirTarget) {
  EXPECT_EQ(table.links_for(command_to(255, 190), 3), (Links{1}));
  EXPECT_EQ(table.links_for(command_to(1, 191), 3), (Links{0}));
  EXPECT_EQ(table.links_for(Heartbeat{}, 3), (Links{0, 1, 2}));       // to everyone
  EXPECT_EQ(table.links_for(command_to(0, 0), 3), (Links{0, 1, 2}));  // broadcast
  EXPECT_EQ(table.links_for(command_to(9, 9), 3), (Links{0, 1, 2}));  // never seen: everywhere
}

TEST(RoutingLimits, KeepsAtMostTwentyRoutes) {
  RoutingTable table(1, 1);
  for (int s = 2; s < 40; ++s) table.route(0, 2, static_cast<uint8_t>(s), 1, Heartbeat{});
  EXPECT_TRUE(table.seen(21, 1, 0));
  EXPECT_FALSE(table.seen(22, 1, 0));
}

}  // namespace
}  // namespace staygo::mavlink
