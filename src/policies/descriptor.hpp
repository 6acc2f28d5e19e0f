#pragma once
// One descriptor per policy: its name, one-line description, whether it learns, its settings
// and its factory. Each policy's file defines its own (`const PolicyDescriptor&
// learned_descriptor()`, declared below for every line of policy_kind.hpp), and everything a
// user sees is made from them: PolicyKind's names, the --policy choices, the registry
// (registry.hpp), --help, the benchmark's list and `staygo settings`.
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "core/expected.hpp"
#include "core/settings.hpp"
#include "policies/policy.hpp"
#include "policies/policy_kind.hpp"

namespace staygo::world {
class World;
}

namespace staygo::policies {

struct PolicySettings;

// What a policy may be built with besides its settings.
struct PolicyEnvironment {
  const world::World* world = nullptr;  // the truth, for the oracles only
  std::uint64_t learning_seed = 0;      // the learned policy's detector stream (paper-setup §5)
};

struct PolicyDescriptor {
  PolicyKind kind;
  std::string_view name;         // --policy's value, and Policy::name() (learned: its prefix)
  std::string_view description;  // one line, for --help and the benchmark's report
  bool learns;       // carries what it saw from mission to mission (its decisions change)
  bool benchmarked;  // flown by the decision benchmark (the oracle is its yardstick)
  // Its settings as fields of PolicySettings (nest() of its own schema; none for a static
  // policy): policy_settings() is `policy` and every descriptor's fields.
  std::vector<settings::Field<PolicySettings>> (*settings)();
  // The policy of `settings` (only its own are read). Errors: its settings' refusal.
  Expected<std::unique_ptr<Policy>> (*make)(const PolicySettings& settings,
                                            const PolicyEnvironment& environment);

  // The policy with its declared defaults (the learned one seeded with
  // environment.learning_seed); a refusal of the defaults is a bug (std::logic_error).
  std::unique_ptr<Policy> make_default(const PolicyEnvironment& environment) const;
  // Its settings' names ("regressor", "memory", ...).
  std::vector<std::string> setting_names() const;
};

// No settings: what a static policy's descriptor gives as `settings`.
inline std::vector<settings::Field<PolicySettings>> no_settings() { return {}; }

#define STAYGO_POLICY_DESCRIPTOR(id) const PolicyDescriptor& id##_descriptor();
STAYGO_POLICIES(STAYGO_POLICY_DESCRIPTOR)
#undef STAYGO_POLICY_DESCRIPTOR

// The descriptor of `kind`.
const PolicyDescriptor& descriptor(PolicyKind kind);
std::string_view to_string(PolicyKind kind);

}  // namespace staygo::policies
