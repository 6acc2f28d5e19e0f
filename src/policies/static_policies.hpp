#pragma once
// The paper's benchmark policies (§VI-B): Wait, Go, Random and the Oracle, plus a scripted
// policy that replays given decisions (the validation scenarios and the executor's tests).
#include <memory>
#include <string_view>
#include <vector>

#include "core/splitmix64.hpp"
#include "policies/descriptor.hpp"
#include "policies/policy.hpp"

namespace staygo::world {
class World;
}

namespace staygo::policies {

class WaitPolicy final : public Policy {
 public:
  std::string name() const override { return "wait"; }
  Decision decide(const VisitContext&) override { return Decision::wait; }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<WaitPolicy>(*this); }
};

class GoPolicy final : public Policy {
 public:
  std::string name() const override { return "go"; }
  Decision decide(const VisitContext&) override { return Decision::go; }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<GoPolicy>(*this); }
};

// A fair coin per decision; for campaign stream k and day d the coin is SplitMix64 seeded
// with k * 1000003 + d + (0x5EED << 32), one draw per POI in visiting order (paper-setup §5).
class RandomPolicy final : public Policy {
 public:
  std::string name() const override { return "random"; }
  void begin_mission(const MissionContext& context) override;
  Decision decide(const VisitContext&) override;
  // begin_mission reseeds the coin, so a copy's is the original's.
  std::unique_ptr<Policy> clone() const override { return std::make_unique<RandomPolicy>(*this); }
  static std::uint64_t seed_for(std::uint64_t stream, int day);

 private:
  SplitMix64 rng_{0};
};

// The optimal decision with the world's true probability at the visit's POI, hour and day.
// With `lag_days` 1 (`oracle-yesterday`) it decides with the true p of the day before (day 0:
// of day 0): everything learning from past missions could know, and nothing of today. A
// reference for the benchmark: what a change since yesterday costs whoever learns perfectly
// between missions but not during one. No clone(): a copy would still read this world.
class OraclePolicy final : public Policy {
 public:
  explicit OraclePolicy(const world::World& world, int lag_days = 0)
      : world_(&world), lag_days_(lag_days) {}
  std::string name() const override { return lag_days_ == 0 ? "oracle" : "oracle-yesterday"; }
  void begin_mission(const MissionContext& context) override { day_ = context.day; }
  Decision decide(const VisitContext& visit) override;

 private:
  const world::World* world_;
  int lag_days_;
  int day_ = 0;
};

// Replays decisions by visit index (the last one repeats if the mission is longer).
class ScriptedPolicy final : public Policy {
 public:
  explicit ScriptedPolicy(std::vector<Decision> decisions) : decisions_(std::move(decisions)) {}
  std::string name() const override { return "scripted"; }
  void begin_mission(const MissionContext&) override { next_ = 0; }
  Decision decide(const VisitContext&) override;

 private:
  std::vector<Decision> decisions_;
  std::size_t next_ = 0;
};

// A static policy: one that neither learns nor has settings (wait, go, random, the oracles).
bool is_static(const PolicyDescriptor& policy);

// A static policy's name -> the policy with its descriptor's factory, nullptr for any other
// name. The oracles read `world` (std::logic_error if null), the others need none.
std::unique_ptr<Policy> build_static_policy(std::string_view name, const world::World* world);

// build_static_policy, or an error naming the policies; "learned", "perceptron" and "adaptive"
// are built by the caller from their settings (make_policy in registry.hpp).
Expected<std::unique_ptr<Policy>> make_static_policy(std::string_view name,
                                                     const world::World& world);

}  // namespace staygo::policies
