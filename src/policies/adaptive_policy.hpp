#pragma once
// The adaptive policy (issue 10; maths in src/policies/README.md): learns between missions AND
// during a mission, from the result of every POI it leaves behind.
//
// Model, in short:
//  - every (poi, hour) cell is of one of two classes, low or high, with learned levels
//    mu_low < mu_high (the means of two Beta posteriors, learned by online EM from every result
//    weighed by its cell's class posterior, with old evidence discounted);
//  - each cell keeps its own class filter (a two-state hidden Markov model across missions: the
//    class may swap between missions with a small probability, which is how old evidence fades);
//  - a cell's class posterior pools its own evidence with its neighbours along the plan at the
//    same hour (a two-state hidden Markov chain over POIs, exact forward-backward), and during a
//    mission today's results join that chain's forward message for the POIs ahead;
//  - during a mission a second hidden chain over the visits says whether the world has changed
//    (a change swaps the cell's class): not, locally (a few POIs in a row) or globally; it is
//    filtered after every result (observe) and moves p̂ of the POIs ahead within the same mission;
//  - decisions minimise the posterior expected cost: go iff go_pays(E[p | everything known]);
//  - after the mission the change chain is smoothed; every visited POI's cells are swapped with
//    their smoothed change probability; a smoothed probability above a threshold declares a
//    change (MissionReport::memory_reset, the `reset` column and the store's history).
//
// Nothing here allocates after the first begin_mission of a plan; decide() and observe() are
// O(1) amortised (a cell column is pooled once per mission and hour, on first use).
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "policies/policy.hpp"

namespace staygo::policies {

struct AdaptiveConfig {
  // Probability that a cell's class swaps between two missions (the cell's own forgetting).
  double cell_switch = 0.015;
  // s: prior probability that two consecutive POIs of the plan, at the same hour, differ in class.
  double neighbour_switch = 0.05;
  // Prior probability that the world changed at the first POI of a mission.
  double change_hazard_mission = 0.004;
  // Prior probability that a change starts at a POI, given none at the POI before.
  double change_hazard_visit = 0.0005;
  // Probability that the POI after a changed one has changed too.
  double change_persistence = 0.98;
  // A local change (a few POIs in a row, as a column of `moving`): the probability that one
  // starts at a POI, and that the POI after a locally changed one has changed too.
  double local_change_hazard = 0.001;
  double local_change_persistence = 0.7;
  // A mission declares a change when the smoothed P(changed) reaches this at some POI.
  double declare_threshold = 0.99;
  // λ: the levels' evidence weighs λ^k after k more missions.
  double level_discount = 0.97;
  // Beta priors of the two levels: mean and strength (pseudo-visits).
  double low_prior_mean = 0.2;
  double high_prior_mean = 0.7;
  double level_prior_count = 2;
  // Strength (pseudo-missions) of the mission hazard's Beta prior, whose mean is
  // change_hazard_mission: the hazard is learned from the changes seen at missions' starts.
  double change_prior_count = 20;

  bool operator==(const AdaptiveConfig&) const = default;
};

class AdaptivePolicy final : public Policy {
 public:
  explicit AdaptivePolicy(AdaptiveConfig config = {});

  std::string name() const override { return "adaptive"; }
  void begin_mission(const MissionContext& context) override;
  Decision decide(const VisitContext& visit) override;
  void observe(const VisitOutcome& visit) override;
  MissionReport end_mission(const MissionOutcome& outcome) override;
  // All it has learned is in the object.
  std::unique_ptr<Policy> clone() const override { return std::make_unique<AdaptivePolicy>(*this); }

  const AdaptiveConfig& config() const { return config_; }
  // p̂(poi, hour) as the next decision would see it (the change chain's current belief
  // included); NaN before the first mission.
  double estimate(int poi, int hour) const;
  // The class posterior P(high) of a cell from the past missions alone.
  double high_class_probability(int poi, int hour) const;
  // P(the world changed at the next POI | the results seen so far in this mission).
  double change_probability() const;
  // The probability decide() acts on: estimate() blended with the guard's reference estimate
  // (each cell's own recent frequency), weighed by how well each predicted the results so far
  // (src/policies/README.md, model item 8).
  double decision_probability(int poi, int hour) const;
  // The guard's log-odds of the model's estimate against the reference (within +-2).
  double guard_log_odds() const { return guard_log_odds_; }
  double low_level() const { return mu_low_; }
  double high_level() const { return mu_high_; }
  bool change_declared() const { return declared_; }
  int poi_count() const { return poi_count_; }

 private:
  std::size_t cell(int poi, int hour) const {
    return static_cast<std::size_t>(poi - 1) * 24 + static_cast<std::size_t>(hour);
  }
  bool in_plan(int poi, int hour) const {
    return poi >= 1 && poi <= poi_count_ && hour >= 0 && hour < 24;
  }
  void pool_hour(int hour) const;  // fills class_high_ for one hour, once per mission
  // A cell's own evidence (log-odds high vs low) as of this mission.
  double own_log_odds(std::size_t c) const;
  void set_levels();
  // P(high) of a cell with today's results of the POIs before it included.
  double class_today(int poi, int hour) const;
  // The change chain's prior for the next visit.
  double change_prior() const;
  // p̂ with and without a change at a cell.
  std::array<double, 2> predictions(int poi, int hour) const;

  AdaptiveConfig config_;
  int poi_count_ = 0;
  bool begun_ = false;
  // Each cell's own class filter: log-odds of high, as of mission seen_[c] (-1: never seen).
  std::vector<double> log_odds_;
  std::vector<int> seen_;
  int mission_ = 0;                // missions begun
  std::array<double, 64> keep_{};  // (1 - 2 cell_switch)^k
  // The levels' discounted sufficient statistics: events and visits weighed by class.
  double high_events_ = 0, high_visits_ = 0, low_events_ = 0, low_visits_ = 0;
  double mu_low_ = 0;
  double mu_high_ = 0;
  // Pooled P(high) per cell for this mission, computed per hour on first use.
  mutable std::vector<double> class_high_;
  mutable std::array<bool, 24> pooled_{};
  // Per cell, from pool_hour: its own emission P(high) (normalised), the forward message
  // P(high | POIs 1..i) and the backward message (normalised) at the cell's hour.
  mutable std::vector<double> emission_;
  mutable std::vector<double> forward_;
  mutable std::vector<double> backward_;
  // Today's results along the plan: the forward message at the last observed cell with today's
  // results of the POIs before it (at the same hour) included.
  double today_forward_ = 0.5;
  int today_poi_ = -1;
  int today_hour_ = -1;
  // The change chain of this mission: P(unchanged, local change, global change) at a visit.
  using ChangeState = std::array<double, 3>;
  ChangeState predict_change(const ChangeState& filtered) const;
  ChangeState first_change_prior() const;
  // The chain's prior for the next visit: the mission's first, or carried from the last result.
  ChangeState next_change_state() const;
  ChangeState change_filtered_{};  // at the last observed POI, given the results so far
  int observed_ = 0;
  std::vector<VisitOutcome> today_;
  std::vector<ChangeState> change_after_;  // per visit, after its result
  // Per visit, the result's likelihood if the cell is as the history says and if it swapped.
  std::vector<std::array<double, 2>> change_likelihood_;
  std::vector<double> smoothed_;  // scratch of end_mission: P(changed at visit k | today)
  bool declared_ = false;
  // The guard (model item 8): each cell's discounted results (events, visits), and the
  // log-odds of the model's estimate against the reference, from their predictions so far.
  double reference(int poi, int hour) const;
  std::vector<double> freq_events_;
  std::vector<double> freq_visits_;
  double guard_log_odds_ = 0;
  // The mission hazard's evidence: changes at a mission's first POI (smoothed) and missions.
  double change_starts_ = 0;
  double change_missions_ = 0;
};

}  // namespace staygo::policies
