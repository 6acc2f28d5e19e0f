#pragma once
// The --policy option and the learned policy's settings, alike in every command.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "advisor/advisor.hpp"
#include "core/expected.hpp"
#include "policies/learned_policy.hpp"
#include "policies/perceptron_policy.hpp"
#include "policies/policy.hpp"
#include "storage/store.hpp"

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
  policies::PerceptronConfig perceptron;
  // The learned policy's options as CLI11 holds them: which were given on the command line.
  CLI::Option* regressor_option = nullptr;
  CLI::Option* memory_option = nullptr;
  CLI::Option* reset_option = nullptr;
  CLI::Option* op_time_option = nullptr;

  void add_to(CLI::App& app, const std::string& default_policy = "wait");
  // --regressor, --memory, --reset, --op-time only (advise: the policy is the store's).
  void add_learned_to(CLI::App& app);
};

// A store keeps the settings it was created with (its missions replay through them). The
// learned-policy options given on the command line must agree with them: one that differs is
// refused with one line naming both; options left out take the store's settings.
Status check_store_settings(const PolicyOptions& options, const storage::Settings& stored,
                            const std::string& db);
// The settings of a store created by this command.
Expected<storage::Settings> new_store_settings(const PolicyOptions& options);

Expected<policies::LearnedConfig> learned_config(const PolicyOptions& options);
Expected<policies::PerceptronConfig> perceptron_config(const PolicyOptions& options);
// Opens (or creates) a store for --policy learned or adaptive; an existing store keeps the policy
// it was created with, and a different --policy is refused.
Expected<storage::Advisor> open_store_advisor(const std::string& path,
                                              const PolicyOptions& options);
Expected<std::unique_ptr<policies::Policy>> make_policy(const PolicyOptions& options,
                                                        const world::World& world);

}  // namespace staygo::cli
