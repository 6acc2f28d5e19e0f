#include "policies/static_policies.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "policies/registry.hpp"
#include "world/world.hpp"

namespace staygo::policies {

namespace {

template <class P>
std::unique_ptr<Policy> make_plain(const world::World* /*world*/) {
  return std::make_unique<P>();
}

template <int LagDays>
std::unique_ptr<Policy> make_oracle(const world::World* world) {
  if (world == nullptr) throw std::logic_error("the oracle needs the world");
  return std::make_unique<OraclePolicy>(*world, LagDays);
}

struct StaticPolicy {
  std::string_view name;
  std::unique_ptr<Policy> (*make)(const world::World* world);
};

constexpr StaticPolicy kStaticPolicies[] = {
    {"wait", make_plain<WaitPolicy>},     {"go", make_plain<GoPolicy>},
    {"random", make_plain<RandomPolicy>}, {"oracle", make_oracle<0>},
    {"oracle-yesterday", make_oracle<1>},
};

}  // namespace

std::string_view to_string(Decision decision) { return decision == Decision::go ? "go" : "wait"; }

double daily_penalty_s(std::span<const VisitOutcome> visits) {
  double total_s = 0;
  for (const auto& v : visits) {
    if (v.decision == Decision::go && v.event) total_s += v.penalty_s;
    if (v.decision == Decision::wait && !v.event) total_s += v.gain_s;
  }
  return total_s;
}

std::uint64_t RandomPolicy::seed_for(std::uint64_t stream, int day) {
  return stream * 1000003ULL + static_cast<std::uint64_t>(day) + (0x5EEDULL << 32);
}

void RandomPolicy::begin_mission(const MissionContext& context) {
  rng_ = SplitMix64(seed_for(context.stream, context.day));
}

Decision RandomPolicy::decide(const VisitContext&) {
  return rng_.next_unit() < 0.5 ? Decision::go : Decision::wait;
}

Decision OraclePolicy::decide(const VisitContext& visit) {
  const int day = std::clamp(day_ - lag_days_, 0, world_->day_count() - 1);
  const double p = world_->p(day, visit.poi, visit.hour);
  return go_pays(p, visit.gain_s, visit.penalty_s) ? Decision::go : Decision::wait;
}

Decision ScriptedPolicy::decide(const VisitContext&) {
  if (decisions_.empty()) return Decision::wait;
  const auto d = decisions_[std::min(next_, decisions_.size() - 1)];
  ++next_;
  return d;
}

std::unique_ptr<Policy> build_static_policy(std::string_view name, const world::World* world) {
  for (const auto& p : kStaticPolicies)
    if (p.name == name) return p.make(world);
  return nullptr;
}

Expected<std::unique_ptr<Policy>> make_static_policy(std::string_view name,
                                                     const world::World& world) {
  if (auto made = build_static_policy(name, &world)) return made;
  return Error{ErrorCode::invalid_input,
               fmt::format("unknown policy '{}' ({})", name, policy_names())};
}

}  // namespace staygo::policies
