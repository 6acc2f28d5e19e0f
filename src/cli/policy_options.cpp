#include "cli/policy_options.hpp"

#include <fmt/core.h>

#include "learning/regressor.hpp"
#include "policies/adaptive_policy.hpp"
#include "policies/learned_policy.hpp"
#include "policies/static_policies.hpp"

namespace staygo::cli {

void PolicyOptions::add_to(CLI::App& app, const std::string& default_policy) {
  policy = default_policy;
  app.add_option("--policy", policy, "Policy: wait, go, random, oracle, learned or adaptive")
      ->capture_default_str();
  app.add_option("--regressor", regressor, "Learned policy: linear, tree or bayes")
      ->capture_default_str();
  app.add_option("--memory", memory, "Learned policy: experience memory H per (POI, hour), or inf")
      ->capture_default_str();
  app.add_option("--reset", reset, "Learned policy: anomaly reset none, reset1 or reset2")
      ->capture_default_str();
  app.add_option("--op-time", op_time_s, "Learned policy: opT, seconds (context of hours to fit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

Expected<policies::LearnedConfig> learned_config(const PolicyOptions& options) {
  policies::LearnedConfig config;
  if (!learning::make_regressor(options.regressor)) {
    return Error{"--regressor: unknown regressor '" + options.regressor +
                 "' (linear, tree, bayes)"};
  }
  config.regressor = options.regressor;
  auto memory = policies::parse_memory(options.memory);
  if (!memory) return Error{"--memory: " + memory.error().message};
  config.memory = *memory;
  auto reset = policies::parse_reset_method(options.reset);
  if (!reset) return Error{"--reset: " + reset.error().message};
  config.reset = *reset;
  config.op_time_s = options.op_time_s;
  return config;
}

Expected<storage::Advisor> open_store_advisor(const std::string& path,
                                              const PolicyOptions& options) {
  if (options.policy != "learned" && options.policy != "adaptive")
    return Error{"--db needs --policy learned or adaptive"};
  auto config = learned_config(options);
  if (!config) return config.error();
  storage::OpenOptions open;
  open.settings_for_new = {options.policy, config->regressor, config->memory,
                           options.reset,  config->op_time_s, config->seed};
  auto opened = storage::Advisor::open(path, open);
  if (!opened) return opened.error();
  if (opened->settings().policy != options.policy)
    return Error{fmt::format("--policy {}: {} was created with the {} policy", options.policy, path,
                             opened->settings().policy)};
  return opened;
}

Expected<std::unique_ptr<policies::Policy>> make_policy(const PolicyOptions& options,
                                                        const world::World& world) {
  if (options.policy == "learned") {
    auto config = learned_config(options);
    if (!config) return config.error();
    return std::unique_ptr<policies::Policy>(std::make_unique<policies::LearnedPolicy>(*config));
  }
  if (options.policy == "adaptive")
    return std::unique_ptr<policies::Policy>(std::make_unique<policies::AdaptivePolicy>());
  auto made = policies::make_static_policy(options.policy, world);
  if (!made) return Error{"--policy: " + made.error().message};
  return made;
}

}  // namespace staygo::cli
