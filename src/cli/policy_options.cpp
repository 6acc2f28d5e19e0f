#include "cli/policy_options.hpp"

#include <fmt/core.h>

#include "cli/settings_options.hpp"
#include "policies/adaptive_policy.hpp"
#include "policies/learned_policy.hpp"
#include "policies/static_policies.hpp"

namespace staygo::cli {

void PolicyOptions::add_to(CLI::App& app, policies::PolicyKind default_policy) {
  settings.policy = default_policy;
  const auto& schema = policies::policy_settings();
  for (const auto& field : schema.fields()) add_setting(app, schema, settings, field.info.name);
}

Expected<storage::Advisor> open_store_advisor(const std::string& path,
                                              const PolicyOptions& options) {
  using policies::PolicyKind;
  if (options.policy() != PolicyKind::learned && options.policy() != PolicyKind::adaptive)
    return Error{"--db needs --policy learned or adaptive"};
  storage::OpenOptions open;
  static_cast<policies::LearnerSettings&>(open.settings_for_new) = options.learner();
  open.settings_for_new.policy = options.policy();
  auto opened = storage::Advisor::open(path, open);
  if (!opened) return opened.error();
  if (opened->settings().policy != options.policy())
    return Error{fmt::format("--policy {}: {} was created with the {} policy",
                             policies::to_string(options.policy()), path,
                             policies::to_string(opened->settings().policy))};
  return opened;
}

Expected<std::unique_ptr<policies::Policy>> make_policy(const PolicyOptions& options,
                                                        const world::World& world) {
  if (options.policy() == policies::PolicyKind::learned) {
    auto made = policies::LearnedPolicy::make(options.learner());
    if (!made) return made.error();
    return std::unique_ptr<policies::Policy>(std::move(*made));
  }
  if (options.policy() == policies::PolicyKind::adaptive)
    return std::unique_ptr<policies::Policy>(std::make_unique<policies::AdaptivePolicy>());
  auto made = policies::make_static_policy(policies::to_string(options.policy()), world);
  if (!made) return made.error().prefixed("--policy");
  return made;
}

}  // namespace staygo::cli
