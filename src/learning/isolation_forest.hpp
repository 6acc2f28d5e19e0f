#pragma once
// Isolation Forest (Liu, Ting, Zhou 2008) with scikit-learn 1.2's semantics (ensemble/
// _iforest.py): n_estimators extra-trees, each grown on a subsample of psi = min(max_samples,
// n) rows drawn without replacement, max_features 1, depth limit ceil(log2 psi); a node picks
// a random non-constant feature and a uniform random threshold in [min, max) of the node's
// values (features as float32, like sklearn's trees). Path length of x in a tree: depth of its
// leaf + c(rows in that leaf). score(x) = -2^(-E[h(x)] / c(psi)); offset_ = the contamination
// percentile (numpy's linear interpolation) of the training scores; x is an outlier (-1) iff
// score(x) < offset_. The random stream is SplitMix64 from the caller's seed, so results are
// deterministic (statistically, not bitwise, equal to sklearn's).
#include <cstdint>
#include <span>
#include <vector>

#include "core/expected.hpp"
#include "core/splitmix64.hpp"
#include "learning/regressor.hpp"

namespace staygo::learning {

// c(n) = 2 H(n-1) - 2 (n-1)/n with sklearn's H(k) = ln k + Euler's gamma; c(2) = 1, c(<=1) = 0.
double average_path_length(double n);
// numpy.percentile(values, q_percent) with its default linear interpolation.
double percentile_linear(std::vector<double> values, double q_percent);

struct IsolationForestOptions {
  int n_estimators = 100;
  int max_samples = 256;  // "auto": min(256, n)
  double contamination = 0.01;
};

class IsolationForest {
 public:
  explicit IsolationForest(IsolationForestOptions options = {});

  Status fit(const Matrix& samples, std::uint64_t seed);
  bool fitted() const { return !roots_.empty(); }
  double score_sample(std::span<const double> x) const;  // sklearn's score_samples
  Vector score_samples(const Matrix& samples) const;
  double offset() const { return offset_; }
  // -1 for an outlier, 1 for an inlier.
  int predict(std::span<const double> x) const { return score_sample(x) < offset_ ? -1 : 1; }
  int subsample_size() const { return psi_; }

 private:
  struct Node {
    int feature = -1;  // -1: leaf
    double threshold = 0;
    int left = -1;
    int right = -1;
    int samples = 0;
    double path_rest = 0;  // c(samples), the leaf's share of the path length
  };
  struct Task {
    int start, end, depth, parent;
    bool is_left;
  };
  // sklearn's score from a sample's path lengths summed over the trees.
  double score_of_paths(double summed_paths) const;
  // The trees in general, and when every row is in every subsample (psi = n) and there is one
  // feature (the same trees, faster).
  void grow_trees(SplitMix64& rng, int max_depth);
  void grow_one_feature_trees(SplitMix64& rng, int max_depth);
  template <class Split, class Row>
  void grow_tree(int rows, int max_depth, Split split, Row row);

  IsolationForestOptions options_;
  std::vector<Node> nodes_;        // every tree's nodes, children as indexes into this vector
  std::vector<int> roots_;         // each tree's root node
  std::vector<double> path_rest_;  // c(k), k = 0..psi
  double path_psi_ = 0;            // c(psi)
  // Work space kept across fits (the detector refits every day).
  std::vector<float> xf_;
  std::vector<int> pool_;
  std::vector<int> candidates_;
  std::vector<Task> stack_;
  std::vector<double> train_depths_;  // each training row's path lengths, summed over trees
  std::vector<char> in_subsample_;
  std::vector<int> sorted_rows_;      // grow_one_feature_trees: the rows by value
  std::vector<float> sorted_values_;  // and their values
  int psi_ = 0;
  int features_ = 0;
  double offset_ = 0;
};

}  // namespace staygo::learning
