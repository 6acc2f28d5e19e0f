#pragma once
// Every policy by name, in one table: the command line's --policy and the decision benchmark
// (staygo bench) read it, so a new policy joins both with one line in registry.cpp.
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "core/expected.hpp"
#include "policies/policy.hpp"
#include "policies/policy_settings.hpp"

namespace staygo::world {
class World;
}

namespace staygo::policies {

// What a policy may be built with.
struct PolicyEnvironment {
  const world::World* world = nullptr;  // the truth, for the oracle only
  std::uint64_t learning_seed = 0;      // the learned policy's detector stream (paper-setup §5)
};

struct RegisteredPolicy {
  std::string_view name;
  std::string_view description;  // one line, for --help and the benchmark's report
  bool benchmarked;              // flown by the decision benchmark (the oracle is its yardstick)
  // The policy with its documented defaults.
  std::unique_ptr<Policy> (*make)(const PolicyEnvironment& environment);
};

// In the order the benchmark lists them.
std::span<const RegisteredPolicy> registered_policies();
const RegisteredPolicy* find_policy(std::string_view name);
// "wait, go, random, oracle, learned, perceptron": for error messages and --help.
std::string policy_names();

// The policy `settings.policy` with the settings given (the learner's, the perceptron's, the
// adaptive policy's): what --policy flies and a sweep's cells fly. Errors: a static policy's
// refusal, or the adaptive settings' rule across two of them (check(AdaptiveConfig)).
Expected<std::unique_ptr<Policy>> make_policy(const PolicySettings& settings,
                                              const world::World& world);

}  // namespace staygo::policies
