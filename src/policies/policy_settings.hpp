#pragma once
// The policies' settings, declared once (core/settings.hpp): which policy flies, and the
// learned policy's configuration (paper §V, paper-setup §5). The simulator, the reproduction,
// the onboard advisor and its store, the setup TOML and the command line all hold these
// structs and read them through these schemas.
#include <cstdint>
#include <optional>
#include <string>

#include "core/settings.hpp"
#include "learning/anomaly_detector.hpp"
#include "learning/regressor.hpp"
#include "policies/adaptive_policy.hpp"
#include "policies/descriptor.hpp"
#include "policies/perceptron_policy.hpp"

namespace staygo::policies {

// The learned policy's configuration. Defaults: the paper's chosen configuration (tree,
// H = 12, reset1, opT 30 min).
struct LearnerSettings {
  learning::RegressorKind regressor = learning::RegressorKind::tree;
  std::optional<int> memory = 12;  // H: entries kept per (POI, hour); nullopt: H = inf
  learning::ResetMethod reset = learning::ResetMethod::reset1;
  double op_time_s = 1800;  // opT (paper-setup §5 choice: 30 min)
  std::uint64_t seed = 0;   // seeds reset2's Isolation Forest

  bool operator==(const LearnerSettings&) const = default;
};

// [learning]: regressor, memory, reset, op_time_s, seed.
const settings::Schema<LearnerSettings>& learner_settings();
// "tree, H = 12, reset1, opT = 1800 s".
std::string describe(const LearnerSettings& settings);
// "H12" or "Hinf".
std::string memory_label(const std::optional<int>& memory);
// "12" or "inf", as the memory setting is written.
std::string memory_text(const std::optional<int>& memory);

// [perceptron]: neighbourhood_m, history, threshold_s, learning_rate, bias_s (P25).
const settings::Schema<PerceptronConfig>& perceptron_settings();
// [adaptive]: the adaptive policy's priors and thresholds (src/policies/README.md). The one
// rule across settings (low_prior_mean < high_prior_mean) is checked by check(AdaptiveConfig).
const settings::Schema<AdaptiveConfig>& adaptive_settings();
// Every adaptive setting within its declaration, and the low level's prior below the high's.
Status check(const AdaptiveConfig& config);

// The policy a command flies: its kind (policy_kind.hpp) and every configurable policy's
// settings (only the chosen policy's are used). A new policy with settings adds its config
// struct here, and its descriptor nests that struct's schema (descriptor.hpp).
struct PolicySettings {
  PolicyKind policy = PolicyKind::wait;
  LearnerSettings learner;
  PerceptronConfig perceptron;
  AdaptiveConfig adaptive;
};
// policy (its choices: the registry's names), then every descriptor's settings in the
// registry's order under their own names (the names are unique across the policies).
const settings::Schema<PolicySettings>& policy_settings();

}  // namespace staygo::policies
