#include "cli/policy_options.hpp"

#include <fmt/core.h>

#include "cli/settings_options.hpp"
#include "policies/registry.hpp"

namespace staygo::cli {

void PolicyOptions::add_to(CLI::App& app, policies::PolicyKind default_policy) {
  settings.policy = default_policy;
  const auto& schema = policies::policy_settings();
  for (const auto& field : schema.fields())
    if (!field.info.option.empty())
      added[field.info.name] = add_setting(app, schema, settings, field.info.name);
}

void PolicyOptions::add_store_settings_to(CLI::App& app) {
  const auto& schema = policies::policy_settings();
  for (const auto& field : policies::learner_settings().fields())
    added[field.info.name] = add_setting(app, schema, settings, field.info.name);
  for (const auto& field : policies::adaptive_settings().fields())
    added[field.info.name] = add_setting(app, schema, settings, field.info.name);
}

void PolicyOptions::bind(CommandSettings& command_settings) {
  command_settings.bind("policy", policies::policy_settings(), settings);
  command = &command_settings;
}

bool PolicyOptions::given(const std::string& name) const {
  if (command != nullptr) return command->given("policy." + name);
  const auto at = added.find(name);
  return at != added.end() && at->second != nullptr && at->second->count() > 0;
}

namespace {

// The store's settings as a command line would give them (the perceptron, which a store cannot
// hold, keeps its defaults).
policies::PolicySettings as_policy_settings(const storage::Settings& stored) {
  policies::PolicySettings out;
  out.policy = stored.policy;
  out.learner = stored;
  out.adaptive = stored.adaptive;
  return out;
}

}  // namespace

Status check_store_settings(const PolicyOptions& o, const storage::Settings& stored,
                            const std::string& db) {
  const auto& schema = policies::policy_settings();
  const auto from_store = as_policy_settings(stored);
  // The settings of the store's policy (its descriptor's): the learner's, or the adaptive
  // policy's.
  const auto relevant = policies::descriptor(stored.policy).setting_names();
  std::string differing;
  for (const auto& name : relevant) {
    if (!o.given(name)) continue;
    const auto asked = schema.text(o.settings, name);
    if (asked != schema.text(from_store, name))
      differing += fmt::format(" {} {}", schema.find(name)->info.option, *asked);
  }
  if (differing.empty()) return Ok{};
  return Error{
      ErrorCode::invalid_input,
      fmt::format(
          "the command line asks for{} but the store {} was made with {}; leave those options out "
          "to use the store's settings, or use another store",
          differing, db, storage::describe(stored))};
}

storage::Settings new_store_settings(const PolicyOptions& o) {
  storage::Settings settings;
  static_cast<policies::LearnerSettings&>(settings) = o.learner();
  settings.adaptive = o.settings.adaptive;
  settings.policy = o.policy() == policies::PolicyKind::adaptive ? policies::PolicyKind::adaptive
                                                                 : policies::PolicyKind::learned;
  return settings;
}

Expected<advisor::Advisor> open_store_advisor(const std::string& path,
                                              const PolicyOptions& options) {
  using policies::PolicyKind;
  if (options.policy() != PolicyKind::learned && options.policy() != PolicyKind::adaptive)
    return Error{ErrorCode::invalid_input, "--db needs --policy learned or adaptive"};
  if (options.policy() == PolicyKind::adaptive) {
    // The rule across two adaptive settings, named by their options before a store is made.
    if (auto ok = policies::check(options.settings.adaptive); !ok)
      return ok.error().prefixed("--low-prior-mean, --high-prior-mean");
  }
  storage::OpenOptions open;
  open.settings_for_new = new_store_settings(options);
  auto opened = advisor::Advisor::open(path, open);
  if (!opened) return opened.error();
  if (opened->settings().policy != options.policy())
    return Error{ErrorCode::invalid_input,
                 fmt::format("--policy {}: {} was created with the {} policy",
                             policies::to_string(options.policy()), path,
                             policies::to_string(opened->settings().policy))};
  if (auto same = check_store_settings(options, opened->settings(), path); !same)
    return same.error();
  return opened;
}

Expected<std::unique_ptr<policies::Policy>> make_policy(const PolicyOptions& options,
                                                        const world::World& world) {
  using policies::PolicyKind;
  auto made = policies::make_policy(options.settings, world);
  if (made) return made;
  switch (options.policy()) {
    case PolicyKind::learned:
      return made;
    case PolicyKind::adaptive:
      // The options were checked one by one; this is the rule across two of them.
      return made.error().prefixed("--low-prior-mean, --high-prior-mean");
    default:
      return made.error().prefixed("--policy");
  }
}

}  // namespace staygo::cli
