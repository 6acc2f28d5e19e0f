// DecisionTreeRegressor() of scikit-learn 1.2 with its defaults: squared error, best splitter,
// unlimited depth, min_samples_split 2, min_samples_leaf 1, min_impurity_decrease 0. The rules
// follow sklearn/tree/_tree.pyx (depth-first builder), _splitter.pyx (BestSplitter) and
// _criterion.pyx (MSE):
//  - features are cast to float32, as sklearn's DTYPE; thresholds are doubles, the midpoint
//    Xf[p-1]/2 + Xf[p]/2 of consecutive distinct values (Xf[p-1] if the midpoint rounds to
//    Xf[p]); values within FEATURE_THRESHOLD (float32 1e-7) count as equal;
//  - a node is a leaf if it holds fewer than 2 rows or its impurity is <= DBL_EPSILON;
//  - candidates are ranked by the proxy improvement sum_l^2/w_l + sum_r^2/w_r, a candidate
//    replaces the best one only if strictly greater;
//  - predictions walk left iff float32(x[f]) <= threshold.
// Ties between equally good splits: sklearn visits features in a random order (random_state),
// so the first best feature drawn wins. Our fixed rule: features in column order (for the
// memory's data, POI before hour), so on a tie the lower column wins, and within a feature
// the lowest threshold wins (as in sklearn).
//
// One builder (TreeBuilder), templated on how a node's sums are formed, as mlpack's decision
// tree is on its fitness function: RealSums for any targets and weights (doubles, summed in the
// order that reproduces sklearn's rounding), CountSums for 0/1 targets with whole weights (the
// memory's rows: integer sums, exact in any order, carried from parent to child).
//
// Answering from the data: on 0/1 targets with whole weights (the memory's rows) the fully grown
// tree splits until every leaf holds one cell (one point of feature space) or only 0s or only
// 1s, so its prediction at a point of the data is that cell's mean, exactly: a one-cell leaf's
// value is the cell's sum of w y over its sum of w (the same integer sums), a pure leaf's is 0 or
// 1 as each of its cells' means. Nothing else stops a split of a node of several cells (whole
// numbers are never "the same value"): if they are not all 0 or all 1 its MSE p(1 - p) is at
// least 1/(2w), far above DBL_EPSILON, and its best split improves it by at least 4/w^4 (the
// two sides' means differ by at least 1/(w_l w_r)), more than the rounding of the improvement
// (below 6e-16) while the node's weight w is at most kLookupMaxWeight. Such a fit with two
// whole-number features keeps a table of its cells and builds the tree only when a prediction
// is asked off them, into buffers sized at fit time, so a prediction still never allocates. (In
// `staygo reproduce` 1 889 of the learned policy's 25 560 fits needed their tree.)
//
// Speed: each feature's rows are sorted once at the root (a counting sort for small whole
// numbers, as the memory's POI and hour columns are); a split partitions every sorted list
// stably, so no node sorts again (O(n d) per tree level). Work buffers live in the object, so
// refitting it allocates nothing once they have grown.
#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "learning/regressor.hpp"
#include "learning/tree_threshold.hpp"

namespace staygo::learning {
namespace {

// scikit-learn's constants (DecisionTreeRegressor() defaults, sklearn/tree/_tree.pyx):
// EPSILON: a node whose impurity is at most this is pure (a leaf), and a split whose
// improvement falls short of min_impurity_decrease by more than this is refused.
constexpr double kEpsilon = DBL_EPSILON;
// min_samples_split = 2 (min_samples_leaf = 1 asks no more): a node of fewer rows is a leaf.
constexpr int kMinSamplesSplit = 2;
// min_impurity_decrease = 0: a split is kept unless it makes the weighted impurity worse.
constexpr double kMinImpurityDecrease = 0.0;

// This implementation's own limits (they choose a faster path, never a different tree):
// the counting sort takes whole numbers 0..4096 (the memory's POI and hour columns are far
// below; a float holds them exactly and its bucket array stays small) ...
constexpr float kCountingSortMaxValue = 4096;
// ... when its buckets (one per value up to the column's largest) number at most 4 per row
// plus 64, so its O(rows + buckets) stays below the general sort's O(rows log rows).
constexpr int kCountingSortBucketsPerRow = 4;
constexpr int kCountingSortSpareBuckets = 64;
// The integer path takes fewer than 2^22 rows of int32 weights: every sum is then below
// 2^22 * 2^31 = 2^53, so it converts to a double exactly.
constexpr int kCountPathRowLimit = 1 << 22;
constexpr std::int32_t kMaxCountWeight = std::numeric_limits<std::int32_t>::max();

// The table of cells takes two whole-number features 0..kCountingSortMaxValue whose grid (of
// the largest values + 1) has at most kLookupMaxCells points, and a total weight of at most
// kLookupMaxWeight, which bounds every node's weight (see the top of this file).
constexpr std::int64_t kLookupMaxWeight = 8192;
constexpr std::size_t kLookupMaxCells = std::size_t{1} << 16;

struct Node {
  int feature = -1;  // -1: leaf
  double threshold = 0;
  int left = -1;
  int right = -1;
  double value = 0;
};

// A node's (or one side's) sums as sklearn's MSE criterion reads them.
struct Sums {
  double w = 0;    // weighted_n_node_samples
  double wy = 0;   // sum_total: sum of w y
  double wy2 = 0;  // sq_sum_total: sum of w y^2
};

double mse(const Sums& s) { return s.wy2 / s.w - (s.wy / s.w) * (s.wy / s.w); }

// The threshold between consecutive distinct values, as sklearn's BestSplitter: their midpoint,
// or the lower value if the midpoint rounds to the upper one (or overflows).
double midpoint(float lo, float hi) {
  double threshold = static_cast<double>(lo) / 2.0 + static_cast<double>(hi) / 2.0;
  if (threshold == static_cast<double>(hi) || std::isinf(threshold)) threshold = lo;
  return threshold;
}

// Whether two consecutive values of a sorted list count as equal, so no split falls between them.
bool same_value(float lower, float next) { return next <= lower + kFeatureThreshold; }

// Rows 0..n-1 in the order std::stable_sort by column would give (value, then row index).
class RowSorter {
 public:
  void sort(const float* col, int n, int* out) {
    // The memory's columns are small whole numbers, often already sorted (the POI column):
    // check that, then a stable counting sort, then the general sort.
    bool sorted = true;
    bool small_whole = true;
    float top = 0;
    for (int i = 0; i < n; ++i) {
      const float v = col[i];
      if (i > 0 && v < col[i - 1]) sorted = false;
      if (!(v >= 0 && v <= kCountingSortMaxValue && static_cast<float>(static_cast<int>(v)) == v))
        small_whole = false;
      top = std::max(top, v);
    }
    if (sorted) {
      std::iota(out, out + n, 0);
      return;
    }
    const int buckets = small_whole ? static_cast<int>(top) + 1 : 0;
    if (small_whole && buckets <= kCountingSortBucketsPerRow * n + kCountingSortSpareBuckets) {
      counts_.assign(static_cast<std::size_t>(buckets) + 1, 0);
      for (int i = 0; i < n; ++i) ++counts_[static_cast<std::size_t>(col[i]) + 1];
      for (int b = 0; b < buckets; ++b)
        counts_[static_cast<std::size_t>(b) + 1] += counts_[static_cast<std::size_t>(b)];
      for (int i = 0; i < n; ++i) out[counts_[static_cast<std::size_t>(col[i])]++] = i;
      return;
    }
    std::iota(out, out + n, 0);
    std::stable_sort(out, out + n, [col](int a, int b) { return col[a] < col[b]; });
  }
  // Room for a counting sort of values up to `top`, so that sort() then allocates nothing.
  void reserve(int top) { counts_.reserve(static_cast<std::size_t>(top) + 2); }
  // Whether sort() of n rows whose largest value is the whole number `top` takes the counting
  // sort (or finds them sorted), never the general sort (which allocates).
  static bool counts(int n, int top) {
    return top + 1 <= kCountingSortBucketsPerRow * n + kCountingSortSpareBuckets;
  }

 private:
  std::vector<int> counts_;
};

// Any targets and weights, summed in doubles. Summation order changes the rounding and so,
// on near ties, the tree: every sum is formed in the order that matches scikit-learn.
class RealSums {
 public:
  // One row as seen in one feature's sorted list: the split search reads these contiguously
  // instead of through the row index. wy = w * y, the same product the sums would form.
  struct Item {
    float x;
    int row;
    double w;
    double wy;
  };
  // Nothing: a node sums its rows again (node_sums), since sums handed down from the parent
  // were formed in another order.
  struct Carried {};

  // The left side [start, pos) of a candidate split in one feature's sorted rows.
  class Left {
   public:
    Left() = default;
    explicit Left(int start) : pos_(start) {}
    // Moves to the next candidate split past equal values and returns it (end if none is
    // left), updating the sums as sklearn's BestSplitter and criterion do: find the position,
    // then sum from the nearer end.
    int next_split(const Item* it, int end, const Sums& node) {
      int p = pos_;
      while (p + 1 < end && same_value(it[p].x, it[p + 1].x)) ++p;
      ++p;
      if (p >= end) return end;
      move_to(it, p, end, node);
      return p;
    }
    void move_to(const Item* it, int p, int end, const Sums& node) {
      if (p - pos_ <= end - p) {
        for (int k = pos_; k < p; ++k) {
          wy_ += it[k].wy;
          w_ += it[k].w;
        }
      } else {
        wy_ = node.wy;
        w_ = node.w;
        for (int k = end - 1; k >= p; --k) {
          wy_ -= it[k].wy;
          w_ -= it[k].w;
        }
      }
      pos_ = p;
    }
    double w() const { return w_; }
    double wy() const { return wy_; }
    Carried carried() const { return {}; }

   private:
    double wy_ = 0;
    double w_ = 0;
    int pos_ = 0;
  };

  RealSums(const double* y, const double* w, double weight_all)
      : y_(y), w_(w), weight_all_(weight_all) {}

  Item item(const float* col, int i) const { return Item{col[i], i, w_[i], w_[i] * y_[i]}; }
  double weight_all() const { return weight_all_; }
  // The root's sums over the rows in their given order (its impurity, as sklearn's init).
  Sums root_sums(int n) const {
    Sums s;
    for (int i = 0; i < n; ++i) {
      s.w += w_[i];
      s.wy += w_[i] * y_[i];
      s.wy2 += w_[i] * y_[i] * y_[i];
    }
    return s;
  }
  Carried root_carried(int /*n*/) const { return {}; }
  // A node's sums over its rows in feature 0's order (any feature's list holds them).
  Sums node_sums(const Carried& /*carried*/, const Item* rows, int start, int end) const {
    Sums s;
    for (int k = start; k < end; ++k) {
      s.w += rows[k].w;
      s.wy += rows[k].wy;
      s.wy2 += rows[k].wy * y_[rows[k].row];
    }
    return s;
  }
  // The chosen split's left sums as sklearn's children_impurity after reset() + update(pos):
  // summed again from the node's start, not taken from the search (which moved in steps).
  Sums left_sums(const Item* it, int start, int pos, int end, const Sums& node,
                 const Carried& /*left*/) const {
    Left left(start);
    left.move_to(it, pos, end, node);
    Sums s{left.w(), left.wy(), 0};
    for (int k = start; k < pos; ++k) s.wy2 += it[k].wy * y_[it[k].row];
    return s;
  }
  Carried right_carried(const Carried& /*node*/, const Carried& /*left*/) const { return {}; }

 private:
  const double* y_;
  const double* w_;
  double weight_all_;
};

// Targets 0/1 and whole weights: every sum (of w, w y and w y^2 = w y) is a whole number below
// 2^53, so integer sums give exactly the doubles RealSums would, in any order; a node's sums
// come down from its parent instead of being summed again.
class CountSums {
 public:
  struct Item {
    float x;
    int row;
    std::int32_t w;
    std::int32_t wy;
  };
  struct Carried {
    std::int64_t w = 0;   // the node's weight
    std::int64_t wy = 0;  // and its sum of w y (= sum of w y^2)
  };

  class Left {
   public:
    Left() = default;
    explicit Left(int start) : pos_(start) {}
    // As RealSums::Left::next_split, in one pass: exact sums need no care for the direction.
    int next_split(const Item* it, int end, const Sums& /*node*/) {
      for (int k = pos_; k + 1 < end; ++k) {
        sums_.w += it[k].w;
        sums_.wy += it[k].wy;
        if (!same_value(it[k].x, it[k + 1].x)) return pos_ = k + 1;
      }
      return end;
    }
    double w() const { return static_cast<double>(sums_.w); }
    double wy() const { return static_cast<double>(sums_.wy); }
    const Carried& carried() const { return sums_; }

   private:
    Carried sums_;
    int pos_ = 0;
  };

  CountSums(const std::int32_t* w, const std::int32_t* wy, int n) {
    for (int i = 0; i < n; ++i) {
      total_.w += w[i];
      total_.wy += wy[i];
    }
    w_ = w;
    wy_ = wy;
  }

  Item item(const float* col, int i) const { return Item{col[i], i, w_[i], wy_[i]}; }
  double weight_all() const { return static_cast<double>(total_.w); }
  Sums root_sums(int /*n*/) const { return of(total_); }
  Carried root_carried(int /*n*/) const { return total_; }
  Sums node_sums(const Carried& carried, const Item* /*rows*/, int /*start*/, int /*end*/) const {
    return of(carried);
  }
  Sums left_sums(const Item* /*it*/, int /*start*/, int /*pos*/, int /*end*/, const Sums& /*node*/,
                 const Carried& left) const {
    return of(left);
  }
  Carried right_carried(const Carried& node, const Carried& left) const {
    return {node.w - left.w, node.wy - left.wy};
  }

 private:
  static Sums of(const Carried& c) {
    const auto wy = static_cast<double>(c.wy);
    return {static_cast<double>(c.w), wy, wy};
  }
  const std::int32_t* w_ = nullptr;
  const std::int32_t* wy_ = nullptr;
  Carried total_;
};

// sklearn's depth-first builder with the best splitter, for either way of forming the sums.
template <class Stats>
class TreeBuilder {
 public:
  using Item = typename Stats::Item;

  // Room to build a tree of up to n rows and d features (and its nodes) without allocating.
  void reserve(std::size_t n, int d, std::vector<Node>& nodes) {
    items_.reserve(n * static_cast<std::size_t>(d));
    buffer_.reserve(n);
    perm_.reserve(n);
    goes_left_.reserve(n);
    stack_.reserve(n + 1);  // the depth-first stack holds at most one task per level + 1
    nodes.reserve(2 * n);   // a tree of n leaves at most has 2 n - 1 nodes
  }
  // The tree of rows 0..n-1 whose feature f is columns[f * stride + i], into nodes.
  void build(const float* columns, std::size_t stride, int n, int d, const Stats& stats,
             RowSorter& sorter, std::vector<Node>& nodes);

 private:
  struct Task {
    int start;
    int end;
    double impurity;
    int parent;  // -1 for the root
    bool is_left;
    typename Stats::Carried carried;
  };
  struct Split {
    int feature = -1;  // -1: none found
    int pos = 0;       // rows [start, pos) go left
    double threshold = 0;
    typename Stats::Carried left;  // what the left child carries
  };

  // items_[f * n + k]: the node's rows sorted by feature f, for every node range [start, end).
  Item* rows_of(int f) { return &items_[static_cast<std::size_t>(f) * n_]; }
  const Item* rows_of(int f) const { return &items_[static_cast<std::size_t>(f) * n_]; }
  Split best_split(int start, int end, const Sums& node) const;
  void partition(const Split& split, int start, int end);

  std::size_t n_ = 0;
  int d_ = 0;
  std::vector<Item> items_;
  std::vector<Item> buffer_;
  std::vector<int> perm_;
  std::vector<char> goes_left_;
  std::vector<Task> stack_;
};

template <class Stats>
void TreeBuilder<Stats>::build(const float* columns, std::size_t stride, int n, int d,
                               const Stats& stats, RowSorter& sorter, std::vector<Node>& nodes) {
  n_ = static_cast<std::size_t>(n);
  d_ = d;
  items_.resize(n_ * static_cast<std::size_t>(d));
  perm_.resize(n_);
  for (int f = 0; f < d; ++f) {
    const float* col = columns + static_cast<std::size_t>(f) * stride;
    sorter.sort(col, n, perm_.data());
    Item* it = rows_of(f);
    for (int k = 0; k < n; ++k) it[k] = stats.item(col, perm_[static_cast<std::size_t>(k)]);
  }
  goes_left_.resize(n_);
  buffer_.resize(n_);
  const double weight_all = stats.weight_all();

  nodes.clear();
  stack_.clear();
  stack_.push_back({0, n, mse(stats.root_sums(n)), -1, false, stats.root_carried(n)});
  while (!stack_.empty()) {
    const Task task = stack_.back();
    stack_.pop_back();
    const Sums node_sums = stats.node_sums(task.carried, rows_of(0), task.start, task.end);
    Node node;
    node.value = node_sums.wy / node_sums.w;
    bool is_leaf = (task.end - task.start) < kMinSamplesSplit || task.impurity <= kEpsilon;

    Split split;
    double impurity_left = 0, impurity_right = 0;
    if (!is_leaf) {
      split = best_split(task.start, task.end, node_sums);
      if (split.feature < 0) {
        is_leaf = true;
      } else {
        const Sums left = stats.left_sums(rows_of(split.feature), task.start, split.pos, task.end,
                                          node_sums, split.left);
        const Sums right{node_sums.w - left.w, node_sums.wy - left.wy, node_sums.wy2 - left.wy2};
        impurity_left = mse(left);
        impurity_right = mse(right);
        const double improvement =
            (node_sums.w / weight_all) * (task.impurity - right.w / node_sums.w * impurity_right -
                                          left.w / node_sums.w * impurity_left);
        if (improvement + kEpsilon < kMinImpurityDecrease) is_leaf = true;
      }
    }

    const int id = static_cast<int>(nodes.size());
    if (!is_leaf) {
      node.feature = split.feature;
      node.threshold = split.threshold;
    }
    nodes.push_back(node);
    if (task.parent >= 0) {
      Node& parent = nodes[static_cast<std::size_t>(task.parent)];
      (task.is_left ? parent.left : parent.right) = id;
    }
    if (is_leaf) continue;

    partition(split, task.start, task.end);
    // Right pushed first so the left child is built first, as sklearn's builder does.
    stack_.push_back({split.pos, task.end, impurity_right, id, false,
                      stats.right_carried(task.carried, split.left)});
    stack_.push_back({task.start, split.pos, impurity_left, id, true, split.left});
  }
}

template <class Stats>
typename TreeBuilder<Stats>::Split TreeBuilder<Stats>::best_split(int start, int end,
                                                                  const Sums& node) const {
  Split best;
  double best_proxy = -INFINITY;
  for (int f = 0; f < d_; ++f) {
    const Item* it = rows_of(f);
    if (same_value(it[start].x, it[end - 1].x)) continue;  // constant here
    typename Stats::Left left(start);
    for (int p = left.next_split(it, end, node); p < end; p = left.next_split(it, end, node)) {
      const double w_left = left.w();
      const double sum_left = left.wy();
      const double w_right = node.w - w_left;
      const double sum_right = node.wy - sum_left;
      const double proxy = sum_left * sum_left / w_left + sum_right * sum_right / w_right;
      if (proxy > best_proxy) {
        best_proxy = proxy;
        best = Split{f, p, midpoint(it[p - 1].x, it[p].x), left.carried()};
      }
    }
  }
  return best;
}

// Every feature's sorted rows, partitioned stably: left rows first, each part still sorted.
template <class Stats>
void TreeBuilder<Stats>::partition(const Split& split, int start, int end) {
  const Item* best = rows_of(split.feature);
  for (int k = start; k < end; ++k)
    goes_left_[static_cast<std::size_t>(best[k].row)] = k < split.pos;
  for (int f = 0; f < d_; ++f) {
    if (f == split.feature) continue;
    Item* it = rows_of(f);
    int l = start;
    int r = 0;
    for (int k = start; k < end; ++k) {
      if (goes_left_[static_cast<std::size_t>(it[k].row)]) {
        it[l++] = it[k];
      } else {
        buffer_[static_cast<std::size_t>(r++)] = it[k];
      }
    }
    std::copy(buffer_.begin(), buffer_.begin() + r, it + l);
  }
}

// Whether every target is 0 or 1 and every weight a whole int32: the integer sums apply.
bool is_count_data(int n, const double* y, const double* w) {
  if (n >= kCountPathRowLimit) return false;
  for (int i = 0; i < n; ++i)
    if (!((y[i] == 0.0 || y[i] == 1.0) && w[i] <= static_cast<double>(kMaxCountWeight) &&
          static_cast<double>(static_cast<std::int32_t>(w[i])) == w[i]))
      return false;
  return true;
}

class DecisionTree final : public Regressor {
 public:
  std::string_view name() const override { return "tree"; }

 protected:
  void do_fit(const Matrix& features, const Vector& targets, const Vector& weights) override;

  double do_predict_row(std::span<const double> x) const override {
    if (lookup_columns_ > 0) {
      if (const CellSums* cell = find_cell(x[0], x[1])) return cell->mean();
      build_deferred();
    }
    const Node* node = &nodes_[0];
    while (node->feature >= 0) {
      const float v = static_cast<float>(x[static_cast<std::size_t>(node->feature)]);
      node = &nodes_[static_cast<std::size_t>(v <= node->threshold ? node->left : node->right)];
    }
    return node->value;
  }

  // One descent for the whole grid: each axis's points are sorted once by their float32 value
  // (NaN last), so the points of an axis that reach a node are a contiguous run of that order,
  // and a node splits its run where float32(x) <= threshold stops holding (the test of
  // do_predict_row); a leaf fills the rectangle of points that reach it.
  void do_predict_grid(std::span<const double> first, std::span<const double> second,
                       std::span<double> out) const override {
    if (lookup_columns_ > 0) {
      bool all_cells = true;
      for (std::size_t i = 0; i < first.size() && all_cells; ++i) {
        for (std::size_t j = 0; j < second.size() && all_cells; ++j) {
          const CellSums* cell = find_cell(first[i], second[j]);
          all_cells = cell != nullptr;
          if (all_cells) out[i * second.size() + j] = cell->mean();
        }
      }
      if (all_cells) return;
      build_deferred();
    }
    sort_axis(first, grid_axes_[0]);
    sort_axis(second, grid_axes_[1]);
    descend_grid(0, {0, first.size()}, {0, second.size()}, second.size(), out);
  }

 private:
  // An axis of the grid: its point indexes in ascending order of value, and those values.
  struct GridAxis {
    std::vector<std::size_t> index;
    std::vector<float> value;
  };
  struct Run {
    std::size_t begin;
    std::size_t end;
  };

  static void sort_axis(std::span<const double> values, GridAxis& axis) {
    axis.index.resize(values.size());
    std::iota(axis.index.begin(), axis.index.end(), std::size_t{0});
    const auto key = [&](std::size_t k) { return static_cast<float>(values[k]); };
    std::sort(axis.index.begin(), axis.index.end(), [&](std::size_t a, std::size_t b) {
      const float x = key(a);
      const float y = key(b);
      return std::isnan(y) ? !std::isnan(x) : x < y;
    });
    axis.value.resize(values.size());
    for (std::size_t k = 0; k < values.size(); ++k) axis.value[k] = key(axis.index[k]);
  }

  void descend_grid(int id, Run first, Run second, std::size_t columns,
                    std::span<double> out) const {
    if (first.begin == first.end || second.begin == second.end) return;
    const Node& node = nodes_[static_cast<std::size_t>(id)];
    if (node.feature < 0) {
      const GridAxis& rows = grid_axes_[0];
      const GridAxis& cols = grid_axes_[1];
      for (std::size_t a = first.begin; a < first.end; ++a) {
        const std::size_t row_start = rows.index[a] * columns;
        for (std::size_t b = second.begin; b < second.end; ++b)
          out[row_start + cols.index[b]] = node.value;
      }
      return;
    }
    const Run& split = node.feature == 0 ? first : second;
    const std::vector<float>& v = grid_axes_[static_cast<std::size_t>(node.feature)].value;
    std::size_t middle = split.begin;
    while (middle < split.end && v[middle] <= node.threshold) ++middle;
    const Run left{split.begin, middle};
    const Run right{middle, split.end};
    if (node.feature == 0) {
      descend_grid(node.left, left, second, columns, out);
      descend_grid(node.right, right, second, columns, out);
    } else {
      descend_grid(node.left, first, left, columns, out);
      descend_grid(node.right, first, right, columns, out);
    }
  }

  // A cell of the table: the sums of w and w y of the data's rows at one point.
  struct CellSums {
    std::int64_t w;
    std::int64_t wy;
    // As a leaf's value: the same integer sums, the same division.
    double mean() const { return static_cast<double>(wy) / static_cast<double>(w); }
  };

  // Merges consecutive rows of equal features into one item, then builds with CountSums or,
  // where the top of this file allows, tabulates the cells and leaves the tree for later.
  void fit_counts(int rows, int d, const double* y, const double* w);
  // The table of cells of the merged items, if they qualify; whether it was made.
  bool tabulate_cells(int n);
  // The cell at (a, b) as the tree sees the point (float32), or null if the data have none.
  const CellSums* find_cell(double a, double b) const {
    const auto fa = static_cast<float>(a);
    const auto fb = static_cast<float>(b);
    if (!(fa >= 0 && fa < static_cast<float>(lookup_rows_) && fb >= 0 &&
          fb < static_cast<float>(lookup_columns_)))
      return nullptr;
    const auto ia = static_cast<std::size_t>(fa);
    const auto ib = static_cast<std::size_t>(fb);
    if (static_cast<float>(ia) != fa || static_cast<float>(ib) != fb) return nullptr;
    const std::size_t k = ia * lookup_columns_ + ib;
    return cell_stamp_[k] == fit_stamp_ ? &cell_sums_[k] : nullptr;
  }
  // Builds the tree of the merged items left by fit_counts, into buffers it reserved.
  void build_deferred() const {
    if (tree_built_) return;
    count_builder_.build(merged_x_.data(), merged_stride_, merged_n_, merged_d_,
                         CountSums(merged_w_.data(), merged_wy_.data(), merged_n_), sorter_,
                         nodes_);
    tree_built_ = true;
  }

  // The tree, built by do_fit, or at the first prediction off the table of cells (hence
  // mutable: a const prediction may build it; one object is not for concurrent predictions).
  mutable std::vector<Node> nodes_;
  mutable bool tree_built_ = true;
  // Work space kept across fits: the learned policy refits the same object every mission.
  std::vector<float> xf_;
  mutable RowSorter sorter_;
  TreeBuilder<RealSums> real_builder_;
  mutable TreeBuilder<CountSums> count_builder_;
  std::vector<float> merged_x_;
  std::vector<std::int32_t> merged_w_;
  std::vector<std::int32_t> merged_wy_;
  std::size_t merged_stride_ = 0;
  int merged_n_ = 0;
  int merged_d_ = 0;
  // The table of cells: cell (a, b) at a * lookup_columns_ + b, valid where its stamp is this
  // fit's (so a new fit clears nothing); lookup_columns_ = 0 when the fit made no table.
  std::vector<CellSums> cell_sums_;
  std::vector<std::uint32_t> cell_stamp_;
  std::uint32_t fit_stamp_ = 0;
  std::size_t lookup_rows_ = 0;
  std::size_t lookup_columns_ = 0;
  // do_predict_grid's sorted axes, kept to reuse.
  mutable std::array<GridAxis, 2> grid_axes_;
};

void DecisionTree::do_fit(const Matrix& features, const Vector& targets, const Vector& weights) {
  const int n = static_cast<int>(features.rows());
  const int d = static_cast<int>(features.cols());
  const auto un = static_cast<std::size_t>(n);
  xf_.resize(un * static_cast<std::size_t>(d));
  for (int f = 0; f < d; ++f)
    for (int i = 0; i < n; ++i)
      xf_[static_cast<std::size_t>(f) * un + static_cast<std::size_t>(i)] =
          static_cast<float>(features(i, f));
  const double* y = targets.data();
  const double* w = weights.data();
  lookup_columns_ = 0;
  tree_built_ = true;
  if (is_count_data(n, y, w)) return fit_counts(n, d, y, w);
  real_builder_.build(xf_.data(), un, n, d, RealSums(y, w, weights.sum()), sorter_, nodes_);
}

void DecisionTree::fit_counts(int rows, int d, const double* y, const double* w) {
  // Consecutive rows with the same features (the memory's event-0 and event-1 rows of a cell)
  // go the same way at every split, so they become one item: exact sums do not change, and a
  // node of one merged item finds no split, as the node of its rows would.
  const auto stride = static_cast<std::size_t>(rows);
  merged_x_.resize(stride * static_cast<std::size_t>(d));
  merged_w_.resize(stride);
  merged_wy_.resize(stride);
  int n = 0;
  for (int i = 0; i < rows; ++i) {
    const auto wi = static_cast<std::int32_t>(w[i]);
    const std::int32_t wyi = y[i] == 1.0 ? wi : 0;
    if (n > 0) {
      const auto last = static_cast<std::size_t>(n - 1);
      bool same = merged_w_[last] <= kMaxCountWeight - wi;
      for (int f = 0; f < d && same; ++f)
        same = xf_[static_cast<std::size_t>(f) * stride + static_cast<std::size_t>(i)] ==
               merged_x_[static_cast<std::size_t>(f) * stride + last];
      if (same) {
        merged_w_[last] += wi;
        merged_wy_[last] += wyi;
        continue;
      }
    }
    const auto next = static_cast<std::size_t>(n);
    for (int f = 0; f < d; ++f)
      merged_x_[static_cast<std::size_t>(f) * stride + next] =
          xf_[static_cast<std::size_t>(f) * stride + static_cast<std::size_t>(i)];
    merged_w_[next] = wi;
    merged_wy_[next] = wyi;
    ++n;
  }
  merged_stride_ = stride;
  merged_n_ = n;
  merged_d_ = d;
  if (d == 2 && tabulate_cells(n)) {
    tree_built_ = false;
    return;
  }
  count_builder_.build(merged_x_.data(), stride, n, d,
                       CountSums(merged_w_.data(), merged_wy_.data(), n), sorter_, nodes_);
}

bool DecisionTree::tabulate_cells(int n) {
  const float* first = merged_x_.data();
  const float* second = merged_x_.data() + merged_stride_;
  std::int64_t weight = 0;
  std::array<int, 2> top{0, 0};
  for (int i = 0; i < n; ++i) {
    for (int f = 0; f < 2; ++f) {
      const float v = (f == 0 ? first : second)[i];
      if (!(v >= 0 && v <= kCountingSortMaxValue && static_cast<float>(static_cast<int>(v)) == v))
        return false;
      top[static_cast<std::size_t>(f)] =
          std::max(top[static_cast<std::size_t>(f)], static_cast<int>(v));
    }
    weight += merged_w_[static_cast<std::size_t>(i)];
  }
  const auto rows = static_cast<std::size_t>(top[0]) + 1;
  const auto columns = static_cast<std::size_t>(top[1]) + 1;
  if (weight > kLookupMaxWeight || rows * columns > kLookupMaxCells ||
      !RowSorter::counts(n, top[0]) || !RowSorter::counts(n, top[1]))
    return false;

  if (cell_sums_.size() < rows * columns) {
    cell_sums_.resize(rows * columns);
    cell_stamp_.resize(rows * columns, 0);
  }
  if (++fit_stamp_ == 0) {  // wrapped: every old stamp could match again
    std::fill(cell_stamp_.begin(), cell_stamp_.end(), 0);
    fit_stamp_ = 1;
  }
  for (int i = 0; i < n; ++i) {
    const std::size_t k =
        static_cast<std::size_t>(first[i]) * columns + static_cast<std::size_t>(second[i]);
    const auto u = static_cast<std::size_t>(i);
    if (cell_stamp_[k] != fit_stamp_) {
      cell_stamp_[k] = fit_stamp_;
      cell_sums_[k] = {0, 0};
    }
    cell_sums_[k].w += merged_w_[u];
    cell_sums_[k].wy += merged_wy_[u];
  }
  lookup_rows_ = rows;
  lookup_columns_ = columns;
  // So that building the tree later, inside a prediction, allocates nothing.
  sorter_.reserve(std::max(top[0], top[1]));
  count_builder_.reserve(static_cast<std::size_t>(n), 2, nodes_);
  return true;
}

}  // namespace

std::unique_ptr<Regressor> make_decision_tree() { return std::make_unique<DecisionTree>(); }

}  // namespace staygo::learning
