#include "policies/learned_policy.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/splitmix64.hpp"
#include "core/text.hpp"
#include "mission/plan.hpp"

namespace staygo::policies {

Expected<std::optional<int>> parse_memory(std::string_view text) {
  LearnerSettings s;
  if (auto ok = learner_settings().set(s, "memory", settings::Value(std::string(text))); !ok)
    return ok.error();
  return s.memory;
}

namespace {
double clip01(double p) { return std::clamp(p, 0.0, 1.0); }
}  // namespace

Expected<std::unique_ptr<LearnedPolicy>> LearnedPolicy::make(const LearnerSettings& settings) {
  if (auto ok = learner_settings().validate(settings); !ok) return ok.error();
  return std::unique_ptr<LearnedPolicy>(new LearnedPolicy(settings));
}

LearnedPolicy::LearnedPolicy(const LearnerSettings& settings)
    : config_(settings),
      memory_(config_.memory),
      detector_(config_.reset, config_.memory),
      regressor_(learning::make_regressor(config_.regressor)) {}

std::string LearnedPolicy::name() const {
  return fmt::format("learned-{}-H{}-{}", learning::to_string(config_.regressor),
                     config_.memory ? std::to_string(*config_.memory) : std::string("inf"),
                     learning::to_string(config_.reset));
}

Expected<std::unique_ptr<LearnedPolicy>> LearnedPolicy::fork(
    const LearnerSettings& settings) const {
  LearnerSettings same_but_memory = settings;
  same_but_memory.memory = config_.memory;
  same_but_memory.reset = config_.reset;
  if (!(same_but_memory == config_))
    return Error{ErrorCode::invalid_input,
                 "fork: only the memory H and the reset method may differ"};
  auto made = make(settings);
  if (!made) return made.error();
  LearnedPolicy& child = **made;
  child.memory_ = memory_;
  child.detector_ = detector_;
  if (auto ok = child.memory_.change_limit(settings.memory); !ok)
    return ok.error().prefixed("fork");
  if (auto ok = child.detector_.change_method(settings.reset, settings.memory); !ok)
    return ok.error().prefixed("fork");
  return made;
}

std::uint64_t LearnedPolicy::detector_seed(std::uint64_t seed, std::uint64_t stream, int day) {
  SplitMix64 a(seed ^ 0x1F0BE57ULL);
  SplitMix64 b(a.next() ^ stream);
  SplitMix64 c(b.next() ^ static_cast<std::uint64_t>(day));
  return c.next();
}

void LearnedPolicy::begin_mission(const MissionContext& context) {
  if (context.plan == nullptr) throw std::logic_error("LearnedPolicy: mission without a plan");
  stream_ = context.stream;
  poi_count_ = static_cast<int>(context.plan->poi_count());
  hours_ = learning::context_hours(context.start_clock_s, config_.op_time_s);
  observations_.clear();
  observations_.reserve(static_cast<std::size_t>(poi_count_));

  const learning::ContextFilter filter{IntRange{1, std::max(1, poi_count_)}, hours_};
  const learning::TrainingSet data = memory_.training_set(filter);
  has_model_ = poi_count_ > 0 && data.rows() > 0;
  if (!has_model_) return;
  if (auto fitted = regressor_->fit(data.features, data.targets, &data.weights); !fitted)
    throw std::logic_error("LearnedPolicy: " + fitted.error().message);
}

// p̂ is asked of the fitted model when a visit needs it (one tree walk per visit), not
// tabulated for the whole context before the mission: a mission visits each POI once.
double LearnedPolicy::estimate(int poi, int hour) const {
  if (!has_model_) return std::numeric_limits<double>::quiet_NaN();
  const std::array<double, 2> x{static_cast<double>(poi), static_cast<double>(hour)};
  return clip01(regressor_->predict_row(x));
}

Decision LearnedPolicy::decide(const VisitContext& visit) {
  if (!has_model_) return Decision::wait;
  return go_pays(estimate(visit.poi, visit.hour), visit.gain_s, visit.penalty_s) ? Decision::go
                                                                                 : Decision::wait;
}

MissionReport LearnedPolicy::end_mission(const MissionOutcome& outcome) {
  observations_.clear();
  for (const VisitOutcome& v : outcome.visits) observations_.push_back({v.poi, v.hour, v.event});
  memory_.record_mission(observations_);
  const bool anomaly =
      detector_.observe(outcome.daily_penalty_s, detector_seed(config_.seed, stream_, outcome.day));
  if (anomaly) memory_.reset_to_last_mission();
  return MissionReport{anomaly};
}

}  // namespace staygo::policies

namespace staygo::policies {

const PolicyDescriptor& learned_descriptor() {
  static const PolicyDescriptor d{
      PolicyKind::learned,
      "learned",
      "the paper's learned policy: tree, H = 12, reset1",
      /*learns=*/true,
      /*benchmarked=*/true,
      [] { return settings::nest(learner_settings(), &PolicySettings::learner); },
      [](const PolicySettings& s, const PolicyEnvironment&) -> Expected<std::unique_ptr<Policy>> {
        auto made = LearnedPolicy::make(s.learner);
        if (!made) return made.error();
        return std::unique_ptr<Policy>(std::move(*made));
      }};
  return d;
}

}  // namespace staygo::policies
