#include "policies/static_policies.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "policies/policy_settings.hpp"
#include "policies/registry.hpp"
#include "world/world.hpp"

namespace staygo::policies {

namespace {

template <class P>
Expected<std::unique_ptr<Policy>> make_plain(const PolicySettings& /*settings*/,
                                             const PolicyEnvironment& /*environment*/) {
  return std::unique_ptr<Policy>(std::make_unique<P>());
}

template <int LagDays>
Expected<std::unique_ptr<Policy>> make_oracle(const PolicySettings& /*settings*/,
                                              const PolicyEnvironment& environment) {
  if (environment.world == nullptr) throw std::logic_error("the oracle needs the world");
  return std::unique_ptr<Policy>(std::make_unique<OraclePolicy>(*environment.world, LagDays));
}

}  // namespace

const PolicyDescriptor& wait_descriptor() {
  static const PolicyDescriptor d{PolicyKind::wait,     "wait",      "always stay (paper's Wait)",
                                  /*learns=*/false,
                                  /*benchmarked=*/true, no_settings, make_plain<WaitPolicy>};
  return d;
}

const PolicyDescriptor& go_descriptor() {
  static const PolicyDescriptor d{PolicyKind::go, "go",        "always go (paper's Go)", false,
                                  true,           no_settings, make_plain<GoPolicy>};
  return d;
}

const PolicyDescriptor& random_descriptor() {
  static const PolicyDescriptor d{PolicyKind::random,
                                  "random",
                                  "a fair coin per POI (paper's Random)",
                                  false,
                                  true,
                                  no_settings,
                                  make_plain<RandomPolicy>};
  return d;
}

const PolicyDescriptor& oracle_descriptor() {
  static const PolicyDescriptor d{PolicyKind::oracle,
                                  "oracle",
                                  "the optimal decision with the true p (the yardstick)",
                                  false,
                                  false,
                                  no_settings,
                                  make_oracle<0>};
  return d;
}

const PolicyDescriptor& oracle_yesterday_descriptor() {
  static const PolicyDescriptor d{
      PolicyKind::oracle_yesterday,
      "oracle-yesterday",
      "the optimal decision with the true p of the day before (a reference: perfect learning "
      "from past missions, none during one)",
      false,
      false,
      no_settings,
      make_oracle<1>};
  return d;
}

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

bool is_static(const PolicyDescriptor& policy) {
  return !policy.learns && policy.settings().empty();
}

std::unique_ptr<Policy> build_static_policy(std::string_view name, const world::World* world) {
  const auto* policy = find_policy(name);
  if (policy == nullptr || !is_static(*policy)) return nullptr;
  return policy->make_default({world, 0});
}

Expected<std::unique_ptr<Policy>> make_static_policy(std::string_view name,
                                                     const world::World& world) {
  if (auto made = build_static_policy(name, &world)) return made;
  return Error{ErrorCode::invalid_input,
               fmt::format("unknown policy '{}' ({})", name, policy_names())};
}

}  // namespace staygo::policies
