#include "policies/perceptron_policy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mission/plan.hpp"
#include "policies/policy_settings.hpp"

namespace staygo::policies {

std::string check(const PerceptronConfig& c) {
  // The declarations are the one check (policy_settings.cpp).
  auto ok = perceptron_settings().validate(c);
  return ok ? std::string() : ok.error().message;
}

PerceptronPolicy::PerceptronPolicy(PerceptronConfig config) : config_(config) {
  if (auto why = check(config_); !why.empty()) throw std::invalid_argument("perceptron: " + why);
}

void PerceptronPolicy::build(const mission::Plan& plan) {
  const int n = static_cast<int>(plan.poi_count());
  const auto h = static_cast<std::size_t>(config_.history);
  poi_x_m_.clear();
  poi_y_m_.clear();
  for (const auto& p : plan.pois) {
    poi_x_m_.push_back(p.x_m);
    poi_y_m_.push_back(p.y_m);
  }
  first_.assign(1, 0);
  neighbours_.clear();
  for (int i = 0; i < n; ++i) {
    neighbours_.push_back(i);
    for (int j = 0; j < n; ++j) {
      const auto a = plan.pois[static_cast<std::size_t>(i)];
      const auto b = plan.pois[static_cast<std::size_t>(j)];
      if (j != i && mission::distance_m(a, b) <= config_.neighbourhood_m) neighbours_.push_back(j);
    }
    first_.push_back(static_cast<int>(neighbours_.size()));
  }
  weights_.assign(neighbours_.size() * h, 1.0);
  history_.assign(static_cast<std::size_t>(n) * h, 0);
}

void PerceptronPolicy::begin_mission(const MissionContext& context) {
  if (context.plan == nullptr) throw std::logic_error("PerceptronPolicy: mission without a plan");
  const auto& pois = context.plan->pois;
  bool same = pois.size() == poi_x_m_.size();
  for (std::size_t i = 0; same && i < pois.size(); ++i)
    same = pois[i].x_m == poi_x_m_[i] && pois[i].y_m == poi_y_m_[i];
  // A new plan starts a new predictor: its POIs are other places.
  if (!same) build(*context.plan);
}

double PerceptronPolicy::output(int poi, double gain_s, double penalty_s) const {
  const int i = poi - 1;
  if (i < 0 || i + 1 >= static_cast<int>(first_.size())) return config_.bias_s;
  const auto h_count = static_cast<std::size_t>(config_.history);
  double y = config_.bias_s;
  for (int k = first_[static_cast<std::size_t>(i)]; k < first_[static_cast<std::size_t>(i) + 1];
       ++k) {
    const auto j = static_cast<std::size_t>(neighbours_[static_cast<std::size_t>(k)]);
    const std::int8_t* x = &history_[j * h_count];
    const double* w = &weights_[static_cast<std::size_t>(k) * h_count];
    for (std::size_t h = 0; h < h_count; ++h) {
      if (x[h] > 0) y += penalty_s * w[h];
      if (x[h] < 0) y -= gain_s * w[h];
    }
  }
  return y;
}

Decision PerceptronPolicy::decide(const VisitContext& visit) {
  return output(visit.poi, visit.gain_s, visit.penalty_s) > 0 ? Decision::wait : Decision::go;
}

MissionReport PerceptronPolicy::end_mission(const MissionOutcome& outcome) {
  const auto h_count = static_cast<std::size_t>(config_.history);
  const int n = static_cast<int>(first_.size()) - 1;
  // Train every visited POI's perceptron on the inputs it decided with.
  for (const VisitOutcome& v : outcome.visits) {
    const int i = v.poi - 1;
    if (i < 0 || i >= n) continue;
    const double y = output(v.poi, v.gain_s, v.penalty_s);
    const int t = v.event ? 1 : -1;
    const int predicted = y > 0 ? 1 : -1;
    if (predicted == t && std::abs(y) > config_.threshold_s) continue;
    for (int k = first_[static_cast<std::size_t>(i)]; k < first_[static_cast<std::size_t>(i) + 1];
         ++k) {
      const auto j = static_cast<std::size_t>(neighbours_[static_cast<std::size_t>(k)]);
      const std::int8_t* x = &history_[j * h_count];
      double* w = &weights_[static_cast<std::size_t>(k) * h_count];
      for (std::size_t h = 0; h < h_count; ++h) w[h] += config_.learning_rate * t * x[h];
    }
  }
  // Then the history: each visited POI's outcome becomes its latest slot.
  for (const VisitOutcome& v : outcome.visits) {
    const int j = v.poi - 1;
    if (j < 0 || j >= n) continue;
    std::int8_t* x = &history_[static_cast<std::size_t>(j) * h_count];
    std::copy_backward(x, x + h_count - 1, x + h_count);
    x[0] = v.event ? 1 : -1;
  }
  return {};
}

std::vector<int> PerceptronPolicy::neighbourhood(int poi) const {
  std::vector<int> out;
  const int i = poi - 1;
  if (i < 0 || i + 1 >= static_cast<int>(first_.size())) return out;
  for (int k = first_[static_cast<std::size_t>(i)]; k < first_[static_cast<std::size_t>(i) + 1];
       ++k)
    out.push_back(neighbours_[static_cast<std::size_t>(k)] + 1);
  return out;
}

double PerceptronPolicy::weight(int poi, int neighbour, int slot) const {
  const int i = poi - 1;
  if (i < 0 || i + 1 >= static_cast<int>(first_.size()) || slot < 1 || slot > config_.history)
    throw std::out_of_range("PerceptronPolicy::weight: no such POI or slot");
  for (int k = first_[static_cast<std::size_t>(i)]; k < first_[static_cast<std::size_t>(i) + 1];
       ++k)
    if (neighbours_[static_cast<std::size_t>(k)] == neighbour - 1)
      return weights_[static_cast<std::size_t>(k) * static_cast<std::size_t>(config_.history) +
                      static_cast<std::size_t>(slot - 1)];
  throw std::out_of_range("PerceptronPolicy::weight: not a neighbour");
}

int PerceptronPolicy::history(int poi, int slot) const {
  const int j = poi - 1;
  if (j < 0 ||
      static_cast<std::size_t>(j) * static_cast<std::size_t>(config_.history) >= history_.size() ||
      slot < 1 || slot > config_.history)
    throw std::out_of_range("PerceptronPolicy::history: no such POI or slot");
  return history_[static_cast<std::size_t>(j) * static_cast<std::size_t>(config_.history) +
                  static_cast<std::size_t>(slot - 1)];
}

}  // namespace staygo::policies

namespace staygo::policies {

const PolicyDescriptor& perceptron_descriptor() {
  static const PolicyDescriptor d{
      PolicyKind::perceptron,
      "perceptron",
      "P25's perceptron predictor: D = 75 m, H = 8",
      /*learns=*/true,
      /*benchmarked=*/true,
      [] { return settings::nest(perceptron_settings(), &PolicySettings::perceptron); },
      [](const PolicySettings& s, const PolicyEnvironment&) -> Expected<std::unique_ptr<Policy>> {
        if (auto ok = perceptron_settings().validate(s.perceptron); !ok) return ok.error();
        return std::unique_ptr<Policy>(std::make_unique<PerceptronPolicy>(s.perceptron));
      }};
  return d;
}

}  // namespace staygo::policies
