#pragma once
// Every policy by name, in one table made from the descriptors (descriptor.hpp) in the order
// of policy_kind.hpp: the command line's --policy, the decision benchmark (staygo bench), the
// settings listing and the Python module read it, so a new policy joins all of them with its
// file and its line in policy_kind.hpp.
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/expected.hpp"
#include "policies/descriptor.hpp"
#include "policies/policy.hpp"
#include "policies/policy_settings.hpp"

namespace staygo::world {
class World;
}

namespace staygo::policies {

// In the order the benchmark lists them (policy_kind.hpp's).
std::span<const PolicyDescriptor> registered_policies();
const PolicyDescriptor* find_policy(std::string_view name);
// "wait, go, random, oracle, learned, perceptron, adaptive, oracle-yesterday": for error
// messages and --help.
std::string policy_names();

// The policy `settings.policy` with the settings given (the learner's, the perceptron's, the
// adaptive policy's): what --policy flies and a sweep's cells fly. Errors: the refusal of the
// policy's settings (the adaptive settings' rule across two of them, check(AdaptiveConfig)).
Expected<std::unique_ptr<Policy>> make_policy(const PolicySettings& settings,
                                              const world::World& world);

}  // namespace staygo::policies
