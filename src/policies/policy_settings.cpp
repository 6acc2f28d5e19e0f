#include "policies/policy_settings.hpp"

#include <fmt/core.h>

#include "policies/registry.hpp"

namespace staygo::policies {

namespace st = staygo::settings;

const st::Schema<LearnerSettings>& learner_settings() {
  using learning::RegressorKind;
  using learning::ResetMethod;
  static const st::Schema<LearnerSettings> schema{
      "learning",
      {
          st::choice(
              st::Info{.name = "regressor",
                       .option = "--regressor",
                       .description = "Learned policy: the estimator of p (as scikit-learn)"},
              &LearnerSettings::regressor,
              {{"linear", RegressorKind::linear},
               {"tree", RegressorKind::tree},
               {"bayes", RegressorKind::bayes}}),
          // 10^6 entries per (POI, hour) is decades of daily missions; more is a typo.
          st::count_or_inf(st::Info{.name = "memory",
                                    .option = "--memory",
                                    .unit = "entries",
                                    .description = "Learned policy: experience memory H per (POI, "
                                                   "hour)",
                                    .min = 1,
                                    .max = 1000000},
                           &LearnerSettings::memory),
          st::choice(st::Info{.name = "reset",
                              .option = "--reset",
                              .description = "Learned policy: anomaly reset of the memory"},
                     &LearnerSettings::reset,
                     {{"none", ResetMethod::none},
                      {"reset1", ResetMethod::reset1},
                      {"reset2", ResetMethod::reset2}}),
          // A day: past that every hour is in the context anyway.
          st::number(st::Info{.name = "op_time_s",
                              .option = "--op-time",
                              .unit = "s",
                              .description = "Learned policy: opT, the hours past takeoff the "
                                             "estimates reach",
                              .min = 0,
                              .max = 86400},
                     &LearnerSettings::op_time_s),
          // Up to 2^63 - 1, so SQLite's and TOML's 64-bit signed integers hold every seed.
          st::count(st::Info{.name = "seed",
                             .option = "--learning-seed",
                             .description = "Learned policy: the Isolation Forest's random stream "
                                            "(reset2)",
                             .min = 0,
                             .max = 9.3e18},
                    &LearnerSettings::seed),
      }};
  return schema;
}

const st::Schema<PerceptronConfig>& perceptron_settings() {
  // Upper bounds: far past any mission (a 1000 km neighbourhood, an hour-long threshold), so
  // only typos and non-numbers are refused.
  static const st::Schema<PerceptronConfig> schema{
      "perceptron",
      {
          st::number(st::Info{.name = "neighbourhood_m",
                              .option = "--neighbourhood",
                              .unit = "m",
                              .description = "Perceptron: neighbourhood D (POIs within D feed a "
                                             "POI's perceptron)",
                              .min = 0,
                              .max = 1e6},
                     &PerceptronConfig::neighbourhood_m),
          st::count(st::Info{.name = "history",
                             .option = "--history",
                             .unit = "missions",
                             .description = "Perceptron: history H, the missions remembered per "
                                            "POI",
                             .min = 1,
                             .max = 1000},
                    &PerceptronConfig::history),
          st::number(st::Info{.name = "threshold_s",
                              .option = "--threshold",
                              .unit = "s",
                              .description = "Perceptron: training threshold theta (train when "
                                             "|y| <= theta)",
                              .min = 0,
                              .max = 3600},
                     &PerceptronConfig::threshold_s),
          st::number(st::Info{.name = "learning_rate",
                              .option = "--learning-rate",
                              .description = "Perceptron: learning rate eta, the weight step",
                              .min = 0,
                              .max = 1e6},
                     &PerceptronConfig::learning_rate),
          st::number(st::Info{.name = "bias_s",
                              .unit = "s",
                              .description = "Perceptron: bias B toward staying",
                              .min = -3600,
                              .max = 3600},
                     &PerceptronConfig::bias_s),
      }};
  return schema;
}

const st::Schema<AdaptiveConfig>& adaptive_settings() {
  // Probabilities strictly inside (0, 1): 0 or 1 would make a log-odds infinite.
  const auto probability = [](std::string name, std::string option, std::string description) {
    return st::Info{.name = std::move(name),
                    .option = std::move(option),
                    .description = std::move(description),
                    .min = 0,
                    .max = 1,
                    .min_open = true,
                    .max_open = true};
  };
  static const st::Schema<AdaptiveConfig> schema{
      "adaptive",
      {
          // Below 0.5: a swap probability of 1/2 or more would forget everything at once.
          st::number(st::Info{.name = "cell_switch",
                              .option = "--cell-switch",
                              .description = "Adaptive: probability that a cell's class swaps "
                                             "between two missions",
                              .min = 0,
                              .max = 0.5,
                              .max_open = true},
                     &AdaptiveConfig::cell_switch),
          st::number(probability("neighbour_switch", "--neighbour-switch",
                                 "Adaptive: prior probability that consecutive POIs differ in "
                                 "class"),
                     &AdaptiveConfig::neighbour_switch),
          st::number(probability("change_hazard_mission", "--change-hazard-mission",
                                 "Adaptive: prior probability of a change at a mission's first "
                                 "POI"),
                     &AdaptiveConfig::change_hazard_mission),
          st::number(probability("change_hazard_visit", "--change-hazard-visit",
                                 "Adaptive: prior probability that a change starts at a POI"),
                     &AdaptiveConfig::change_hazard_visit),
          st::number(probability("change_persistence", "--change-persistence",
                                 "Adaptive: probability that the POI after a changed one changed "
                                 "too"),
                     &AdaptiveConfig::change_persistence),
          // 0 allowed: no local changes (the model of the stores before schema version 8).
          st::number(st::Info{.name = "local_change_hazard",
                              .option = "--local-change-hazard",
                              .description = "Adaptive: prior probability that a local change "
                                             "(a few POIs in a row) starts at a POI",
                              .min = 0,
                              .max = 1,
                              .max_open = true},
                     &AdaptiveConfig::local_change_hazard),
          st::number(probability("local_change_persistence", "--local-change-persistence",
                                 "Adaptive: probability that the POI after a locally changed one "
                                 "changed too"),
                     &AdaptiveConfig::local_change_persistence),
          st::number(probability("declare_threshold", "--declare-threshold",
                                 "Adaptive: smoothed P(changed) at which a mission declares a "
                                 "change"),
                     &AdaptiveConfig::declare_threshold),
          st::number(st::Info{.name = "level_discount",
                              .option = "--level-discount",
                              .description = "Adaptive: lambda, the levels' evidence weighs "
                                             "lambda^k after k missions",
                              .min = 0,
                              .max = 1,
                              .min_open = true},
                     &AdaptiveConfig::level_discount),
          st::number(probability("low_prior_mean", "--low-prior-mean",
                                 "Adaptive: prior mean of the low level (below the high one)"),
                     &AdaptiveConfig::low_prior_mean),
          st::number(probability("high_prior_mean", "--high-prior-mean",
                                 "Adaptive: prior mean of the high level"),
                     &AdaptiveConfig::high_prior_mean),
          st::number(st::Info{.name = "level_prior_count",
                              .option = "--level-prior-count",
                              .unit = "visits",
                              .description = "Adaptive: strength of the levels' Beta priors "
                                             "(pseudo-visits)",
                              .min = 0,
                              .max = 1e15,  // the tests pin the levels with 1e13
                              .min_open = true},
                     &AdaptiveConfig::level_prior_count),
          st::number(st::Info{.name = "change_prior_count",
                              .option = "--change-prior-count",
                              .unit = "missions",
                              .description = "Adaptive: strength of the mission hazard's Beta "
                                             "prior (pseudo-missions; 1e15: never learnt)",
                              .min = 0,
                              .max = 1e15,
                              .min_open = true},
                     &AdaptiveConfig::change_prior_count),
      }};
  return schema;
}

Status check(const AdaptiveConfig& config) {
  if (auto ok = adaptive_settings().validate(config); !ok) return ok;
  if (!(config.low_prior_mean < config.high_prior_mean))
    return Error{ErrorCode::invalid_input,
                 fmt::format("low_prior_mean {} is not below high_prior_mean {}",
                             config.low_prior_mean, config.high_prior_mean)};
  return Ok{};
}

std::string memory_label(const std::optional<int>& memory) {
  return memory ? fmt::format("H{}", *memory) : std::string("Hinf");
}

std::string memory_text(const std::optional<int>& memory) {
  return memory ? std::to_string(*memory) : std::string("inf");
}

std::string describe(const LearnerSettings& s) {
  return fmt::format("{}, H = {}, {}, opT = {} s", learning::to_string(s.regressor),
                     s.memory ? std::to_string(*s.memory) : std::string("inf"),
                     learning::to_string(s.reset), s.op_time_s);
}

const st::Schema<PolicySettings>& policy_settings() {
  static const st::Schema<PolicySettings> schema = [] {
    std::vector<std::pair<std::string, PolicyKind>> choices;
    for (const auto& p : registered_policies()) choices.emplace_back(p.name, p.kind);
    std::vector<st::Field<PolicySettings>> fields{st::choice(
        st::Info{
            .name = "policy", .option = "--policy", .description = "Policy deciding at each POI"},
        &PolicySettings::policy, std::move(choices))};
    for (const auto& p : registered_policies())
      for (auto& f : p.settings()) fields.push_back(std::move(f));
    return st::Schema<PolicySettings>{"policy", std::move(fields)};
  }();
  return schema;
}

}  // namespace staygo::policies
