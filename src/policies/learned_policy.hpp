#pragma once
// The paper's learned policy (§V, paper-setup §5). Before a mission it fits a regressor on the
// experience memory's entries for the mission's context (the plan's POIs, hours from
// hour(t_start) to hour(t_start + opT)); at a POI it goes iff go_pays(p̂ at the actual hour),
// p̂ the fitted model's prediction there, clipped to [0, 1]; after the mission it records every
// visit's <poi, hour, event> and runs the anomaly detector on the daily penalty, resetting the
// memory to the last mission on an anomaly. With no relevant experience (day 0, a new plan)
// it waits everywhere.
//
// For the onboard advisor: memory() loads and exports entries, estimate() is the current p̂,
// detector_window() is the detector's state (tests read it). The
// detector's Isolation Forest seed is derived from (settings.seed, context.stream, day), so a
// campaign's runs are deterministic and do not depend on which thread runs them.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/expected.hpp"
#include "learning/anomaly_detector.hpp"
#include "learning/experience_memory.hpp"
#include "learning/regressor.hpp"
#include "policies/policy.hpp"
#include "policies/policy_settings.hpp"

namespace staygo::policies {

using learning::parse_reset_method;
using learning::ResetMethod;  // none | reset1 | reset2

// The former name of the learned policy's settings.
using LearnedConfig = LearnerSettings;

// "12" (a whole number >= 1) or "inf", as the [learning] memory setting reads it.
Expected<std::optional<int>> parse_memory(std::string_view text);

class LearnedPolicy final : public Policy {
 public:
  // Checks the settings against their declarations (policy_settings.hpp); the error names the
  // setting ("memory: 0 is outside 1..1000000 or inf entries").
  static Expected<std::unique_ptr<LearnedPolicy>> make(const LearnerSettings& settings);

  std::string name() const override;
  void begin_mission(const MissionContext& context) override;
  Decision decide(const VisitContext& visit) override;
  MissionReport end_mission(const MissionOutcome& outcome) override;

  const LearnerSettings& config() const { return config_; }
  learning::ExperienceMemory& memory() { return memory_; }
  const learning::ExperienceMemory& memory() const { return memory_; }
  // Whether this mission has a fitted model (false: no relevant experience, it waits).
  bool has_model() const { return has_model_; }
  // p̂(poi, hour) for this mission: the fitted model's prediction clipped to [0, 1], for any
  // POI and hour (also outside the context); NaN without a model.
  double estimate(int poi, int hour) const;
  const std::vector<int>& context_hours() const { return hours_; }
  std::span<const double> detector_window() const { return detector_.window(); }
  // A policy of `settings` that goes on from this one's state between two missions, exactly as
  // if it had flown the same missions itself (reproduce flies runs that share their first days
  // once): settings may differ in memory H and reset method only, and the memory and detector
  // must be what those settings would have made of the same days (refused otherwise).
  Expected<std::unique_ptr<LearnedPolicy>> fork(const LearnerSettings& settings) const;
  // The Isolation Forest seed of a day's check.
  static std::uint64_t detector_seed(std::uint64_t seed, std::uint64_t stream, int day);

 private:
  explicit LearnedPolicy(const LearnerSettings& settings);  // settings already checked

  LearnerSettings config_;
  learning::ExperienceMemory memory_;
  learning::AnomalyDetector detector_;
  std::unique_ptr<learning::Regressor> regressor_;
  bool has_model_ = false;
  int poi_count_ = 0;
  std::vector<int> hours_;
  std::uint64_t stream_ = 0;
  std::vector<learning::Observation> observations_;
};

}  // namespace staygo::policies
