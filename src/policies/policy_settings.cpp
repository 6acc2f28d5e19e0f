#include "policies/policy_settings.hpp"

#include <fmt/core.h>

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

std::string_view to_string(PolicyKind kind) {
  switch (kind) {
    case PolicyKind::wait:
      return "wait";
    case PolicyKind::go:
      return "go";
    case PolicyKind::random:
      return "random";
    case PolicyKind::oracle:
      return "oracle";
    case PolicyKind::learned:
      return "learned";
    case PolicyKind::adaptive:
      return "adaptive";
  }
  return "?";
}

const st::Schema<PolicySettings>& policy_settings() {
  static const st::Schema<PolicySettings> schema = [] {
    std::vector<st::Field<PolicySettings>> fields{st::choice(
        st::Info{
            .name = "policy", .option = "--policy", .description = "Policy deciding at each POI"},
        &PolicySettings::policy,
        {{"wait", PolicyKind::wait},
         {"go", PolicyKind::go},
         {"random", PolicyKind::random},
         {"oracle", PolicyKind::oracle},
         {"learned", PolicyKind::learned},
         {"adaptive", PolicyKind::adaptive}})};
    for (auto& f : st::nest(learner_settings(), &PolicySettings::learner))
      fields.push_back(std::move(f));
    return st::Schema<PolicySettings>{"policy", std::move(fields)};
  }();
  return schema;
}

}  // namespace staygo::policies
