#include "learning/isolation_forest.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "core/splitmix64.hpp"
#include "learning/tree_threshold.hpp"

namespace staygo::learning {

namespace {

// Uniform integer in [0, bound).
std::size_t draw_index(SplitMix64& rng, std::size_t bound) {
  return std::min(bound - 1,
                  static_cast<std::size_t>(rng.next_unit() * static_cast<double>(bound)));
}

// A uniform threshold in [lo, hi), as sklearn draws it (hi itself, by rounding, becomes lo).
double draw_threshold(SplitMix64& rng, float lo, float hi) {
  const double threshold = static_cast<double>(lo) +
                           rng.next_unit() * (static_cast<double>(hi) - static_cast<double>(lo));
  return threshold == static_cast<double>(hi) ? lo : threshold;
}
}  // namespace

double average_path_length(double n) {
  if (n <= 1) return 0.0;
  if (n == 2) return 1.0;
  return 2.0 * (std::log(n - 1.0) + std::numbers::egamma) - 2.0 * (n - 1.0) / n;
}

double percentile_linear(std::vector<double> values, double q_percent) {
  if (values.empty()) throw std::logic_error("percentile of no values");
  std::sort(values.begin(), values.end());
  const double q = q_percent / 100.0;
  const auto n = static_cast<double>(values.size());
  // numpy's virtual index for method "linear" (alpha = beta = 1).
  const double index = std::clamp(n * q + (1.0 + q * (1.0 - 1.0 - 1.0)) - 1.0, 0.0, n - 1.0);
  const double below = std::floor(index);
  const double t = index - below;
  const double a = values[static_cast<std::size_t>(below)];
  const double b = values[std::min(values.size() - 1, static_cast<std::size_t>(below) + 1)];
  // numpy's _lerp: exact at both ends.
  return t >= 0.5 ? b - (b - a) * (1.0 - t) : a + (b - a) * t;
}

IsolationForest::IsolationForest(IsolationForestOptions options) : options_(options) {
  if (options_.n_estimators < 1 || options_.max_samples < 1 || !(options_.contamination > 0) ||
      options_.contamination > 0.5)
    throw std::logic_error("IsolationForest: bad options");
}

Status IsolationForest::fit(const Matrix& samples, std::uint64_t seed) {
  nodes_.clear();
  roots_.clear();
  const int n = static_cast<int>(samples.rows());
  const int d = static_cast<int>(samples.cols());
  if (n < 1 || d < 1) return Error{ErrorCode::invalid_input, "isolation forest: no samples"};
  if (!samples.allFinite())
    return Error{ErrorCode::invalid_input, "isolation forest: a sample is not a finite number"};
  features_ = d;
  psi_ = std::min(options_.max_samples, n);
  const int max_depth = static_cast<int>(std::ceil(std::log2(std::max(psi_, 2))));
  // c(k) for every node size a tree can have: one log per size, not per node.
  path_rest_.resize(static_cast<std::size_t>(psi_) + 1);
  for (int k = 0; k <= psi_; ++k) path_rest_[static_cast<std::size_t>(k)] = average_path_length(k);
  path_psi_ = average_path_length(psi_);

  xf_.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(d));
  const auto at = [&](int row, int f) -> float& {
    return xf_[static_cast<std::size_t>(row) * static_cast<std::size_t>(d) +
               static_cast<std::size_t>(f)];
  };
  for (int i = 0; i < n; ++i)
    for (int f = 0; f < d; ++f) at(i, f) = static_cast<float>(samples(i, f));

  SplitMix64 rng(seed);
  // Each training row's summed path length over the trees, in tree order (as score_sample
  // sums it). A row of a tree's subsample ends in the leaf that holds it when the tree is
  // grown (the build and score_sample send a row the same way: float(x) <= threshold), so its
  // path is added there; only rows outside the subsample (n > max_samples) walk the tree.
  train_depths_.assign(static_cast<std::size_t>(n), 0.0);
  // A tree of psi rows has at most 2 psi - 1 nodes.
  nodes_.reserve(static_cast<std::size_t>(options_.n_estimators) *
                 (2 * static_cast<std::size_t>(psi_) - 1));
  roots_.reserve(static_cast<std::size_t>(options_.n_estimators));
  if (d == 1 && psi_ == n) {
    grow_one_feature_trees(rng, max_depth);
  } else {
    grow_trees(rng, max_depth);
  }

  std::vector<double> scores(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    scores[static_cast<std::size_t>(i)] =
        score_of_paths(train_depths_[static_cast<std::size_t>(i)]);
  offset_ = percentile_linear(std::move(scores), 100.0 * options_.contamination);
  return Ok{};
}

// One tree over the positions [0, rows), depth first with the left child first: split(task,
// node) is called for a node that may split and returns where its rows part (setting
// node.feature and node.threshold), or -1 for a leaf; row(k) is the training row at position k,
// whose path is added where its leaf is grown.
template <class Split, class Row>
void IsolationForest::grow_tree(int rows, int max_depth, Split split, Row row) {
  roots_.push_back(static_cast<int>(nodes_.size()));
  stack_.push_back({0, rows, 0, -1, false});
  while (!stack_.empty()) {
    const Task task = stack_.back();
    stack_.pop_back();
    Node node;
    node.samples = task.end - task.start;
    node.path_rest = path_rest_[static_cast<std::size_t>(node.samples)];
    const int split_at = node.samples >= 2 && task.depth < max_depth ? split(task, node) : -1;
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(node);
    if (task.parent >= 0) {
      Node& parent = nodes_[static_cast<std::size_t>(task.parent)];
      (task.is_left ? parent.left : parent.right) = id;
    }
    if (node.feature >= 0) {
      stack_.push_back({split_at, task.end, task.depth + 1, id, false});
      stack_.push_back({task.start, split_at, task.depth + 1, id, true});
    } else {
      const double path = task.depth + node.path_rest;
      for (int k = task.start; k < task.end; ++k)
        train_depths_[static_cast<std::size_t>(row(k))] += path;
    }
  }
}

// The general growth: each tree on its own subsample, each node scanning and partitioning its
// rows.
void IsolationForest::grow_trees(SplitMix64& rng, int max_depth) {
  const int n = static_cast<int>(train_depths_.size());
  const int d = features_;
  const auto at = [&](int row, int f) -> float& {
    return xf_[static_cast<std::size_t>(row) * static_cast<std::size_t>(d) +
               static_cast<std::size_t>(f)];
  };
  const auto split = [&](const Task& task, Node& node) {
    candidates_.resize(static_cast<std::size_t>(d));
    std::iota(candidates_.begin(), candidates_.end(), 0);
    while (!candidates_.empty()) {
      const std::size_t pick = draw_index(rng, candidates_.size());
      const int f = candidates_[pick];
      float lo = at(pool_[static_cast<std::size_t>(task.start)], f);
      float hi = lo;
      for (int k = task.start; k < task.end; ++k) {
        lo = std::min(lo, at(pool_[static_cast<std::size_t>(k)], f));
        hi = std::max(hi, at(pool_[static_cast<std::size_t>(k)], f));
      }
      if (hi <= lo + kFeatureThreshold) {  // constant in this node: try another feature
        candidates_.erase(candidates_.begin() + static_cast<std::ptrdiff_t>(pick));
        continue;
      }
      const double threshold = draw_threshold(rng, lo, hi);
      auto* middle = std::partition(pool_.data() + task.start, pool_.data() + task.end,
                                    [&](int row) { return at(row, f) <= threshold; });
      node.feature = f;
      node.threshold = threshold;
      return static_cast<int>(middle - pool_.data());
    }
    return -1;
  };
  const auto pooled = [&](int k) { return pool_[static_cast<std::size_t>(k)]; };
  pool_.resize(static_cast<std::size_t>(n));
  in_subsample_.resize(static_cast<std::size_t>(n));
  for (int t = 0; t < options_.n_estimators; ++t) {
    // Subsample without replacement: a partial Fisher-Yates shuffle.
    std::iota(pool_.begin(), pool_.end(), 0);
    for (int k = 0; k < psi_; ++k) {
      const auto j = static_cast<std::size_t>(k) + draw_index(rng, static_cast<std::size_t>(n - k));
      std::swap(pool_[static_cast<std::size_t>(k)], pool_[j]);
    }
    const int root = static_cast<int>(nodes_.size());
    grow_tree(psi_, max_depth, split, pooled);
    if (psi_ < n) {
      std::fill(in_subsample_.begin(), in_subsample_.end(), 0);
      for (int k = 0; k < psi_; ++k)
        in_subsample_[static_cast<std::size_t>(pool_[static_cast<std::size_t>(k)])] = 1;
      for (int i = 0; i < n; ++i) {
        if (in_subsample_[static_cast<std::size_t>(i)]) continue;
        const Node* node = &nodes_[static_cast<std::size_t>(root)];
        int depth = 0;
        while (node->feature >= 0) {
          const float v = at(i, node->feature);
          node = &nodes_[static_cast<std::size_t>(v <= node->threshold ? node->left : node->right)];
          ++depth;
        }
        train_depths_[static_cast<std::size_t>(i)] += depth + node->path_rest;
      }
    }
  }
}

// One feature and psi = n (the reset2 detector's H days): every tree's subsample is every row,
// in an order that changes nothing (a node's rows are those whose values fall in its range),
// so the rows are sorted by value once per fit and a node is a run [start, end) of that order:
// its least and largest values are the run's ends, its split a binary search. The random
// stream is drawn as grow_trees draws it (n for the shuffle, then per node that may split one
// for the feature, among one, and one for the threshold), so the trees are the same.
void IsolationForest::grow_one_feature_trees(SplitMix64& rng, int max_depth) {
  const int n = psi_;
  const auto un = static_cast<std::size_t>(n);
  sorted_rows_.resize(un);
  std::iota(sorted_rows_.begin(), sorted_rows_.end(), 0);
  std::sort(sorted_rows_.begin(), sorted_rows_.end(), [&](int a, int b) {
    return xf_[static_cast<std::size_t>(a)] < xf_[static_cast<std::size_t>(b)];
  });
  sorted_values_.resize(un);
  for (std::size_t k = 0; k < un; ++k)
    sorted_values_[k] = xf_[static_cast<std::size_t>(sorted_rows_[k])];
  const float* v = sorted_values_.data();
  const auto split = [&](const Task& task, Node& node) {
    (void)rng.next_unit();  // the feature, drawn among the one candidate
    const float lo = v[task.start];
    const float hi = v[task.end - 1];
    if (hi <= lo + kFeatureThreshold) return -1;
    const double threshold = draw_threshold(rng, lo, hi);
    node.feature = 0;
    node.threshold = threshold;
    // The rows with value <= threshold, as the general partition sends left.
    return static_cast<int>(
        std::upper_bound(v + task.start, v + task.end, threshold,
                         [](double t, float x) { return t < static_cast<double>(x); }) -
        v);
  };
  const auto sorted = [&](int k) { return sorted_rows_[static_cast<std::size_t>(k)]; };
  for (int t = 0; t < options_.n_estimators; ++t) {
    for (int k = 0; k < n; ++k) (void)rng.next_unit();  // the shuffle's draws
    grow_tree(n, max_depth, split, sorted);
  }
}

double IsolationForest::score_sample(std::span<const double> x) const {
  if (!fitted()) throw std::logic_error("IsolationForest: score before fit");
  if (static_cast<int>(x.size()) != features_)
    throw std::logic_error("IsolationForest: wrong number of features");
  double depths = 0;
  for (const int root : roots_) {
    const Node* node = &nodes_[static_cast<std::size_t>(root)];
    int depth = 0;
    while (node->feature >= 0) {
      const float v = static_cast<float>(x[static_cast<std::size_t>(node->feature)]);
      node = &nodes_[static_cast<std::size_t>(v <= node->threshold ? node->left : node->right)];
      ++depth;
    }
    depths += depth + node->path_rest;
  }
  return score_of_paths(depths);
}

double IsolationForest::score_of_paths(double summed_paths) const {
  const double denominator = static_cast<double>(roots_.size()) * path_psi_;
  const double ratio = denominator != 0 ? summed_paths / denominator : 1.0;
  return -std::pow(2.0, -ratio);
}

Vector IsolationForest::score_samples(const Matrix& samples) const {
  Vector out(samples.rows());
  std::vector<double> row(static_cast<std::size_t>(samples.cols()));
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    for (Eigen::Index f = 0; f < samples.cols(); ++f)
      row[static_cast<std::size_t>(f)] = samples(i, f);
    out[i] = score_sample(row);
  }
  return out;
}

}  // namespace staygo::learning
