#pragma once
// The perceptron predictor of P25 ("Using Machine Learning to Take Stay-or-Go Decisions in
// Data-driven Drone Missions", Polychronis, Pournaropoulos, Antonopoulos, Lalis, MobiQuitous
// 2025), with the training rule of the perceptron branch predictor (Jiménez and Lin, HPCA 2001),
// which P25 does not publish.
//
// One perceptron per POI i. Its inputs are the outcomes x_{j,h} in {-1 no event, +1 event} at
// every POI j of the neighbourhood N_i (the POIs within D metres of i, i included) in the H
// most recent missions that visited j (h = 1 the latest; a slot with no mission yet is 0).
// Its output is
//     y_i = B + sum_{j in N_i} sum_{h=1..H} x_{j,h} * q(x_{j,h}) * w_{i,j,h},
// with the cost weight q(-1) = the gain of going (procT), q(+1) = penaltyT(i), learned weights
// w starting at 1, and a bias B toward staying; the drone stays iff y_i > 0. With every w = 1,
// y is the cost-weighted vote of the neighbourhood's history.
//
// Training, after each mission for every visited POI i with outcome t in {-1, +1}: if the
// prediction's sign (stay = +1) differs from t or |y_i| <= theta, then w += eta * t * x for
// every input of perceptron i. The history then takes the mission's outcomes.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "policies/policy.hpp"

namespace staygo::policies {

struct PerceptronConfig {
  double neighbourhood_m = 75;  // D: on the paper's 50 m grid, the POI and its 8 neighbours
  int history = 8;              // H: missions remembered per POI
  double threshold_s = 200;     // theta: train also when |y| <= theta (seconds, as y)
  double learning_rate = 0.1;   // eta: the weight step
  double bias_s = 0.001;        // B: P25's bias toward staying (seconds, as y)
};

// Why a PerceptronConfig is invalid, or an empty string.
std::string check(const PerceptronConfig& config);

class PerceptronPolicy final : public Policy {
 public:
  // An invalid config (check() non-empty) is a broken invariant: std::invalid_argument.
  explicit PerceptronPolicy(PerceptronConfig config = {});

  std::string name() const override { return "perceptron"; }
  void begin_mission(const MissionContext& context) override;
  Decision decide(const VisitContext& visit) override;
  MissionReport end_mission(const MissionOutcome& outcome) override;
  // All it has learned (weights, history, the plan) is in the object.
  std::unique_ptr<Policy> clone() const override {
    return std::make_unique<PerceptronPolicy>(*this);
  }

  const PerceptronConfig& config() const { return config_; }
  // The output y_i for a visit of POI `poi` (1-based) with these costs, from the current
  // weights and history: the value decide() compares with 0.
  double output(int poi, double gain_s, double penalty_s) const;
  // POI i's neighbourhood (1-based POIs, i first, then in plan order).
  std::vector<int> neighbourhood(int poi) const;
  // Perceptron i's weight for neighbour j (1-based POIs, j in N_i) and history slot h (1..H).
  double weight(int poi, int neighbour, int slot) const;
  // POI j's remembered outcome in slot h (1 = latest mission that visited it): -1, +1, or 0.
  int history(int poi, int slot) const;

 private:
  void build(const mission::Plan& plan);

  PerceptronConfig config_;
  std::vector<double> poi_x_m_, poi_y_m_;  // the plan the neighbourhoods were built for
  // N_i for i = 0..n-1 as 0-based POIs: neighbours_[first_[i] .. first_[i + 1]).
  std::vector<int> first_;
  std::vector<int> neighbours_;
  // Weights: perceptron i, neighbour k (index into its N_i), slot h: (first_[i] + k) * H + h.
  std::vector<double> weights_;
  // History: POI j, slot h (0 = latest): j * H + h.
  std::vector<std::int8_t> history_;
};

}  // namespace staygo::policies
