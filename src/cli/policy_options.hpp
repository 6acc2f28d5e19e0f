#pragma once
// The --policy option and every policy's settings, alike in every command: options generated
// from the declarations in policies/policy_settings.hpp.
#include <CLI/CLI.hpp>

#include <map>
#include <memory>
#include <string>

#include "advisor/advisor.hpp"
#include "core/expected.hpp"
#include "policies/policy.hpp"
#include "policies/policy_settings.hpp"
#include "storage/store.hpp"

namespace staygo::world {
class World;
}

namespace staygo::cli {

class CommandSettings;  // settings_options.hpp

struct PolicyOptions {
  policies::PolicySettings settings;
  // The options added by add_to, by setting name: which were given on the command line.
  std::map<std::string, CLI::Option*> added;
  // The command's settings this struct is bound to (bind): which were given, by option or --set.
  const CommandSettings* command = nullptr;

  policies::PolicyKind policy() const { return settings.policy; }
  const policies::LearnerSettings& learner() const { return settings.learner; }
  // Binds the registry's policy section to `settings` (a command's --policy, --memory, ...).
  void bind(CommandSettings& command_settings);
  // --policy and every policy setting that has an option (learned, perceptron, adaptive).
  void add_to(CLI::App& app, policies::PolicyKind default_policy = policies::PolicyKind::wait);
  // The settings a store keeps, the learned and the adaptive policy's (advise: the policy is
  // the store's).
  void add_store_settings_to(CLI::App& app);
  bool given(const std::string& name) const;
};

// A store keeps the settings it was created with (its missions replay through them). The
// policy options given on the command line must agree with them: one that differs is refused
// with one line naming both; options left out take the store's settings.
Status check_store_settings(const PolicyOptions& options, const storage::Settings& stored,
                            const std::string& db);
// The settings of a store created by this command (learned unless --policy adaptive), with the
// learned and the adaptive policy's settings from the options.
storage::Settings new_store_settings(const PolicyOptions& options);

// Opens (or creates) a store for --policy learned or adaptive; an existing store keeps the policy
// it was created with, and a different --policy is refused.
Expected<advisor::Advisor> open_store_advisor(const std::string& path,
                                              const PolicyOptions& options);
Expected<std::unique_ptr<policies::Policy>> make_policy(const PolicyOptions& options,
                                                        const world::World& world);

}  // namespace staygo::cli
