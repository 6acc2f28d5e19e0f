#pragma once
// Shared by the decision tree and the isolation forest: scikit-learn's trees treat feature values
// this close as equal (FEATURE_THRESHOLD in sklearn/tree/_splitter.pyx), so no split falls
// between them.

namespace staygo::learning {

inline constexpr float kFeatureThreshold = 1e-7f;

}  // namespace staygo::learning
