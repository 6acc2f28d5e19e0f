#pragma once
// The --policy option and the learned policy's settings, alike in every command.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "core/expected.hpp"
#include "policies/learned_policy.hpp"
#include "policies/policy.hpp"
#include "storage/advisor.hpp"

namespace staygo::world {
class World;
}

namespace staygo::cli {

struct PolicyOptions {
  std::string policy = "wait";
  std::string regressor = "tree";
  std::string memory = "12";
  std::string reset = "reset1";
  double op_time_s = 1800;

  void add_to(CLI::App& app, const std::string& default_policy = "wait");
};

Expected<policies::LearnedConfig> learned_config(const PolicyOptions& options);
// Opens (or creates) a store for --policy learned or adaptive; an existing store keeps the policy
// it was created with, and a different --policy is refused.
Expected<storage::Advisor> open_store_advisor(const std::string& path,
                                              const PolicyOptions& options);
Expected<std::unique_ptr<policies::Policy>> make_policy(const PolicyOptions& options,
                                                        const world::World& world);

}  // namespace staygo::cli
