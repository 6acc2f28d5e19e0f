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
// Speed: each feature's rows are sorted once at the root (a counting sort for small whole
// numbers, as the memory's POI and hour columns are); a split partitions every sorted list
// stably, so no node sorts again (O(n d) per tree level). Work buffers live in the object, so
// refitting it allocates nothing once they have grown.
#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "learning/regressor.hpp"
#include "learning/tree_threshold.hpp"

namespace staygo::learning {
namespace {

constexpr double kEpsilon = DBL_EPSILON;

struct Node {
  int feature = -1;  // -1: leaf
  double threshold = 0;
  int left = -1;
  int right = -1;
  double value = 0;
};

struct Task {
  int start;
  int end;
  double impurity;
  int parent;  // -1 for the root
  bool is_left;
};

// One row as seen in one feature's sorted list: the split search reads these contiguously
// instead of through the row index. wy = w * y, the same product the sums would form.
struct Item {
  float x;
  int row;
  double w;
  double wy;
};

// The fast path's row and node: with targets 0/1 and whole weights every sum the general path
// forms (of w, w y and w y^2 = w y) is a whole number below 2^53, so it is exact in any order;
// integer sums give the same doubles without the general path's care for summation order.
struct CountItem {
  float x;
  int row;
  std::int32_t w;
  std::int32_t wy;
};

struct CountTask {
  int start;
  int end;
  double impurity;
  int parent;
  bool is_left;
  std::int64_t w;    // the node's weight
  std::int64_t sum;  // and its sum of w y (= sum of w y^2)
};

class DecisionTree final : public Regressor {
 public:
  std::string_view name() const override { return "tree"; }

 protected:
  void do_fit(const Matrix& features, const Vector& targets, const Vector& weights) override;

  double do_predict_row(std::span<const double> x) const override {
    const Node* node = &nodes_[0];
    while (node->feature >= 0) {
      const float v = static_cast<float>(x[static_cast<std::size_t>(node->feature)]);
      node = &nodes_[static_cast<std::size_t>(v <= node->threshold ? node->left : node->right)];
    }
    return node->value;
  }

 private:
  // Rows 0..n-1 in the order std::stable_sort by col would give (value, then row index).
  void sort_rows(const float* col, int n, int* out);
  // The same tree for 0/1 targets and whole weights (the memory's rows), with integer sums.
  void fit_counts(int n, int d, const double* y, const double* w);

  std::vector<Node> nodes_;
  // Work space kept across fits: the learned policy refits the same object every mission.
  std::vector<float> xf_;
  std::vector<Item> items_;
  std::vector<Item> buffer_;
  std::vector<int> perm_;
  std::vector<int> counts_;
  std::vector<char> goes_left_;
  std::vector<Task> stack_;
  std::vector<float> merged_x_;
  std::vector<std::int32_t> merged_w_;
  std::vector<std::int32_t> merged_wy_;
  std::vector<CountItem> count_items_;
  std::vector<CountItem> count_buffer_;
  std::vector<CountTask> count_stack_;
};

void DecisionTree::sort_rows(const float* col, int n, int* out) {
  // The memory's columns are small whole numbers, often already sorted (the POI column):
  // check that, then a stable counting sort, then the general sort.
  bool sorted = true;
  bool small_whole = true;
  float top = 0;
  for (int i = 0; i < n; ++i) {
    const float v = col[i];
    if (i > 0 && v < col[i - 1]) sorted = false;
    if (!(v >= 0 && v <= 4096 && static_cast<float>(static_cast<int>(v)) == v)) small_whole = false;
    top = std::max(top, v);
  }
  if (sorted) {
    std::iota(out, out + n, 0);
    return;
  }
  const int buckets = small_whole ? static_cast<int>(top) + 1 : 0;
  if (small_whole && buckets <= 4 * n + 64) {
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
  if (n < (1 << 22)) {
    bool counts = true;
    for (int i = 0; i < n && counts; ++i)
      counts = (y[i] == 0.0 || y[i] == 1.0) && w[i] <= 2147483647.0 &&
               static_cast<double>(static_cast<std::int32_t>(w[i])) == w[i];
    if (counts) return fit_counts(n, d, y, w);
  }

  // items_[f * n + k]: the node's rows sorted by feature f, for every node range [start, end).
  items_.resize(un * static_cast<std::size_t>(d));
  perm_.resize(un);
  for (int f = 0; f < d; ++f) {
    const float* col = &xf_[static_cast<std::size_t>(f) * un];
    sort_rows(col, n, perm_.data());
    Item* it = &items_[static_cast<std::size_t>(f) * un];
    for (int k = 0; k < n; ++k) {
      const int i = perm_[static_cast<std::size_t>(k)];
      it[k] = Item{col[i], i, w[i], w[i] * y[i]};
    }
  }
  goes_left_.resize(un);
  buffer_.resize(un);
  const double weight_all = weights.sum();

  nodes_.clear();
  stack_.clear();
  {
    double wsum = 0, sum = 0, sq = 0;
    for (int i = 0; i < n; ++i) {
      wsum += w[i];
      sum += w[i] * y[i];
      sq += w[i] * y[i] * y[i];
    }
    stack_.push_back({0, n, sq / wsum - (sum / wsum) * (sum / wsum), -1, false});
  }

  while (!stack_.empty()) {
    const Task task = stack_.back();
    stack_.pop_back();
    const int start = task.start;
    const int end = task.end;
    const Item* rows = items_.data();  // any feature's list holds the node's rows

    double node_w = 0, node_sum = 0, node_sq = 0;
    for (int k = start; k < end; ++k) {
      node_w += rows[k].w;
      node_sum += rows[k].wy;
      node_sq += rows[k].wy * y[rows[k].row];
    }
    Node node;
    node.value = node_sum / node_w;
    bool is_leaf = (end - start) < 2 || task.impurity <= kEpsilon;

    int best_feature = -1;
    int best_pos = end;
    double best_threshold = 0;
    double impurity_left = 0, impurity_right = 0;
    if (!is_leaf) {
      double best_proxy = -INFINITY;
      for (int f = 0; f < d; ++f) {
        const Item* it = &items_[static_cast<std::size_t>(f) * un];
        if (it[end - 1].x <= it[start].x + kFeatureThreshold) continue;  // constant here
        double sum_left = 0, w_left = 0;
        int pos = start;
        int p = start;
        while (p < end) {
          while (p + 1 < end && it[p + 1].x <= it[p].x + kFeatureThreshold) ++p;
          ++p;
          if (p >= end) break;
          // Criterion update as sklearn's: from the nearer end.
          if (p - pos <= end - p) {
            for (int k = pos; k < p; ++k) {
              sum_left += it[k].wy;
              w_left += it[k].w;
            }
          } else {
            sum_left = node_sum;
            w_left = node_w;
            for (int k = end - 1; k >= p; --k) {
              sum_left -= it[k].wy;
              w_left -= it[k].w;
            }
          }
          pos = p;
          const double w_right = node_w - w_left;
          const double sum_right = node_sum - sum_left;
          const double proxy = sum_left * sum_left / w_left + sum_right * sum_right / w_right;
          if (proxy > best_proxy) {
            best_proxy = proxy;
            best_feature = f;
            best_pos = p;
            const float lo = it[p - 1].x;
            const float hi = it[p].x;
            double threshold = static_cast<double>(lo) / 2.0 + static_cast<double>(hi) / 2.0;
            if (threshold == static_cast<double>(hi) || std::isinf(threshold)) threshold = lo;
            best_threshold = threshold;
          }
        }
      }
      if (best_feature < 0) {
        is_leaf = true;
      } else {
        // Children impurities as sklearn's children_impurity after reset() + update(pos).
        const Item* it = &items_[static_cast<std::size_t>(best_feature) * un];
        double sum_left = 0, w_left = 0, sq_left = 0;
        if (best_pos - start <= end - best_pos) {
          for (int k = start; k < best_pos; ++k) {
            sum_left += it[k].wy;
            w_left += it[k].w;
          }
        } else {
          sum_left = node_sum;
          w_left = node_w;
          for (int k = end - 1; k >= best_pos; --k) {
            sum_left -= it[k].wy;
            w_left -= it[k].w;
          }
        }
        for (int k = start; k < best_pos; ++k) sq_left += it[k].wy * y[it[k].row];
        const double w_right = node_w - w_left;
        const double sum_right = node_sum - sum_left;
        const double sq_right = node_sq - sq_left;
        impurity_left = sq_left / w_left - (sum_left / w_left) * (sum_left / w_left);
        impurity_right = sq_right / w_right - (sum_right / w_right) * (sum_right / w_right);
        const double improvement =
            (node_w / weight_all) *
            (task.impurity - w_right / node_w * impurity_right - w_left / node_w * impurity_left);
        if (improvement + kEpsilon < 0.0) is_leaf = true;  // min_impurity_decrease = 0
      }
    }

    const int id = static_cast<int>(nodes_.size());
    if (!is_leaf) {
      node.feature = best_feature;
      node.threshold = best_threshold;
    }
    nodes_.push_back(node);
    if (task.parent >= 0) {
      Node& parent = nodes_[static_cast<std::size_t>(task.parent)];
      (task.is_left ? parent.left : parent.right) = id;
    }
    if (is_leaf) continue;

    // Partition every feature's sorted rows stably: left rows first, each part still sorted.
    const Item* best = &items_[static_cast<std::size_t>(best_feature) * un];
    for (int k = start; k < end; ++k)
      goes_left_[static_cast<std::size_t>(best[k].row)] = k < best_pos;
    for (int f = 0; f < d; ++f) {
      if (f == best_feature) continue;
      Item* it = &items_[static_cast<std::size_t>(f) * un];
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
    // Right pushed first so the left child is built first, as sklearn's builder does.
    stack_.push_back({best_pos, end, impurity_right, id, false});
    stack_.push_back({start, best_pos, impurity_left, id, true});
  }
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
      bool same = merged_w_[last] <= INT32_MAX - wi;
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

  const auto un = static_cast<std::size_t>(n);
  count_items_.resize(un * static_cast<std::size_t>(d));
  perm_.resize(un);
  for (int f = 0; f < d; ++f) {
    const float* col = &merged_x_[static_cast<std::size_t>(f) * stride];
    sort_rows(col, n, perm_.data());
    CountItem* it = &count_items_[static_cast<std::size_t>(f) * un];
    for (int k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(perm_[static_cast<std::size_t>(k)]);
      it[k] = CountItem{col[i], static_cast<int>(i), merged_w_[i], merged_wy_[i]};
    }
  }
  goes_left_.resize(un);
  count_buffer_.resize(un);

  nodes_.clear();
  count_stack_.clear();
  std::int64_t total_w = 0, total_sum = 0;
  for (int k = 0; k < n; ++k) {
    total_w += count_items_[static_cast<std::size_t>(k)].w;
    total_sum += count_items_[static_cast<std::size_t>(k)].wy;
  }
  const double weight_all = static_cast<double>(total_w);
  {
    const double wsum = weight_all;
    const auto sum = static_cast<double>(total_sum);
    const double sq = sum;
    count_stack_.push_back(
        {0, n, sq / wsum - (sum / wsum) * (sum / wsum), -1, false, total_w, total_sum});
  }

  while (!count_stack_.empty()) {
    const CountTask task = count_stack_.back();
    count_stack_.pop_back();
    const int start = task.start;
    const int end = task.end;
    const auto node_w = static_cast<double>(task.w);
    const auto node_sum = static_cast<double>(task.sum);
    Node node;
    node.value = node_sum / node_w;
    bool is_leaf = (end - start) < 2 || task.impurity <= kEpsilon;

    int best_feature = -1;
    int best_pos = end;
    double best_threshold = 0;
    std::int64_t best_w_left = 0, best_sum_left = 0;
    double impurity_left = 0, impurity_right = 0;
    if (!is_leaf) {
      double best_proxy = -INFINITY;
      for (int f = 0; f < d; ++f) {
        const CountItem* it = &count_items_[static_cast<std::size_t>(f) * un];
        if (it[end - 1].x <= it[start].x + kFeatureThreshold) continue;  // constant here
        std::int64_t wl = 0, sl = 0;
        for (int k = start; k + 1 < end; ++k) {
          wl += it[k].w;
          sl += it[k].wy;
          if (it[k + 1].x <= it[k].x + kFeatureThreshold) continue;  // no split between equals
          const auto w_left = static_cast<double>(wl);
          const auto sum_left = static_cast<double>(sl);
          const double w_right = node_w - w_left;
          const double sum_right = node_sum - sum_left;
          const double proxy = sum_left * sum_left / w_left + sum_right * sum_right / w_right;
          if (proxy > best_proxy) {
            best_proxy = proxy;
            best_feature = f;
            best_pos = k + 1;
            best_w_left = wl;
            best_sum_left = sl;
            const float lo = it[k].x;
            const float hi = it[k + 1].x;
            double threshold = static_cast<double>(lo) / 2.0 + static_cast<double>(hi) / 2.0;
            if (threshold == static_cast<double>(hi) || std::isinf(threshold)) threshold = lo;
            best_threshold = threshold;
          }
        }
      }
      if (best_feature < 0) {
        is_leaf = true;
      } else {
        const auto w_left = static_cast<double>(best_w_left);
        const auto sum_left = static_cast<double>(best_sum_left);
        const double sq_left = sum_left;
        const double w_right = node_w - w_left;
        const double sum_right = node_sum - sum_left;
        const double sq_right = node_sum - sq_left;
        impurity_left = sq_left / w_left - (sum_left / w_left) * (sum_left / w_left);
        impurity_right = sq_right / w_right - (sum_right / w_right) * (sum_right / w_right);
        const double improvement =
            (node_w / weight_all) *
            (task.impurity - w_right / node_w * impurity_right - w_left / node_w * impurity_left);
        if (improvement + kEpsilon < 0.0) is_leaf = true;  // min_impurity_decrease = 0
      }
    }

    const int id = static_cast<int>(nodes_.size());
    if (!is_leaf) {
      node.feature = best_feature;
      node.threshold = best_threshold;
    }
    nodes_.push_back(node);
    if (task.parent >= 0) {
      Node& parent = nodes_[static_cast<std::size_t>(task.parent)];
      (task.is_left ? parent.left : parent.right) = id;
    }
    if (is_leaf) continue;

    const CountItem* best = &count_items_[static_cast<std::size_t>(best_feature) * un];
    for (int k = start; k < end; ++k)
      goes_left_[static_cast<std::size_t>(best[k].row)] = k < best_pos;
    for (int f = 0; f < d; ++f) {
      if (f == best_feature) continue;
      CountItem* it = &count_items_[static_cast<std::size_t>(f) * un];
      int l = start;
      int r = 0;
      for (int k = start; k < end; ++k) {
        if (goes_left_[static_cast<std::size_t>(it[k].row)]) {
          it[l++] = it[k];
        } else {
          count_buffer_[static_cast<std::size_t>(r++)] = it[k];
        }
      }
      std::copy(count_buffer_.begin(), count_buffer_.begin() + r, it + l);
    }
    count_stack_.push_back(
        {best_pos, end, impurity_right, id, false, task.w - best_w_left, task.sum - best_sum_left});
    count_stack_.push_back({start, best_pos, impurity_left, id, true, best_w_left, best_sum_left});
  }
}

}  // namespace

std::unique_ptr<Regressor> make_decision_tree() { return std::make_unique<DecisionTree>(); }

}  // namespace staygo::learning
