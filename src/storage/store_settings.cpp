// The store's settings: their declarations (the policy's, the learner's, the adaptive
// policy's, as one TOML section "store"), the schema version each column came with, and how
// they read in one line.
#include <fmt/core.h>

#include <string>
#include <utility>
#include <vector>

#include "storage/store.hpp"

namespace staygo::storage {

const settings::Schema<Settings>& store_settings() {
  static const settings::Schema<Settings> schema = [] {
    using policies::PolicyKind;
    std::vector<settings::Field<Settings>> fields{settings::choice(
        settings::Info{.name = "policy",
                       .description = "The policy the store's missions are replayed through"},
        &Settings::policy, {{"learned", PolicyKind::learned}, {"adaptive", PolicyKind::adaptive}})};
    // The learner's own declarations, reached through the base.
    for (const auto& f : policies::learner_settings().fields()) {
      fields.push_back({f.info,
                        [set = f.set](Settings& s, const settings::Value& v) {
                          return set(static_cast<policies::LearnerSettings&>(s), v);
                        },
                        [get = f.get](const Settings& s) {
                          return get(static_cast<const policies::LearnerSettings&>(s));
                        }});
    }
    for (auto& f : settings::nest(policies::adaptive_settings(), &Settings::adaptive))
      fields.push_back(std::move(f));
    return settings::Schema<Settings>{"store", std::move(fields)};
  }();
  return schema;
}

bool is_adaptive_setting(const std::string& name) {
  return policies::adaptive_settings().find(name) != nullptr;
}

int column_since(const std::string& name) {
  if (name == "policy") return 3;
  if (name == "change_prior_count") return 6;
  if (name == "local_change_hazard" || name == "local_change_persistence") return 8;
  return is_adaptive_setting(name) ? 5 : 1;
}

const policies::AdaptiveConfig& adaptive_as_flown_before() {
  static const policies::AdaptiveConfig flown = [] {
    policies::AdaptiveConfig c;
    c.cell_switch = 0.01;
    c.change_hazard_mission = 0.002;
    c.change_prior_count = 1e15;
    c.local_change_hazard = 0;  // no local changes before schema version 8
    return c;
  }();
  return flown;
}

std::string describe(const Settings& settings) {
  if (settings.policy != policies::PolicyKind::adaptive) return policies::describe(settings);
  const auto& schema = policies::adaptive_settings();
  const policies::AdaptiveConfig defaults;
  std::string differing;
  for (const auto& f : schema.fields()) {
    const auto text = settings::to_text(f.get(settings.adaptive));
    if (text != settings::to_text(f.get(defaults)))
      differing += fmt::format("{}{} {}", differing.empty() ? "" : ", ", f.info.name, text);
  }
  return differing.empty() ? std::string("adaptive") : fmt::format("adaptive ({})", differing);
}

}  // namespace staygo::storage
