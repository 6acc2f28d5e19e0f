#include <fmt/format.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "core/splitmix64.hpp"
#include "learning/experience_memory.hpp"
#include "learning/regressor.hpp"

namespace staygo::learning {
namespace {

std::unique_ptr<Regressor> make(const char* name) {
  auto r = make_regressor(name);
  return std::move(*r);
}

double at(const Regressor& r, double a, double b) {
  const std::array<double, 2> x{a, b};
  return r.predict_row(x);
}

TEST(Registry, KnowsTheThreeNames) {
  for (const auto& name : regressor_names()) {
    auto r = make_regressor(name);
    ASSERT_TRUE(r);
    EXPECT_EQ((*r)->name(), name);
    EXPECT_FALSE((*r)->fitted());
  }
  EXPECT_FALSE(make_regressor("forest"));
}

TEST(Regressor, RejectsBadInputAndPredictBeforeFit) {
  auto r = make("linear");
  EXPECT_THROW(at(*r, 1, 2), std::logic_error);
  EXPECT_FALSE(r->fit(Matrix(0, 2), Vector(0)));
  EXPECT_FALSE(r->fit(Matrix::Ones(3, 2), Vector::Ones(2)));
  Matrix x = Matrix::Ones(2, 2);
  x(0, 0) = NAN;
  EXPECT_FALSE(r->fit(x, Vector::Ones(2)));
  const Vector negative = -Vector::Ones(2);
  EXPECT_FALSE(r->fit(Matrix::Ones(2, 2), Vector::Ones(2), &negative));
  const Vector zero = Vector::Zero(2);
  EXPECT_FALSE(r->fit(Matrix::Ones(2, 2), Vector::Ones(2), &zero));
  EXPECT_FALSE(r->fitted());
}

TEST(Linear, RecoversAnExactPlane) {
  Matrix x(6, 2);
  x << 1, 8, 2, 8, 3, 9, 4, 9, 7, 10, 9, 8;
  const Vector y = (1.0 + 2.0 * x.col(0).array() - 3.0 * x.col(1).array()).matrix();
  auto r = make("linear");
  ASSERT_TRUE(r->fit(x, y));
  EXPECT_NEAR(at(*r, 0, 0), 1.0, 1e-9);
  EXPECT_NEAR(at(*r, 5, 11), 1 + 10 - 33, 1e-9);
}

// Closed-form simple regression slope and intercept of y on one column.
std::pair<double, double> simple_fit(const Vector& xs, const Vector& y) {
  const double mx = xs.mean(), my = y.mean();
  const double slope =
      ((xs.array() - mx) * (y.array() - my)).sum() / (xs.array() - mx).square().sum();
  return {slope, my - slope * mx};
}

TEST(Linear, ConstantFeatureGetsZeroWeight) {
  Matrix x(5, 2);
  x << 1, 10, 2, 10, 3, 10, 5, 10, 8, 10;  // one hour only
  Vector y(5);
  y << 0, 1, 0, 1, 1;
  auto r = make("linear");
  ASSERT_TRUE(r->fit(x, y));
  const auto [slope, intercept] = simple_fit(x.col(0), y);
  EXPECT_NEAR(at(*r, 4, 10), intercept + 4 * slope, 1e-12);
  EXPECT_NEAR(at(*r, 4, 3), at(*r, 4, 10), 1e-12);  // the hour has coefficient 0
}

TEST(Linear, CollinearFeaturesGetTheMinimumNormAnswer) {
  // hour = poi + 5 exactly, whole-number means: the coefficients are equal and add up to the
  // simple-regression slope.
  Matrix x(6, 2);
  x << 1, 6, 2, 7, 3, 8, 1, 6, 2, 7, 3, 8;
  Vector y(6);
  y << 0, 1, 1, 0, 0, 1;
  auto r = make("linear");
  ASSERT_TRUE(r->fit(x, y));
  const auto [slope, intercept] = simple_fit(x.col(0), y);
  const double c0 = at(*r, 1, 0) - at(*r, 0, 0);
  const double c1 = at(*r, 0, 1) - at(*r, 0, 0);
  EXPECT_NEAR(c0, c1, 1e-12);
  EXPECT_NEAR(c0 + c1, slope, 1e-12);
  EXPECT_NEAR(at(*r, 2, 7), intercept + 2 * slope, 1e-12);
}

TEST(Linear, SingleSamplePredictsItsTarget) {
  auto r = make("linear");
  ASSERT_TRUE(r->fit(Matrix::Constant(1, 2, 3.0), Vector::Constant(1, 0.25)));
  EXPECT_DOUBLE_EQ(at(*r, 40, 2), 0.25);
}

TEST(Tree, SplitsAtTheMidpointAndAveragesLeaves) {
  Matrix x(8, 2);
  x << 1, 8, 2, 8, 3, 8, 4, 8, 6, 8, 7, 8, 8, 8, 9, 8;
  Vector y(8);
  y << 0, 0, 0, 0, 1, 1, 1, 1;
  auto r = make("tree");
  ASSERT_TRUE(r->fit(x, y));
  EXPECT_EQ(at(*r, 4.99, 8), 0);
  EXPECT_EQ(at(*r, 5.01, 8), 1);
  EXPECT_EQ(at(*r, 5.0, 8), 0);  // threshold (4 + 6) / 2, left is <=
  // Identical features, different targets: one leaf with the mean.
  Matrix same = Matrix::Constant(4, 2, 2.0);
  Vector ys(4);
  ys << 0, 1, 1, 1;
  ASSERT_TRUE(r->fit(same, ys));
  EXPECT_EQ(at(*r, -100, 100), 0.75);
}

TEST(Tree, GrowsUntilLeavesArePure) {
  // XOR-like data needs depth 2; every training point is reproduced.
  Matrix x(4, 2);
  x << 1, 1, 1, 2, 2, 1, 2, 2;
  Vector y(4);
  y << 0, 1, 1, 0;
  auto r = make("tree");
  ASSERT_TRUE(r->fit(x, y));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(at(*r, x(i, 0), x(i, 1)), y[i]);
}

TEST(Tree, TieBetweenFeaturesTakesTheFirstColumn) {
  Matrix x(2, 2);
  x << 1, 1, 2, 2;
  Vector y(2);
  y << 0, 1;
  auto r = make("tree");
  ASSERT_TRUE(r->fit(x, y));
  EXPECT_EQ(at(*r, 1, 2), 0);  // split on column 0 at 1.5; column 1 would say 1
  EXPECT_EQ(at(*r, 2, 1), 1);
}

TEST(Bayes, ApproachesOlsOnNoiselessData) {
  Matrix x(40, 2);
  Vector y(40);
  for (int i = 0; i < 40; ++i) {
    x(i, 0) = 1 + i % 10;
    x(i, 1) = 8 + i % 3;
    y[i] = 0.5 + 0.03 * x(i, 0) - 0.1 * x(i, 1);
  }
  auto r = make("bayes");
  ASSERT_TRUE(r->fit(x, y));
  EXPECT_NEAR(at(*r, 5, 9), 0.5 + 0.15 - 0.9, 1e-6);
}

TEST(Bayes, ConstantTargetAndSingleSample) {
  Matrix x(3, 2);
  x << 1, 8, 2, 9, 3, 8;
  auto r = make("bayes");
  ASSERT_TRUE(r->fit(x, Vector::Constant(3, 1.0)));
  EXPECT_NEAR(at(*r, 10, 20), 1.0, 1e-12);
  ASSERT_TRUE(r->fit(Matrix::Constant(1, 2, 4.0), Vector::Constant(1, 0.0)));
  EXPECT_NEAR(at(*r, 1, 1), 0.0, 1e-12);
}

// Memory-shaped data: the aggregated, weighted fit equals the fit on the repeated rows. The
// first difference found, in words (nullopt: none): a value, so that both the GoogleTest loop and
// the rapidcheck property (which must see a failure to shrink it: RC_ASSERT, not ASSERT_*)
// report it their own way.
std::optional<std::string> aggregation_failure(std::uint64_t seed, std::optional<int> h,
                                               int missions) {
  SplitMix64 rng(seed);
  ExperienceMemory m(h);
  const int first_hour = static_cast<int>(rng.next() % 20);
  for (int mission = 0; mission < missions; ++mission) {
    std::vector<Observation> obs;
    for (int poi = 1; poi <= 50; ++poi) {
      const int hour = first_hour + (poi > 25 ? 1 : 0) + static_cast<int>(rng.next() % 2);
      const double p = (poi > 20 && poi <= 45) ? 0.6 : 0.1;
      obs.push_back({poi, hour, rng.next_unit() < p});
    }
    m.record_mission(obs);
  }
  const ContextFilter f{IntRange{1, 50}, {first_hour, first_hour + 1, first_hour + 2}};
  const auto agg = m.training_set(f);
  const auto rows = m.training_rows(f);
  for (const auto& name : regressor_names()) {
    auto a = make(name.c_str());
    auto b = make(name.c_str());
    if (auto fit = a->fit(agg.features, agg.targets, &agg.weights); !fit)
      return fmt::format("{}: the weighted fit failed: {}", name, fit.error().message);
    if (auto fit = b->fit(rows.features, rows.targets); !fit)
      return fmt::format("{}: the fit on the rows failed: {}", name, fit.error().message);
    for (int poi = 1; poi <= 50; ++poi) {
      for (int hour = first_hour - 1; hour <= first_hour + 3; ++hour) {
        const double pa = at(*a, poi, hour), pb = at(*b, poi, hour);
        // The tree: sums of 0/1 targets and whole weights are exact, the same tree bit for bit.
        const bool same =
            name == "tree" ? pa == pb : std::abs(pa - pb) <= 1e-9 * std::max(1.0, std::abs(pb));
        if (!same)
          return fmt::format(
              "{} seed {} H {} missions {}: at POI {} hour {} weighted {} != rows {}", name, seed,
              h ? std::to_string(*h) : "inf", missions, poi, hour, pa, pb);
      }
    }
  }
  return std::nullopt;
}

TEST(Aggregation, WeightedUniqueRowsEqualRepeatedRows) {
  for (std::uint64_t seed = 0; seed < 20; ++seed)
    EXPECT_EQ(aggregation_failure(seed, seed % 2 ? std::optional<int>(12) : std::nullopt,
                                  static_cast<int>(1 + 2 * seed)),
              std::nullopt);
}

RC_GTEST_PROP(Aggregation, HoldsForRandomCampaigns, ()) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const int missions = *rc::gen::inRange(1, 30);
  const int h = *rc::gen::inRange(1, 25);
  const auto failure = aggregation_failure(seed, h, missions);
  if (failure) RC_LOG() << *failure << "\n";
  RC_ASSERT(!failure.has_value());
}

// predict_grid (the tree's one descent, the others' default loop) gives at every grid point the
// number predict_row gives there, on random memory-shaped data, with grid values inside and
// outside the training range, unsorted and repeated.
TEST(Regressor, GridPredictionEqualsPointPredictions) {
  for (const char* name : {"tree", "linear", "bayes"}) {
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      SplitMix64 rng(seed);
      const int n = 20 + static_cast<int>(seed) * 15;
      Matrix x(n, 2);
      Vector y(n);
      for (int i = 0; i < n; ++i) {
        x(i, 0) = 1 + static_cast<double>(rng.next() % 30);
        x(i, 1) = 6 + static_cast<double>(rng.next() % 4);
        y[i] = rng.next_unit() < (x(i, 0) > 15 ? 0.7 : 0.2) ? 1.0 : 0.0;
      }
      auto r = make(name);
      ASSERT_TRUE(r->fit(x, y));
      // NaN goes right at every node (float32(NaN) <= t is false), as do_predict_row sends it.
      const double nan = std::numeric_limits<double>::quiet_NaN();
      const double inf = std::numeric_limits<double>::infinity();
      const std::vector<double> first{30, 1, nan, 2.5, 17, 16, 16, 0, -inf, 40, 15.5, 9, inf};
      const std::vector<double> second{9, 6, 7.5, nan, 5, 12, inf, 8, -inf};
      std::vector<double> grid(first.size() * second.size(), -1);
      r->predict_grid(first, second, grid);
      for (std::size_t i = 0; i < first.size(); ++i)
        for (std::size_t j = 0; j < second.size(); ++j)
          // The same number (NaN for NaN: linear and bayes pass a NaN feature through).
          EXPECT_PRED2(
              [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); },
              grid[i * second.size() + j], at(*r, first[i], second[j]))
              << name << " seed " << seed << " at " << first[i] << "," << second[j];
    }
  }
  auto tree = make("tree");
  std::vector<double> none;
  EXPECT_THROW(tree->predict_grid(none, none, none), std::logic_error);  // before fit
}

}  // namespace
}  // namespace staygo::learning
