#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <numbers>
#include <numeric>

#include "core/splitmix64.hpp"

#include "learning/anomaly_detector.hpp"
#include "learning/isolation_forest.hpp"

namespace staygo::learning {
namespace {

TEST(AveragePathLength, ClosedForm) {
  EXPECT_EQ(average_path_length(0), 0.0);
  EXPECT_EQ(average_path_length(1), 0.0);
  EXPECT_EQ(average_path_length(2), 1.0);
  // c(n) = 2 (ln(n-1) + gamma) - 2 (n-1)/n.
  EXPECT_NEAR(average_path_length(3), 2 * (std::log(2.0) + 0.5772156649015329) - 4.0 / 3, 1e-15);
  EXPECT_NEAR(average_path_length(256), 2 * (std::log(255.0) + 0.5772156649015329) - 510.0 / 256,
              1e-13);
  // Harmonic-number version for moderate n: ln approximation within 1/(2(n-1)).
  double harmonic = 0;
  for (int k = 1; k <= 99; ++k) harmonic += 1.0 / k;
  EXPECT_NEAR(average_path_length(100), 2 * harmonic - 2 * 99.0 / 100, 2 * 1.0 / (2 * 99) + 1e-9);
}

TEST(Percentile, NumpyLinear) {
  EXPECT_DOUBLE_EQ(percentile_linear({3, 1, 2}, 50), 2.0);
  EXPECT_DOUBLE_EQ(percentile_linear({1, 2, 3, 4}, 50), 2.5);
  // 12 values, 1 %: index 0.11 between the two smallest.
  std::vector<double> v{10, 0, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110};
  EXPECT_NEAR(percentile_linear(v, 1), 0 + 0.11 * 10, 1e-12);
  EXPECT_DOUBLE_EQ(percentile_linear({5}, 1), 5.0);
  EXPECT_DOUBLE_EQ(percentile_linear(v, 100), 110.0);
}

Matrix column(const std::vector<double>& v) {
  Matrix m(static_cast<Eigen::Index>(v.size()), 1);
  for (std::size_t i = 0; i < v.size(); ++i) m(static_cast<Eigen::Index>(i), 0) = v[i];
  return m;
}

// A value beyond the training range follows the path of the training extreme on its side, so
// (as in sklearn) it is an outlier iff that extreme is the most isolated training point: here
// 110 is, 99 is not.
TEST(IsolationForest, ScoresInRangeAndObviousOutlier) {
  const std::vector<double> data{100, 99, 101, 99, 100, 101, 99, 100, 101, 100, 99, 110};
  IsolationForest f;
  ASSERT_TRUE(f.fit(column(data), 42));
  EXPECT_EQ(f.subsample_size(), 12);
  for (double x : {-1e6, 0.0, 50.0, 100.0, 150.0, 1e6}) {
    const double s = f.score_sample(std::span(&x, 1));
    EXPECT_LE(s, 0.0);
    EXPECT_GE(s, -1.0);
  }
  const double far = 1000, mid = 100, low = 0, top = 110;
  EXPECT_EQ(f.predict(std::span(&far, 1)), -1);
  EXPECT_EQ(f.score_sample(std::span(&far, 1)), f.score_sample(std::span(&top, 1)));
  EXPECT_EQ(f.predict(std::span(&mid, 1)), 1);
  EXPECT_EQ(f.predict(std::span(&low, 1)), 1);
  EXPECT_LT(f.score_sample(std::span(&far, 1)), f.score_sample(std::span(&mid, 1)));
  // Only ~1 % of the training data can lie below the offset: at most one of 12.
  int below = 0;
  for (double x : data) below += f.score_sample(std::span(&x, 1)) < f.offset();
  EXPECT_LE(below, 1);
}

// fit() sums each training row's path lengths while growing the trees (and walks only the rows
// outside a tree's subsample): its offset must be the percentile of the scores score_samples
// computes by walking every tree, exactly; both for psi = n and for a subsample (psi < n).
TEST(IsolationForest, OffsetIsThePercentileOfTheWalkedTrainingScores) {
  std::vector<double> data;
  for (int i = 0; i < 40; ++i) data.push_back(100 + (i * 37 % 23) + 0.25 * (i % 5));
  data.push_back(400);
  for (int max_samples : {256, 16}) {
    IsolationForest f({100, max_samples, 0.01});
    ASSERT_TRUE(f.fit(column(data), 99));
    EXPECT_EQ(f.subsample_size(), std::min<int>(max_samples, static_cast<int>(data.size())));
    const Vector walked = f.score_samples(column(data));
    const std::vector<double> scores(walked.data(), walked.data() + walked.size());
    EXPECT_EQ(f.offset(), percentile_linear(scores, 1.0)) << max_samples;
  }
}

TEST(IsolationForest, DeterministicBySeed) {
  const std::vector<double> data{1, 5, 2, 8, 3, 9, 4, 4, 7, 6};
  IsolationForest a, b, c;
  ASSERT_TRUE(a.fit(column(data), 7));
  ASSERT_TRUE(b.fit(column(data), 7));
  ASSERT_TRUE(c.fit(column(data), 8));
  const double x = 6.5;
  EXPECT_EQ(a.score_sample(std::span(&x, 1)), b.score_sample(std::span(&x, 1)));
  EXPECT_EQ(a.offset(), b.offset());
  EXPECT_NE(a.offset(), c.offset());
}

// The forest written out plainly, as the class documents it (each tree on a shuffled
// subsample, each node scanning and partitioning its rows): the reference for the class's
// one-feature path, which sorts the rows once instead. Returns the scores of `queries` and the
// offset.
std::pair<std::vector<double>, double> plain_forest(const std::vector<double>& values,
                                                    std::uint64_t seed,
                                                    const std::vector<double>& queries) {
  struct PlainNode {
    double threshold = 0;
    int left = -1, right = -1, samples = 0;
    bool leaf = true;
  };
  const int n = static_cast<int>(values.size());
  const int psi = std::min(256, n);
  const int max_depth = static_cast<int>(std::ceil(std::log2(std::max(psi, 2))));
  std::vector<float> x(values.begin(), values.end());
  SplitMix64 rng(seed);
  auto draw = [&](std::size_t bound) {
    return std::min(bound - 1,
                    static_cast<std::size_t>(rng.next_unit() * static_cast<double>(bound)));
  };
  std::vector<std::vector<PlainNode>> trees;
  std::vector<double> train(static_cast<std::size_t>(n), 0.0);
  for (int t = 0; t < 100; ++t) {
    std::vector<int> pool(static_cast<std::size_t>(n));
    std::iota(pool.begin(), pool.end(), 0);
    for (int k = 0; k < psi; ++k)
      std::swap(pool[static_cast<std::size_t>(k)],
                pool[static_cast<std::size_t>(k) + draw(static_cast<std::size_t>(n - k))]);
    std::vector<PlainNode> tree;
    // Depth first, left child first, as the class builds.
    struct Todo {
      int start, end, depth, parent;
      bool left;
    };
    std::vector<Todo> todo{{0, psi, 0, -1, false}};
    while (!todo.empty()) {
      const Todo task = todo.back();
      todo.pop_back();
      PlainNode node;
      node.samples = task.end - task.start;
      const int id = static_cast<int>(tree.size());
      int middle = -1;
      if (node.samples >= 2 && task.depth < max_depth) {
        (void)draw(1);
        float lo = x[static_cast<std::size_t>(pool[static_cast<std::size_t>(task.start)])], hi = lo;
        for (int k = task.start; k < task.end; ++k) {
          lo = std::min(lo, x[static_cast<std::size_t>(pool[static_cast<std::size_t>(k)])]);
          hi = std::max(hi, x[static_cast<std::size_t>(pool[static_cast<std::size_t>(k)])]);
        }
        if (!(hi <= lo + 1e-7f)) {
          double threshold = lo + rng.next_unit() * (static_cast<double>(hi) - lo);
          if (threshold == static_cast<double>(hi)) threshold = lo;
          middle = static_cast<int>(
              std::partition(
                  pool.begin() + task.start, pool.begin() + task.end,
                  [&](int row) { return x[static_cast<std::size_t>(row)] <= threshold; }) -
              pool.begin());
          node.leaf = false;
          node.threshold = threshold;
        }
      }
      tree.push_back(node);
      if (task.parent >= 0)
        (task.left ? tree[static_cast<std::size_t>(task.parent)].left
                   : tree[static_cast<std::size_t>(task.parent)].right) = id;
      if (!node.leaf) {
        todo.push_back({middle, task.end, task.depth + 1, id, false});
        todo.push_back({task.start, middle, task.depth + 1, id, true});
      } else {
        for (int k = task.start; k < task.end; ++k)
          train[static_cast<std::size_t>(pool[static_cast<std::size_t>(k)])] +=
              task.depth + average_path_length(node.samples);
      }
    }
    trees.push_back(std::move(tree));
  }
  const double scale = 100 * average_path_length(psi);
  // One row: c(1) = 0, and sklearn takes the ratio as 1 (score -0.5).
  const auto score = [&](double paths) {
    return -std::pow(2.0, -(scale != 0 ? paths / scale : 1.0));
  };
  std::vector<double> train_scores;
  for (double paths : train) train_scores.push_back(score(paths));
  std::vector<double> out;
  for (const double q : queries) {
    double paths = 0;
    for (const auto& tree : trees) {
      int at = 0, depth = 0;
      while (!tree[static_cast<std::size_t>(at)].leaf) {
        at = static_cast<float>(q) <= tree[static_cast<std::size_t>(at)].threshold
                 ? tree[static_cast<std::size_t>(at)].left
                 : tree[static_cast<std::size_t>(at)].right;
        ++depth;
      }
      paths += depth + average_path_length(tree[static_cast<std::size_t>(at)].samples);
    }
    out.push_back(score(paths));
  }
  return {out, percentile_linear(train_scores, 1.0)};
}

// With one feature and every row in every tree (n <= 256, as the reset2 detector's H days) the
// class grows its trees from one sort of the rows: the scores and the offset must be the plain
// forest's, to the bit, with ties, constant runs and tiny spreads among the values.
TEST(IsolationForest, OneFeatureTreesAreThePlainForests) {
  SplitMix64 data_rng(77);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 30;
    std::vector<double> values;
    for (int i = 0; i < n; ++i) {
      const double u = data_rng.next_unit();
      values.push_back(trial % 3 == 0   ? std::floor(u * 4)       // many ties
                       : trial % 3 == 1 ? 100 + 1e-6 * u          // within float rounding
                                        : 50 + 400 * u * u * u);  // skewed
    }
    std::vector<double> queries = values;
    for (double q : {-1e3, 0.0, 1.5, 100.0, 120.0, 1e4}) queries.push_back(q);
    const std::uint64_t seed = 1000 + static_cast<std::uint64_t>(trial);
    const auto [want, want_offset] = plain_forest(values, seed, queries);
    IsolationForest forest;
    ASSERT_TRUE(forest.fit(column(values), seed));
    EXPECT_EQ(forest.offset(), want_offset) << "trial " << trial;
    for (std::size_t q = 0; q < queries.size(); ++q)
      EXPECT_EQ(forest.score_sample(std::span(&queries[q], 1)), want[q])
          << "trial " << trial << " query " << queries[q];
  }
}

TEST(IsolationForest, ConstantDataIsolatesNothing) {
  IsolationForest f;
  ASSERT_TRUE(f.fit(column(std::vector<double>(12, 30.0)), 1));
  const double x = 1e9;
  // Every tree is a single leaf: path c(12) for every value, score -0.5 = offset.
  EXPECT_DOUBLE_EQ(f.score_sample(std::span(&x, 1)), -0.5);
  EXPECT_EQ(f.predict(std::span(&x, 1)), 1);
}

TEST(Reset1, HandComputedWindow) {
  AnomalyDetector d(ResetMethod::reset1, 3);
  // Days 0-2 fill the window [50, 20, 30]; from day 3 the max of the first 3 (50) is the bar.
  EXPECT_FALSE(d.observe(50, 0));
  EXPECT_FALSE(d.observe(20, 0));
  EXPECT_FALSE(d.observe(30, 0));
  EXPECT_FALSE(d.observe(50, 0));  // equal is not greater
  EXPECT_FALSE(d.observe(10, 0));
  EXPECT_EQ(d.window().size(), 5u);
  EXPECT_TRUE(d.observe(51, 0));
  ASSERT_EQ(d.window().size(), 1u);  // restarts with the reset day
  EXPECT_EQ(d.window()[0], 51);
  EXPECT_FALSE(d.observe(90, 0));  // window [51] < H: no check
  EXPECT_FALSE(d.observe(5, 0));   // [51, 90] < H
  EXPECT_TRUE(d.observe(91, 0));   // window [51, 90, 5]: 91 > 90
}

// A detector switched to another method or H behaves as one created so, or the switch is refused.
TEST(Detectors, ChangeMethodEqualsADetectorCreatedSoOrRefuses) {
  const std::vector<double> days{10, 20, 5, 20, 21, 3, 40};
  AnomalyDetector none(ResetMethod::none, std::nullopt);
  for (std::size_t k = 0; k < 2; ++k) none.observe(days[k], 0);
  // 2 days seen: a reset1 detector with H = 2 has not checked one yet.
  ASSERT_TRUE(none.change_method(ResetMethod::reset1, 2));
  AnomalyDetector direct(ResetMethod::reset1, 2);
  for (std::size_t k = 0; k < 2; ++k) direct.observe(days[k], 0);
  for (std::size_t k = 2; k < days.size(); ++k)
    EXPECT_EQ(none.observe(days[k], 0), direct.observe(days[k], 0)) << "day " << k;
  EXPECT_TRUE(std::equal(none.window().begin(), none.window().end(), direct.window().begin(),
                         direct.window().end()));
  // It fired on day 4 (21 > 20): nothing else can be made of it now.
  EXPECT_FALSE(none.change_method(ResetMethod::none, 2));
  // Three days seen: H = 2 would have checked the third.
  AnomalyDetector three(ResetMethod::none, std::nullopt);
  for (int k = 0; k < 3; ++k) three.observe(1, 0);
  EXPECT_FALSE(three.change_method(ResetMethod::reset2, 2));
  EXPECT_EQ(three.method(), ResetMethod::none);  // refused: unchanged
  EXPECT_TRUE(three.change_method(ResetMethod::reset2, 3));
  EXPECT_EQ(three.method(), ResetMethod::reset2);
}

TEST(Reset1, FiresAgainstTheFirstHDaysOnly) {
  AnomalyDetector d(ResetMethod::reset1, 2);
  EXPECT_FALSE(d.observe(10, 0));
  EXPECT_FALSE(d.observe(20, 0));
  EXPECT_FALSE(d.observe(5, 0));
  EXPECT_FALSE(d.observe(20, 0));
  EXPECT_TRUE(d.observe(21, 0));  // > max(10, 20)
}

TEST(Detectors, NoneAndInfiniteNeverFire) {
  AnomalyDetector none(ResetMethod::none, 2);
  AnomalyDetector infinite(ResetMethod::reset1, std::nullopt);
  for (int day = 0; day < 50; ++day) {
    EXPECT_FALSE(none.observe(day * day, 0));
    EXPECT_FALSE(infinite.observe(day * day, 0));
  }
}

TEST(Reset2, SpikeAfterCalmDaysIsAnOutlier) {
  AnomalyDetector d(ResetMethod::reset2, 12);
  // The window's highest day (45) is its most isolated one, so a spike is an outlier.
  const std::vector<double> calm{40, 41, 40, 39, 40, 41, 39, 40, 41, 40, 39, 45};
  for (double p : calm) EXPECT_FALSE(d.observe(p, 3));
  EXPECT_FALSE(d.observe(40, 4));  // a typical day
  EXPECT_TRUE(d.observe(400, 5));
  EXPECT_EQ(d.window().size(), 1u);
}

TEST(Reset2, ConstantWindowNeverFires) {
  AnomalyDetector d(ResetMethod::reset2, 4);
  for (int k = 0; k < 4; ++k) d.observe(0, 1);
  EXPECT_FALSE(d.observe(1000, 2));
}

TEST(Detectors, ParseResetMethod) {
  EXPECT_EQ(*parse_reset_method("reset2"), ResetMethod::reset2);
  EXPECT_EQ(to_string(*parse_reset_method("none")), "none");
  EXPECT_FALSE(parse_reset_method("reset3"));
}

}  // namespace
}  // namespace staygo::learning
