#include "policies/registry.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "policies/adaptive_policy.hpp"
#include "policies/learned_policy.hpp"
#include "policies/perceptron_policy.hpp"
#include "policies/static_policies.hpp"

namespace staygo::policies {

namespace {

template <class P>
std::unique_ptr<Policy> make_plain(const PolicyEnvironment&) {
  return std::make_unique<P>();
}

// A static policy, built where all of them are (build_static_policy).
template <PolicyKind Kind>
std::unique_ptr<Policy> make_static(const PolicyEnvironment& environment) {
  auto made = build_static_policy(to_string(Kind), environment.world);
  if (!made) throw std::logic_error(fmt::format("{} is not a static policy", to_string(Kind)));
  return made;
}

std::unique_ptr<Policy> make_learned(const PolicyEnvironment& environment) {
  LearnerSettings config;  // the paper's: tree, H = 12, reset1, opT 30 min
  config.seed = environment.learning_seed;
  auto made = LearnedPolicy::make(config);  // the defaults are within their declarations
  if (!made) throw std::logic_error("the learned policy's defaults: " + made.error().message);
  return std::move(*made);
}

constexpr RegisteredPolicy kPolicies[] = {
    {"wait", "always stay (paper's Wait)", true, make_static<PolicyKind::wait>},
    {"go", "always go (paper's Go)", true, make_static<PolicyKind::go>},
    {"random", "a fair coin per POI (paper's Random)", true, make_static<PolicyKind::random>},
    {"oracle", "the optimal decision with the true p (the yardstick)", false,
     make_static<PolicyKind::oracle>},
    {"learned", "the paper's learned policy: tree, H = 12, reset1", true, make_learned},
    {"perceptron", "P25's perceptron predictor: D = 75 m, H = 8", true,
     make_plain<PerceptronPolicy>},
    {"adaptive", "learns during the mission, detects change (issue 10)", true,
     make_plain<AdaptivePolicy>},
    {"oracle-yesterday",
     "the optimal decision with the true p of the day before (a reference: perfect learning "
     "from past missions, none during one)",
     false, make_static<PolicyKind::oracle_yesterday>},
};

}  // namespace

std::span<const RegisteredPolicy> registered_policies() { return kPolicies; }

const RegisteredPolicy* find_policy(std::string_view name) {
  for (const auto& p : kPolicies)
    if (p.name == name) return &p;
  return nullptr;
}

Expected<std::unique_ptr<Policy>> make_policy(const PolicySettings& settings,
                                              const world::World& world) {
  switch (settings.policy) {
    case PolicyKind::learned: {
      auto made = LearnedPolicy::make(settings.learner);
      if (!made) return made.error();
      return std::unique_ptr<Policy>(std::move(*made));
    }
    case PolicyKind::perceptron:
      return std::unique_ptr<Policy>(std::make_unique<PerceptronPolicy>(settings.perceptron));
    case PolicyKind::adaptive: {
      if (auto ok = check(settings.adaptive); !ok) return ok.error();
      return std::unique_ptr<Policy>(std::make_unique<AdaptivePolicy>(settings.adaptive));
    }
    default:
      break;
  }
  return make_static_policy(to_string(settings.policy), world);
}

std::string policy_names() {
  std::string out;
  for (const auto& p : kPolicies) out += fmt::format("{}{}", out.empty() ? "" : ", ", p.name);
  return out;
}

}  // namespace staygo::policies
