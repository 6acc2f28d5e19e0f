#include "cli/policy_options.hpp"

#include <fmt/format.h>

#include "cli/checks.hpp"
#include "learning/regressor.hpp"
#include "policies/adaptive_policy.hpp"
#include "policies/learned_policy.hpp"
#include "policies/registry.hpp"
#include "policies/static_policies.hpp"

namespace staygo::cli {

void PolicyOptions::add_to(CLI::App& app, const std::string& default_policy) {
  policy = default_policy;
  app.add_option("--policy", policy, "Policy: " + policies::policy_names())->capture_default_str();
  add_learned_to(app);
  const policies::PerceptronConfig d;
  app.add_option("--neighbourhood", perceptron.neighbourhood_m,
                 "Perceptron: neighbourhood D, metres (POIs within D feed a POI's perceptron)")
      ->default_val(d.neighbourhood_m);
  app.add_option("--history", perceptron.history,
                 "Perceptron: history H, the missions remembered per POI")
      ->default_val(d.history);
  app.add_option("--threshold", perceptron.threshold_s,
                 "Perceptron: training threshold theta, seconds (train when |y| <= theta)")
      ->default_val(d.threshold_s);
  app.add_option("--learning-rate", perceptron.learning_rate,
                 "Perceptron: learning rate eta, the weight step")
      ->default_val(d.learning_rate);
}

void PolicyOptions::add_learned_to(CLI::App& app) {
  regressor_option =
      app.add_option("--regressor", regressor, "Learned policy: linear, tree or bayes")
          ->capture_default_str();
  memory_option = app.add_option("--memory", memory,
                                 "Learned policy: experience memory H per (POI, hour), or inf")
                      ->capture_default_str();
  reset_option =
      app.add_option("--reset", reset, "Learned policy: anomaly reset none, reset1 or reset2")
          ->capture_default_str();
  op_time_option = app.add_option("--op-time", op_time_s,
                                  "Learned policy: opT, seconds (context of hours to fit)")
                       ->capture_default_str()
                       ->check(finite_number(0.0, 86400.0));  // opT: at most a day
}

Expected<policies::PerceptronConfig> perceptron_config(const PolicyOptions& options) {
  if (auto why = policies::check(options.perceptron); !why.empty()) {
    // Name the option the user gave.
    const char* option = why.starts_with("neighbourhood") ? "--neighbourhood"
                         : why.starts_with("history")     ? "--history"
                         : why.starts_with("threshold")   ? "--threshold"
                                                          : "--learning-rate";
    return Error{fmt::format("{}: {}", option, why)};
  }
  return options.perceptron;
}

namespace {
bool given(const CLI::Option* option) { return option != nullptr && option->count() > 0; }
}  // namespace

Status check_store_settings(const PolicyOptions& o, const storage::Settings& stored,
                            const std::string& db) {
  if (stored.policy != "learned") return Ok{};  // the learned options do not apply
  auto memory = policies::parse_memory(o.memory);
  if (!memory) return Error{"--memory: " + memory.error().message};
  std::string differing;
  const auto note = [&](bool differs, const CLI::Option* option, const std::string& value) {
    if (differs && given(option)) differing += fmt::format(" {} {}", option->get_name(), value);
  };
  note(o.regressor != stored.regressor, o.regressor_option, o.regressor);
  note(*memory != stored.memory, o.memory_option, o.memory);
  note(o.reset != stored.reset, o.reset_option, o.reset);
  note(o.op_time_s != stored.op_time_s, o.op_time_option, fmt::format("{:g}", o.op_time_s));
  if (differing.empty()) return Ok{};
  return Error{fmt::format(
      "the command line asks for{} but the store {} was made with {}; leave those options out "
      "to use the store's settings, or use another store",
      differing, db, storage::describe(stored))};
}

Expected<storage::Settings> new_store_settings(const PolicyOptions& o) {
  auto config = learned_config(o);
  if (!config) return config.error();
  storage::Settings settings;
  settings.policy = o.policy == "adaptive" ? "adaptive" : "learned";
  settings.regressor = config->regressor;
  settings.memory = config->memory;
  settings.reset = o.reset;
  settings.op_time_s = config->op_time_s;
  settings.seed = config->seed;
  return settings;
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
  auto settings = new_store_settings(options);
  if (!settings) return settings.error();
  storage::OpenOptions open;
  open.settings_for_new = *settings;
  auto opened = storage::Advisor::open(path, open);
  if (!opened) return opened.error();
  if (opened->settings().policy != options.policy)
    return Error{fmt::format("--policy {}: {} was created with the {} policy", options.policy, path,
                             opened->settings().policy)};
  if (auto same = check_store_settings(options, opened->settings(), path); !same)
    return same.error();
  return opened;
}

Expected<std::unique_ptr<policies::Policy>> make_policy(const PolicyOptions& options,
                                                        const world::World& world) {
  if (options.policy == "learned") {
    auto config = learned_config(options);
    if (!config) return config.error();
    return std::unique_ptr<policies::Policy>(std::make_unique<policies::LearnedPolicy>(*config));
  }
  if (options.policy == "perceptron") {
    auto config = perceptron_config(options);
    if (!config) return config.error();
    return std::unique_ptr<policies::Policy>(std::make_unique<policies::PerceptronPolicy>(*config));
  }
  if (options.policy == "adaptive")
    return std::unique_ptr<policies::Policy>(std::make_unique<policies::AdaptivePolicy>());
  auto made = policies::make_static_policy(options.policy, world);
  if (!made) return Error{"--policy: " + made.error().message};
  return made;
}

}  // namespace staygo::cli
