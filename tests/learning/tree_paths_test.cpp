// The tree's fast paths (reused buffers, counting sort, integer sums for 0/1 targets with whole
// weights) must give the very tree of the general path.
#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "core/splitmix64.hpp"
#include "learning/regressor.hpp"

namespace staygo::learning {
namespace {

struct Data {
  Matrix x;
  Vector y;
  Vector w;
};

// Memory-shaped: POIs 1..50, a few hours, 0/1 targets, whole-number counts.
Data memory_shaped(std::uint64_t seed, int rows) {
  SplitMix64 rng(seed);
  Data d{Matrix(rows, 2), Vector(rows), Vector(rows)};
  for (int i = 0; i < rows; ++i) {
    d.x(i, 0) = 1 + static_cast<int>(rng.next_unit() * 50);
    d.x(i, 1) = 11 + static_cast<int>(rng.next_unit() * 3);
    d.y(i) = rng.next_unit() < 0.35 ? 1.0 : 0.0;
    d.w(i) = 1 + static_cast<int>(rng.next_unit() * 12);
  }
  return d;
}

TEST(TreePaths, RefittingOneObjectEqualsAFreshTree) {
  auto reused = *make_regressor("tree");
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const auto d = memory_shaped(seed, 20 + static_cast<int>(seed) * 7);
    auto fresh = *make_regressor("tree");
    ASSERT_TRUE(fresh->fit(d.x, d.y, &d.w));
    ASSERT_TRUE(reused->fit(d.x, d.y, &d.w));
    for (int poi = 1; poi <= 50; ++poi) {
      for (int hour = 10; hour <= 14; ++hour) {
        const double x[2] = {static_cast<double>(poi), static_cast<double>(hour)};
        EXPECT_EQ(fresh->predict_row(x), reused->predict_row(x)) << "seed " << seed;
      }
    }
  }
}

TEST(TreePaths, IntegerPathEqualsTheGeneralPath) {
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const auto d = memory_shaped(seed, 60);
    // Shifting the features by 0.5 leaves every split the same (thresholds shift too) but
    // forces the general sort; scaling the targets by 0.5 forces the general sums.
    Matrix shifted = d.x.array() + 0.5;
    const Vector halved = d.y * 0.5;
    auto fast = *make_regressor("tree");
    auto general_x = *make_regressor("tree");
    auto general_y = *make_regressor("tree");
    ASSERT_TRUE(fast->fit(d.x, d.y, &d.w));
    ASSERT_TRUE(general_x->fit(shifted, d.y, &d.w));
    ASSERT_TRUE(general_y->fit(d.x, halved, &d.w));
    for (int poi = 1; poi <= 50; ++poi) {
      for (int hour = 11; hour <= 13; ++hour) {
        const double x[2] = {static_cast<double>(poi), static_cast<double>(hour)};
        const double xs[2] = {poi + 0.5, hour + 0.5};
        EXPECT_EQ(fast->predict_row(x), general_x->predict_row(xs)) << "seed " << seed;
        EXPECT_DOUBLE_EQ(fast->predict_row(x) * 0.5, general_y->predict_row(x)) << "seed " << seed;
      }
    }
  }
}

// On 0/1 targets with whole weights and whole-number features the tree answers a point of its
// data with that point's mean (the fully grown tree's leaf value there) and builds the tree only
// for a point off the data: both must be the tree's answers. The cell means are computed here
// from the rows; the tree off the data is the general path's (features shifted by 0.5).
TEST(TreePaths, PointsOfTheDataGetTheirMeanAndOthersTheTree) {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    auto d = memory_shaped(seed + 100, 40 + static_cast<int>(seed) * 3);
    // Seeds 30..39: weights far above the table's total-weight bound, so the tree is built at
    // fit time, as before.
    if (seed >= 30) d.w *= 400;
    std::map<std::pair<int, int>, std::pair<double, double>> cells;  // (w y, w) per point
    for (Eigen::Index i = 0; i < d.x.rows(); ++i) {
      auto& c = cells[{static_cast<int>(d.x(i, 0)), static_cast<int>(d.x(i, 1))}];
      c.first += d.w(i) * d.y(i);
      c.second += d.w(i);
    }
    const Matrix shifted = d.x.array() + 0.5;
    auto tree = *make_regressor("tree");
    auto general = *make_regressor("tree");
    ASSERT_TRUE(tree->fit(d.x, d.y, &d.w));
    ASSERT_TRUE(general->fit(shifted, d.y, &d.w));
    // The data's points first (answered before any tree exists), then every point of the grid.
    for (const auto& [point, sums] : cells) {
      const double x[2] = {static_cast<double>(point.first), static_cast<double>(point.second)};
      EXPECT_EQ(tree->predict_row(x), sums.first / sums.second) << "seed " << seed;
    }
    for (int poi = 0; poi <= 52; ++poi) {
      for (int hour = 10; hour <= 14; ++hour) {
        const double x[2] = {static_cast<double>(poi), static_cast<double>(hour)};
        const double xs[2] = {poi + 0.5, hour + 0.5};
        EXPECT_EQ(tree->predict_row(x), general->predict_row(xs))
            << "seed " << seed << " at " << poi << ", " << hour;
      }
    }
    // Points near a whole number: float32 makes 3 + 1e-9 the point 3 (as the tree's walk does),
    // and 3.001 a point off the data.
    for (const double dx : {1e-9, 0.001, -0.001}) {
      const double x[2] = {d.x(0, 0) + dx, d.x(0, 1)};
      const double xs[2] = {d.x(0, 0) + dx + 0.5, d.x(0, 1) + 0.5};
      EXPECT_EQ(tree->predict_row(x), general->predict_row(xs)) << "seed " << seed << " dx " << dx;
    }
  }
}

// The four cells of an exclusive-or: every split of the root improves nothing, and the tree
// still separates them (sklearn's tree does), so each cell's prediction is its own 0 or 1.
TEST(TreePaths, AnExclusiveOrIsSplitToItsCells) {
  Matrix x(4, 2);
  x << 1, 1, 1, 2, 2, 1, 2, 2;
  const Vector y = (Vector(4) << 1, 0, 0, 1).finished();
  const Vector w = (Vector(4) << 3, 3, 3, 3).finished();
  auto tree = *make_regressor("tree");
  ASSERT_TRUE(tree->fit(x, y, &w));
  auto general = *make_regressor("tree");
  ASSERT_TRUE(general->fit(x.array() + 0.5, y, &w));
  for (int i = 0; i < 4; ++i) {
    const double p[2] = {x(i, 0), x(i, 1)};
    const double ps[2] = {x(i, 0) + 0.5, x(i, 1) + 0.5};
    EXPECT_EQ(tree->predict_row(p), y(i));
    EXPECT_EQ(general->predict_row(ps), y(i));
  }
}

}  // namespace
}  // namespace staygo::learning
