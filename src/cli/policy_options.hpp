#pragma once
// The --policy option and the learned policy's settings, alike in every command: options
// generated from the declarations in policies/policy_settings.hpp.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "core/expected.hpp"
#include "policies/policy.hpp"
#include "policies/policy_settings.hpp"
#include "storage/advisor.hpp"

namespace staygo::world {
class World;
}

namespace staygo::cli {

struct PolicyOptions {
  policies::PolicySettings settings;

  policies::PolicyKind policy() const { return settings.policy; }
  const policies::LearnerSettings& learner() const { return settings.learner; }
  // --policy, --regressor, --memory, --reset, --op-time, --learning-seed.
  void add_to(CLI::App& app, policies::PolicyKind default_policy = policies::PolicyKind::wait);
};

// Opens (or creates) a store for --policy learned or adaptive; an existing store keeps the policy
// it was created with, and a different --policy is refused.
Expected<storage::Advisor> open_store_advisor(const std::string& path,
                                              const PolicyOptions& options);
Expected<std::unique_ptr<policies::Policy>> make_policy(const PolicyOptions& options,
                                                        const world::World& world);

}  // namespace staygo::cli
