#include "policies/registry.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <vector>

namespace staygo::policies {

namespace {

const std::vector<PolicyDescriptor>& table() {
#define STAYGO_POLICY_ENTRY(id) id##_descriptor(),
  static const std::vector<PolicyDescriptor> all{STAYGO_POLICIES(STAYGO_POLICY_ENTRY)};
#undef STAYGO_POLICY_ENTRY
  static const bool checked = [] {
    for (std::size_t i = 0; i < all.size(); ++i)
      if (static_cast<std::size_t>(all[i].kind) != i)
        throw std::logic_error(
            fmt::format("policy '{}': its descriptor has another line's kind", all[i].name));
    return true;
  }();
  (void)checked;
  return all;
}

}  // namespace

std::span<const PolicyDescriptor> registered_policies() { return table(); }

const PolicyDescriptor& descriptor(PolicyKind kind) {
  return table().at(static_cast<std::size_t>(kind));
}

std::string_view to_string(PolicyKind kind) { return descriptor(kind).name; }

const PolicyDescriptor* find_policy(std::string_view name) {
  for (const auto& p : table())
    if (p.name == name) return &p;
  return nullptr;
}

std::unique_ptr<Policy> PolicyDescriptor::make_default(const PolicyEnvironment& environment) const {
  PolicySettings defaults;
  defaults.policy = kind;
  defaults.learner.seed = environment.learning_seed;
  auto made = make(defaults, environment);
  if (!made)
    throw std::logic_error(fmt::format("the {} policy's defaults: {}", name, made.error().message));
  return std::move(*made);
}

std::vector<std::string> PolicyDescriptor::setting_names() const {
  std::vector<std::string> out;
  for (const auto& field : settings()) out.push_back(field.info.name);
  return out;
}

Expected<std::unique_ptr<Policy>> make_policy(const PolicySettings& settings,
                                              const world::World& world) {
  return descriptor(settings.policy).make(settings, {&world, settings.learner.seed});
}

std::string policy_names() {
  std::string out;
  for (const auto& p : table()) out += fmt::format("{}{}", out.empty() ? "" : ", ", p.name);
  return out;
}

}  // namespace staygo::policies
