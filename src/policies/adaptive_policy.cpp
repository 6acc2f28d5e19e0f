#include "policies/adaptive_policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mission/plan.hpp"
#include "policies/policy_settings.hpp"

namespace staygo::policies {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMinLevel = 1e-3;

// The guard (src/policies/README.md, model item 8), fixed parts of the model: the log-odds
// between the model's estimate and the reference are kept within +-2 (each keeps at least
// 12 % of the weight) and start at 0; the reference weighs a cell's results 11/12 per newer
// result (about the learned policy's memory of 12) and shrinks to the model's history estimate
// with the strength of 2 results.
constexpr double kGuardCap = 2.0;
constexpr double kGuardStart = 0.0;
constexpr double kGuardDiscount = 11.0 / 12.0;
constexpr double kGuardPrior = 2.0;
constexpr double kGuardClamp = 0.01;

double logistic(double log_odds) {
  const double l = std::clamp(log_odds, -50.0, 50.0);
  return 1.0 / (1.0 + std::exp(-l));
}

}  // namespace

AdaptivePolicy::AdaptivePolicy(AdaptiveConfig config) : config_(config) {
  // The declarations are the one check (policy_settings.cpp).
  if (auto ok = check(config_); !ok)
    throw std::invalid_argument("AdaptivePolicy: " + ok.error().message);
  double keep = 1;
  for (double& k : keep_) {
    k = keep;
    keep *= 1 - 2 * config_.cell_switch;
  }
  set_levels();
}

// The levels' posterior means: Beta priors plus the discounted class-weighted counts.
void AdaptivePolicy::set_levels() {
  const double a = config_.level_prior_count;
  double high = std::clamp((a * config_.high_prior_mean + high_events_) / (a + high_visits_),
                           kMinLevel, 1 - kMinLevel);
  double low = std::clamp((a * config_.low_prior_mean + low_events_) / (a + low_visits_), kMinLevel,
                          1 - kMinLevel);
  if (low > high) std::swap(low, high);
  // Equal levels carry no class information; a hair apart keeps the log ratios finite.
  if (high - low < 1e-6) high = std::min(1 - kMinLevel, low + 1e-6);
  mu_low_ = low;
  mu_high_ = high;
}

// The cell's filter, carried forward over the missions since it was last updated: each may
// swap the class with probability cell_switch, which pulls P(high) toward 1/2 by (1 - 2q)^k.
double AdaptivePolicy::own_log_odds(std::size_t c) const {
  const int since = seen_[c];
  if (since < 0) return 0;
  const int k = mission_ - since;
  if (k <= 0) return log_odds_[c];
  const double keep = k < static_cast<int>(keep_.size()) ? keep_[static_cast<std::size_t>(k)]
                                                         : std::pow(1 - 2 * config_.cell_switch, k);
  const double p = 0.5 + (logistic(log_odds_[c]) - 0.5) * keep;
  return std::log(p / (1 - p));
}

// Forward-backward over the plan's POIs at one hour: the classes form a two-state Markov chain
// (switch probability s between consecutive POIs); each cell emits its own evidence.
void AdaptivePolicy::pool_hour(int hour) const {
  pooled_[static_cast<std::size_t>(hour)] = true;
  const double s = config_.neighbour_switch;
  double f = 0.5;  // forward P(high | evidence of POIs 1..i)
  for (int poi = 1; poi <= poi_count_; ++poi) {
    const std::size_t c = cell(poi, hour);
    const double emit_high = logistic(own_log_odds(c));
    emission_[c] = emit_high;
    const double prior_high = poi == 1 ? 0.5 : (1 - s) * f + s * (1 - f);
    const double h = prior_high * emit_high;
    f = h / (h + (1 - prior_high) * (1 - emit_high));
    forward_[c] = f;
  }
  double b = 0.5;  // backward P(evidence of POIs i+1..N | high), normalised against low
  for (int poi = poi_count_; poi >= 1; --poi) {
    const std::size_t c = cell(poi, hour);
    const double emit_high = emission_[c];
    const double fw = forward_[c];
    backward_[c] = b;
    const double h = fw * b;
    class_high_[c] = h / (h + (1 - fw) * (1 - b));
    // The message to POI - 1: sum over this POI's class of transition x emission x backward.
    const double to_high = (1 - s) * emit_high * b + s * (1 - emit_high) * (1 - b);
    const double to_low = s * emit_high * b + (1 - s) * (1 - emit_high) * (1 - b);
    b = to_high / (to_high + to_low);
  }
}

double AdaptivePolicy::class_today(int poi, int hour) const {
  const double history = high_class_probability(poi, hour);
  if (today_poi_ != poi - 1 || today_hour_ != hour || !in_plan(poi, hour)) return history;
  // The chain's message from the POI just observed, which carries today's results.
  const double s = config_.neighbour_switch;
  const std::size_t c = cell(poi, hour);
  const double prior = (1 - s) * today_forward_ + s * (1 - today_forward_);
  const double h = prior * emission_[c] * backward_[c];
  return h / (h + (1 - prior) * (1 - emission_[c]) * (1 - backward_[c]));
}

double AdaptivePolicy::high_class_probability(int poi, int hour) const {
  if (!begun_ || !in_plan(poi, hour)) return 0.5;
  if (!pooled_[static_cast<std::size_t>(hour)]) pool_hour(hour);
  return class_high_[cell(poi, hour)];
}

std::array<double, 2> AdaptivePolicy::predictions(int poi, int hour) const {
  const double high = class_today(poi, hour);
  return {high * mu_high_ + (1 - high) * mu_low_, (1 - high) * mu_high_ + high * mu_low_};
}

AdaptivePolicy::ChangeState AdaptivePolicy::first_change_prior() const {
  // The mission hazard is learned: the mean of its Beta posterior, from the smoothed global
  // changes at the first POI of every past mission (src/policies/README.md, model item 5).
  const double global =
      (config_.change_prior_count * config_.change_hazard_mission + change_starts_) /
      (config_.change_prior_count + change_missions_);
  const double local = config_.local_change_hazard * (1 - global);
  return {1 - global - local, local, global};
}

AdaptivePolicy::ChangeState AdaptivePolicy::predict_change(const ChangeState& filtered) const {
  const double local =
      config_.local_change_persistence * filtered[1] + config_.local_change_hazard * filtered[0];
  const double global =
      config_.change_persistence * filtered[2] + config_.change_hazard_visit * filtered[0];
  return {1 - local - global, local, global};
}

AdaptivePolicy::ChangeState AdaptivePolicy::next_change_state() const {
  return observed_ == 0 ? first_change_prior() : predict_change(change_filtered_);
}

double AdaptivePolicy::change_prior() const {
  const ChangeState next = next_change_state();
  return next[1] + next[2];
}

double AdaptivePolicy::change_probability() const { return change_prior(); }

double AdaptivePolicy::estimate(int poi, int hour) const {
  if (!begun_) return kNaN;
  const auto p = predictions(poi, hour);
  const double changed = change_prior();
  return (1 - changed) * p[0] + changed * p[1];
}

double AdaptivePolicy::reference(int poi, int hour) const {
  const double high = high_class_probability(poi, hour);
  const double prior = high * mu_high_ + (1 - high) * mu_low_;
  if (!in_plan(poi, hour)) return prior;
  const std::size_t c = cell(poi, hour);
  return (freq_events_[c] + kGuardPrior * prior) / (freq_visits_[c] + kGuardPrior);
}

double AdaptivePolicy::decision_probability(int poi, int hour) const {
  const double model = estimate(poi, hour);
  if (!begun_) return model;
  const double w = logistic(guard_log_odds_);
  return w * model + (1 - w) * reference(poi, hour);
}

void AdaptivePolicy::begin_mission(const MissionContext& context) {
  if (context.plan == nullptr) throw std::logic_error("AdaptivePolicy: mission without a plan");
  const int n = static_cast<int>(context.plan->poi_count());
  if (n != poi_count_ || !begun_) {
    // A new plan (or the first mission): no experience carries over.
    poi_count_ = n;
    const auto cells = static_cast<std::size_t>(n) * 24;
    log_odds_.assign(cells, 0);
    seen_.assign(cells, -1);
    class_high_.assign(cells, 0.5);
    emission_.assign(cells, 0.5);
    forward_.assign(cells, 0.5);
    backward_.assign(cells, 0.5);
    today_.assign(static_cast<std::size_t>(n), VisitOutcome{});
    change_after_.assign(static_cast<std::size_t>(n), ChangeState{});
    change_likelihood_.assign(static_cast<std::size_t>(n), {});
    smoothed_.assign(static_cast<std::size_t>(n), 0);
    freq_events_.assign(cells, 0);
    freq_visits_.assign(cells, 0);
    guard_log_odds_ = kGuardStart;
    high_events_ = high_visits_ = low_events_ = low_visits_ = 0;
    change_starts_ = change_missions_ = 0;
    mission_ = 0;
    set_levels();
  }
  begun_ = true;
  pooled_.fill(false);
  change_filtered_ = {1, 0, 0};
  observed_ = 0;
  declared_ = false;
  today_forward_ = 0.5;
  today_poi_ = today_hour_ = -1;
}

Decision AdaptivePolicy::decide(const VisitContext& visit) {
  if (!begun_) return Decision::wait;
  return go_pays(decision_probability(visit.poi, visit.hour), visit.gain_s, visit.penalty_s)
             ? Decision::go
             : Decision::wait;
}

void AdaptivePolicy::observe(const VisitOutcome& visit) {
  if (!begun_ || observed_ >= poi_count_) return;
  {
    // The guard's evidence: how each estimate predicted this result, before either learns it.
    const auto clamped = [](double q) { return std::clamp(q, kGuardClamp, 1 - kGuardClamp); };
    const double model = clamped(estimate(visit.poi, visit.hour));
    const double ref = clamped(reference(visit.poi, visit.hour));
    const double ratio = visit.event ? model / ref : (1 - model) / (1 - ref);
    guard_log_odds_ = std::clamp(guard_log_odds_ + std::log(ratio), -kGuardCap, kGuardCap);
  }
  const ChangeState prior = next_change_state();
  const auto p = predictions(visit.poi, visit.hour);
  const double same = visit.event ? p[0] : 1 - p[0];
  const double swapped = visit.event ? p[1] : 1 - p[1];
  ChangeState after{prior[0] * same, prior[1] * swapped, prior[2] * swapped};
  const double total = after[0] + after[1] + after[2];
  for (double& a : after) a /= total;
  const double posterior = after[1] + after[2];
  const auto k = static_cast<std::size_t>(observed_);
  today_[k] = visit;
  change_after_[k] = after;
  change_likelihood_[k] = {same, swapped};
  change_filtered_ = after;
  ++observed_;
  // Today's result joins the class chain's forward message for the POIs ahead at this hour.
  if (in_plan(visit.poi, visit.hour)) {
    const std::size_t c = cell(visit.poi, visit.hour);
    double f = forward_[c];
    if (today_poi_ == visit.poi - 1 && today_hour_ == visit.hour) {
      const double s = config_.neighbour_switch;
      const double prior = (1 - s) * today_forward_ + s * (1 - today_forward_);
      const double h = prior * emission_[c];
      f = h / (h + (1 - prior) * (1 - emission_[c]));
    }
    // The result is evidence about the cell's class as the history knows it: under a change
    // (probability `posterior`) it speaks for the other class.
    const double if_high = visit.event ? mu_high_ : 1 - mu_high_;
    const double if_low = visit.event ? mu_low_ : 1 - mu_low_;
    const double h = f * ((1 - posterior) * if_high + posterior * if_low);
    today_forward_ = h / (h + (1 - f) * ((1 - posterior) * if_low + posterior * if_high));
    today_poi_ = visit.poi;
    today_hour_ = visit.hour;
  } else {
    today_poi_ = today_hour_ = -1;
  }
}

MissionReport AdaptivePolicy::end_mission(const MissionOutcome& /*outcome*/) {
  if (!begun_) return {};
  const auto visited = static_cast<std::size_t>(observed_);
  if (visited > 0) {
    // Smoothed P(changed at visit k | all of today's results): the backward pass of the change
    // chain (states unchanged, local, global; transitions as predict_change).
    const double alpha = config_.change_persistence;
    const double q = config_.change_hazard_visit;
    const double alpha_local = config_.local_change_persistence;
    const double q_local = config_.local_change_hazard;
    ChangeState backward{1, 1, 1};  // P(results after k | state at k), normalised
    double global_start = 0;
    for (std::size_t k = visited; k-- > 0;) {
      const ChangeState& f = change_after_[k];
      const double n = f[0] * backward[0], l = f[1] * backward[1], g = f[2] * backward[2];
      smoothed_[k] = (l + g) / (n + l + g);
      if (k == 0) global_start = g / (n + l + g);
      const auto& like = change_likelihood_[k];
      const double next_same = like[0] * backward[0];
      const double next_local = like[1] * backward[1];
      const double next_global = like[1] * backward[2];
      const ChangeState to{(1 - q - q_local) * next_same + q_local * next_local + q * next_global,
                           (1 - alpha_local) * next_same + alpha_local * next_local,
                           (1 - alpha) * next_same + alpha * next_global};
      const double norm = to[0] + to[1] + to[2];
      backward = {to[0] / norm, to[1] / norm, to[2] / norm};
    }
    for (std::size_t k = 0; k < visited; ++k)
      if (smoothed_[k] >= config_.declare_threshold) declared_ = true;
    change_starts_ += global_start;
    change_missions_ += 1;
  }
  // The levels learn from today's results, each weighed by its cell's posterior class (online
  // EM): the class prior of the cell at the visit (pooled, swapped with the smoothed change
  // probability), times the result's likelihood.
  const double keep = config_.level_discount;
  high_events_ *= keep;
  high_visits_ *= keep;
  low_events_ *= keep;
  low_visits_ *= keep;
  for (std::size_t k = 0; k < visited; ++k) {
    const VisitOutcome& v = today_[k];
    if (!in_plan(v.poi, v.hour)) continue;
    const double pooled = high_class_probability(v.poi, v.hour);
    const double prior = (1 - smoothed_[k]) * pooled + smoothed_[k] * (1 - pooled);
    const double high = prior * (v.event ? mu_high_ : 1 - mu_high_);
    const double low = (1 - prior) * (v.event ? mu_low_ : 1 - mu_low_);
    const double r = high / (high + low);
    high_visits_ += r;
    low_visits_ += 1 - r;
    if (v.event) {
      high_events_ += r;
      low_events_ += 1 - r;
    }
  }
  // Each visited POI's cell filters: carried to today, swapped with the smoothed change
  // probability (at every hour of the POI: a change concerns the place), then today's result.
  const double log_event = std::log(mu_high_ / mu_low_);
  const double log_none = std::log((1 - mu_high_) / (1 - mu_low_));
  for (std::size_t k = 0; k < visited; ++k) {
    const VisitOutcome& v = today_[k];
    if (!in_plan(v.poi, v.hour)) continue;
    for (int hour = 0; hour < 24; ++hour) {
      const std::size_t c = cell(v.poi, hour);
      if (seen_[c] < 0 && hour != v.hour) continue;
      const double own = logistic(own_log_odds(c));
      const double swapped = (1 - smoothed_[k]) * own + smoothed_[k] * (1 - own);
      log_odds_[c] = std::clamp(std::log(swapped / (1 - swapped)), -50.0, 50.0);
      seen_[c] = mission_;
    }
    const std::size_t c = cell(v.poi, v.hour);
    log_odds_[c] += v.event ? log_event : log_none;
    freq_events_[c] = kGuardDiscount * freq_events_[c] + (v.event ? 1 : 0);
    freq_visits_[c] = kGuardDiscount * freq_visits_[c] + 1;
  }
  ++mission_;
  set_levels();
  observed_ = 0;
  change_filtered_ = {1, 0, 0};
  return MissionReport{declared_};
}

}  // namespace staygo::policies

namespace staygo::policies {

const PolicyDescriptor& adaptive_descriptor() {
  static const PolicyDescriptor d{
      PolicyKind::adaptive,
      "adaptive",
      "learns during the mission, detects change (issue 10)",
      /*learns=*/true,
      /*benchmarked=*/true,
      [] { return settings::nest(adaptive_settings(), &PolicySettings::adaptive); },
      [](const PolicySettings& s, const PolicyEnvironment&) -> Expected<std::unique_ptr<Policy>> {
        if (auto ok = check(s.adaptive); !ok) return ok.error();
        return std::unique_ptr<Policy>(std::make_unique<AdaptivePolicy>(s.adaptive));
      }};
  return d;
}

}  // namespace staygo::policies
