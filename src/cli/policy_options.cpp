#include "cli/policy_options.hpp"

#include "cli/settings_options.hpp"
#include "policies/learned_policy.hpp"
#include "policies/static_policies.hpp"

namespace staygo::cli {

void PolicyOptions::add_to(CLI::App& app, policies::PolicyKind default_policy) {
  settings.policy = default_policy;
  const auto& schema = policies::policy_settings();
  for (const auto& field : schema.fields()) add_setting(app, schema, settings, field.info.name);
}

Expected<std::unique_ptr<policies::Policy>> make_policy(const PolicyOptions& options,
                                                        const world::World& world) {
  if (options.policy() == policies::PolicyKind::learned) {
    auto made = policies::LearnedPolicy::make(options.learner());
    if (!made) return made.error();
    return std::unique_ptr<policies::Policy>(std::move(*made));
  }
  auto made = policies::make_static_policy(policies::to_string(options.policy()), world);
  if (!made) return made.error().prefixed("--policy");
  return made;
}

}  // namespace staygo::cli
