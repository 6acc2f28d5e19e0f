#pragma once
// The estimators of the learning engine (paper §V, paper-setup §5). Each one reproduces a
// scikit-learn 1.2 estimator with default arguments: construct (a valid, unfitted object),
// fit(features, targets[, weights]), predict(features).
//
// Weights are frequency weights: a row of weight w counts as w copies of that row. The
// experience memory hands its mostly repeated rows over aggregated that way, and the answer is
// the one scikit-learn gives on the repeated rows. (For LinearRegression and
// DecisionTreeRegressor that is also sklearn's sample_weight; BayesianRidge's sample_weight is
// not a frequency weight, see bayesian_ridge.cpp.)
#include <Eigen/Core>

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/expected.hpp"

namespace staygo::learning {

using Matrix = Eigen::MatrixXd;  // n rows (samples) x d columns (features)
using Vector = Eigen::VectorXd;

class Regressor {
 public:
  virtual ~Regressor() = default;
  virtual std::string_view name() const = 0;

  // Checks the input (n >= 1 rows, sizes agree, finite numbers, weights >= 0 with a positive
  // sum; rows of weight 0 are dropped) and fits. A failed fit leaves the model unfitted.
  Status fit(const Matrix& features, const Vector& targets, const Vector* weights = nullptr);
  bool fitted() const { return feature_count_ > 0; }
  int feature_count() const { return feature_count_; }

  // One prediction; x has feature_count() values. Never allocates (decide() relies on it).
  // Calling it on an unfitted model is a broken invariant (std::logic_error).
  double predict_row(std::span<const double> x) const;
  Vector predict(const Matrix& features) const;
  // Predictions on a grid of a two-feature model: out[i * second.size() + j] is
  // predict_row({first[i], second[j]}), the same number. A tree answers with one descent (each
  // node splits the grid once) instead of one walk per point.
  void predict_grid(std::span<const double> first, std::span<const double> second,
                    std::span<double> out) const;

 protected:
  // Called with validated input: n >= 1, every weight > 0.
  virtual void do_fit(const Matrix& features, const Vector& targets, const Vector& weights) = 0;
  virtual double do_predict_row(std::span<const double> x) const = 0;
  // By default one do_predict_row per point.
  virtual void do_predict_grid(std::span<const double> first, std::span<const double> second,
                               std::span<double> out) const;

 private:
  int feature_count_ = 0;
};

// The estimators: linear (LinearRegression), tree (DecisionTreeRegressor), bayes
// (BayesianRidge), as scikit-learn fits them.
enum class RegressorKind { linear, tree, bayes };
std::string_view to_string(RegressorKind kind);
std::unique_ptr<Regressor> make_regressor(RegressorKind kind);

// "linear" (LinearRegression), "tree" (DecisionTreeRegressor), "bayes" (BayesianRidge).
std::vector<std::string> regressor_names();
Expected<std::unique_ptr<Regressor>> make_regressor(std::string_view name);

// One factory per estimator file.
std::unique_ptr<Regressor> make_linear_regression();
std::unique_ptr<Regressor> make_decision_tree();
std::unique_ptr<Regressor> make_bayesian_ridge();

}  // namespace staygo::learning
