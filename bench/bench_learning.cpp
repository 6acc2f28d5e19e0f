// Learning engine speed (paper-setup §5): fit and predict of the three estimators on memory-shaped
// data of 100, 1000 and 10 000 entries, the tree on real-valued targets, the Isolation Forest fit,
// and a whole 31-day learned campaign. scripts/bench_sklearn.py times scikit-learn on the same
// data (same generator).
//
// Memory-shaped data, entry i of seed s: SplitMix64(s); poi = 1 + next() % 50,
// hour = 8 + next() % 2, event iff next_unit() < p, p = 0.6 for POIs 21-45 and 0.1 otherwise.
#include <benchmark/benchmark.h>

#include <array>
#include <vector>

#include "core/splitmix64.hpp"
#include "learning/experience_memory.hpp"
#include "learning/isolation_forest.hpp"
#include "learning/regressor.hpp"
#include "mission/plan.hpp"
#include "policies/learned_policy.hpp"

namespace {

using namespace staygo;
using namespace staygo::learning;

constexpr std::uint64_t kSeed = 2024;

double p_of(int poi) { return poi >= 21 && poi <= 45 ? 0.6 : 0.1; }

TrainingSet memory_rows(int n) {
  SplitMix64 rng(kSeed);
  TrainingSet t{Matrix(n, 2), Vector(n), Vector::Ones(n)};
  for (int i = 0; i < n; ++i) {
    const int poi = 1 + static_cast<int>(rng.next() % 50);
    const int hour = 8 + static_cast<int>(rng.next() % 2);
    t.features(i, 0) = poi;
    t.features(i, 1) = hour;
    t.targets[i] = rng.next_unit() < p_of(poi) ? 1.0 : 0.0;
  }
  return t;
}

// The same entries as the memory hands them to the policy: unique rows with counts.
TrainingSet memory_aggregated(int n) {
  const TrainingSet raw = memory_rows(n);
  ExperienceMemory m(std::nullopt);
  std::vector<Observation> obs;
  for (int i = 0; i < n; ++i)
    obs.push_back({static_cast<int>(raw.features(i, 0)), static_cast<int>(raw.features(i, 1)),
                   raw.targets[i] > 0});
  m.record_mission(obs);
  return m.training_set({IntRange{1, 50}, {8, 9}});
}

Matrix grid() {
  Matrix q(100, 2);
  for (int poi = 1; poi <= 50; ++poi)
    for (int h = 0; h < 2; ++h) {
      q((poi - 1) * 2 + h, 0) = poi;
      q((poi - 1) * 2 + h, 1) = 8 + h;
    }
  return q;
}

// Each fit is followed by one prediction at a point off the data (POI 0), so that the tree is
// built as scikit-learn's fit builds it: on the memory's data our tree answers the data's own
// points from a table of their means and builds itself only when asked elsewhere
// (src/learning/decision_tree.cpp).
constexpr std::array<double, 2> kOffTheData{0, 8};

void fit_raw(benchmark::State& state, const char* name) {
  const TrainingSet t = memory_rows(static_cast<int>(state.range(0)));
  auto r = std::move(*make_regressor(name));
  for (auto _ : state) {
    auto ok = r->fit(t.features, t.targets);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(r->predict_row(kOffTheData));
  }
}

void fit_aggregated(benchmark::State& state, const char* name) {
  const TrainingSet t = memory_aggregated(static_cast<int>(state.range(0)));
  auto r = std::move(*make_regressor(name));
  for (auto _ : state) {
    auto ok = r->fit(t.features, t.targets, &t.weights);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(r->predict_row(kOffTheData));
  }
  state.counters["rows"] = static_cast<double>(t.rows());
}

void predict_grid(benchmark::State& state, const char* name) {
  const TrainingSet t = memory_rows(static_cast<int>(state.range(0)));
  auto r = std::move(*make_regressor(name));
  (void)r->fit(t.features, t.targets);
  const Matrix q = grid();
  for (auto _ : state) benchmark::DoNotOptimize(r->predict(q));
}

// The learned policy's p̂ table (every POI 1-50 at hours 8 and 9): Regressor::predict_grid, one
// descent of the tree for the whole grid, against one predict_row per point (/0).
void predict_table(benchmark::State& state, const char* name) {
  const TrainingSet t = memory_aggregated(static_cast<int>(state.range(0)));
  auto r = std::move(*make_regressor(name));
  (void)r->fit(t.features, t.targets, &t.weights);
  std::vector<double> pois;
  for (int poi = 1; poi <= 50; ++poi) pois.push_back(poi);
  const std::vector<double> hours{8, 9};
  std::vector<double> table(pois.size() * hours.size());
  const bool per_point = state.range(1) == 0;
  for (auto _ : state) {
    if (per_point) {
      for (std::size_t i = 0; i < pois.size(); ++i)
        for (std::size_t j = 0; j < hours.size(); ++j)
          table[i * hours.size() + j] = r->predict_row(std::array<double, 2>{pois[i], hours[j]});
    } else {
      r->predict_grid(pois, hours, table);
    }
    benchmark::DoNotOptimize(table.data());
  }
}
BENCHMARK_CAPTURE(predict_table, tree, "tree")->ArgsProduct({{100, 1000}, {0, 1}});

// A learned campaign's memory traffic: 31 missions of 50 visits recorded with H = 12.
void memory_record(benchmark::State& state) {
  std::vector<Observation> mission;
  SplitMix64 rng(kSeed);
  for (int poi = 1; poi <= 50; ++poi) mission.push_back({poi, 8 + poi / 30, rng.next_unit() < 0.3});
  for (auto _ : state) {
    ExperienceMemory m(12);
    for (int day = 0; day < 31; ++day) m.record_mission(mission);
    benchmark::DoNotOptimize(m.size());
  }
}
BENCHMARK(memory_record);

// The tree's general path (real-valued targets, so no integer sums): the memory rows with each
// target replaced by its POI's probability plus a little noise.
void fit_tree_real_targets(benchmark::State& state) {
  TrainingSet t = memory_rows(static_cast<int>(state.range(0)));
  SplitMix64 rng(kSeed + 1);
  for (int i = 0; i < t.rows(); ++i)
    t.targets[i] = p_of(static_cast<int>(t.features(i, 0))) + 0.01 * rng.next_unit();
  auto r = std::move(*make_regressor("tree"));
  for (auto _ : state) {
    auto ok = r->fit(t.features, t.targets);
    benchmark::DoNotOptimize(ok);
  }
}

BENCHMARK_CAPTURE(fit_raw, linear, "linear")->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(fit_raw, tree, "tree")->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(fit_raw, bayes, "bayes")->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(fit_aggregated, linear, "linear")->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(fit_aggregated, tree, "tree")->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(fit_aggregated, bayes, "bayes")->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(predict_grid, linear, "linear")->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(predict_grid, tree, "tree")->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(predict_grid, bayes, "bayes")->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK(fit_tree_real_targets)->Arg(100)->Arg(1000)->Arg(10000);

// reset2's daily check: a forest on the window's last H = 12 penalties (and larger windows).
void iforest_fit(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  SplitMix64 rng(kSeed);
  Matrix x(n, 1);
  for (int i = 0; i < n; ++i) x(i, 0) = 100 + 50 * rng.next_unit();
  IsolationForest forest;
  for (auto _ : state) {
    auto ok = forest.fit(x, 7);
    benchmark::DoNotOptimize(ok);
  }
}
BENCHMARK(iforest_fit)->Arg(12)->Arg(100)->Arg(1000);

// A whole learned campaign: 31 missions of 50 POIs (31 fits + 1550 decisions), tree, H = 12,
// reset1; events drawn from the paper's stable-world probabilities (hours 8-9).
void campaign(benchmark::State& state, learning::RegressorKind regressor) {
  mission::Plan plan;
  for (int k = 0; k < 50; ++k) plan.pois.push_back({50.0 * k, 0});
  for (auto _ : state) {
    auto owned = std::move(*policies::LearnedPolicy::make({.regressor = regressor}));
    policies::LearnedPolicy& policy = *owned;
    SplitMix64 rng(kSeed);
    std::vector<policies::VisitOutcome> visits(50);
    for (int day = 0; day < 31; ++day) {
      const double start = 8 * 3600.0 + 1500;
      policy.begin_mission({&plan, day, 0, start, 10});
      double penalty = 0;
      for (int poi = 1; poi <= 50; ++poi) {
        const double clock = start + 40.0 * poi;
        const int hour = static_cast<int>(clock / 3600);
        const bool event = rng.next_unit() < p_of(poi);
        const auto d = policy.decide({poi, clock, hour, 10, 17});
        penalty += d == policies::Decision::go ? (event ? 17 : 0) : (event ? 0 : 10);
        visits[static_cast<std::size_t>(poi - 1)] = {poi, hour, clock, d, event, 10, 17};
      }
      benchmark::DoNotOptimize(policy.end_mission({day, start, 2000, penalty, visits}));
    }
  }
}
BENCHMARK_CAPTURE(campaign, tree, learning::RegressorKind::tree)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(campaign, linear, learning::RegressorKind::linear)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(campaign, bayes, learning::RegressorKind::bayes)->Unit(benchmark::kMicrosecond);

}  // namespace
