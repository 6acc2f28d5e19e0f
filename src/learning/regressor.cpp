#include "learning/regressor.hpp"

#include <fmt/core.h>
#include <array>

#include <cmath>
#include <stdexcept>

namespace staygo::learning {

Status Regressor::fit(const Matrix& features, const Vector& targets, const Vector* weights) {
  feature_count_ = 0;
  const Eigen::Index n = features.rows();
  if (n < 1) return Error{ErrorCode::invalid_input, "fit: no samples"};
  if (features.cols() < 1) return Error{ErrorCode::invalid_input, "fit: no features"};
  if (targets.size() != n)
    return Error{ErrorCode::invalid_input,
                 fmt::format("fit: {} targets for {} samples", targets.size(), n)};
  if (weights != nullptr && weights->size() != n)
    return Error{ErrorCode::invalid_input,
                 fmt::format("fit: {} weights for {} samples", weights->size(), n)};
  if (!features.allFinite())
    return Error{ErrorCode::invalid_input, "fit: a feature is not a finite number"};
  if (!targets.allFinite())
    return Error{ErrorCode::invalid_input, "fit: a target is not a finite number"};
  if (weights == nullptr) {
    do_fit(features, targets, Vector::Ones(n));
  } else {
    Eigen::Index positive = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double w = (*weights)[i];
      if (!std::isfinite(w) || w < 0)
        return Error{ErrorCode::invalid_input, fmt::format("fit: weight {} is {}", i, w)};
      if (w > 0) ++positive;
    }
    if (positive == 0) return Error{ErrorCode::invalid_input, "fit: every weight is 0"};
    if (positive == n) {
      do_fit(features, targets, *weights);
    } else {
      // Zero-weight rows are absent rows (as sklearn's tree splitter skips them).
      Matrix x(positive, features.cols());
      Vector y(positive);
      Vector w(positive);
      Eigen::Index j = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        if ((*weights)[i] == 0) continue;
        x.row(j) = features.row(i);
        y[j] = targets[i];
        w[j] = (*weights)[i];
        ++j;
      }
      do_fit(x, y, w);
    }
  }
  feature_count_ = static_cast<int>(features.cols());
  return Ok{};
}

double Regressor::predict_row(std::span<const double> x) const {
  if (!fitted()) throw std::logic_error(fmt::format("{}: predict before fit", name()));
  if (static_cast<int>(x.size()) != feature_count_)
    throw std::logic_error(
        fmt::format("{}: {} features given, fitted with {}", name(), x.size(), feature_count_));
  return do_predict_row(x);
}

void Regressor::predict_grid(std::span<const double> first, std::span<const double> second,
                             std::span<double> out) const {
  if (!fitted()) throw std::logic_error(fmt::format("{}: predict before fit", name()));
  if (feature_count_ != 2)
    throw std::logic_error(
        fmt::format("{}: a grid of 2 features given, fitted with {}", name(), feature_count_));
  if (out.size() != first.size() * second.size())
    throw std::logic_error(fmt::format("{}: grid output of the wrong size", name()));
  do_predict_grid(first, second, out);
}

void Regressor::do_predict_grid(std::span<const double> first, std::span<const double> second,
                                std::span<double> out) const {
  for (std::size_t i = 0; i < first.size(); ++i) {
    for (std::size_t j = 0; j < second.size(); ++j) {
      const std::array<double, 2> x{first[i], second[j]};
      out[i * second.size() + j] = do_predict_row(x);
    }
  }
}

Vector Regressor::predict(const Matrix& features) const {
  Vector out(features.rows());
  std::vector<double> row(static_cast<std::size_t>(features.cols()));
  for (Eigen::Index i = 0; i < features.rows(); ++i) {
    for (Eigen::Index j = 0; j < features.cols(); ++j)
      row[static_cast<std::size_t>(j)] = features(i, j);
    out[i] = predict_row(row);
  }
  return out;
}

std::vector<std::string> regressor_names() { return {"linear", "tree", "bayes"}; }

std::string_view to_string(RegressorKind kind) {
  switch (kind) {
    case RegressorKind::linear:
      return "linear";
    case RegressorKind::tree:
      return "tree";
    case RegressorKind::bayes:
      return "bayes";
  }
  return "?";
}

std::unique_ptr<Regressor> make_regressor(RegressorKind kind) {
  switch (kind) {
    case RegressorKind::linear:
      return make_linear_regression();
    case RegressorKind::tree:
      return make_decision_tree();
    case RegressorKind::bayes:
      return make_bayesian_ridge();
  }
  throw std::logic_error("make_regressor: not a RegressorKind");
}

Expected<std::unique_ptr<Regressor>> make_regressor(std::string_view name) {
  for (auto kind : {RegressorKind::linear, RegressorKind::tree, RegressorKind::bayes})
    if (name == to_string(kind)) return make_regressor(kind);
  return Error{ErrorCode::invalid_input,
               fmt::format("unknown regressor '{}' (linear, tree or bayes)", name)};
}

}  // namespace staygo::learning
