#pragma once
// Shared by the GUIDED and AUTO motion models (motion.cpp, auto_motion.cpp): ArduPilot's
// Vector2f::limit_length.
#include <Eigen/Core>

namespace staygo::flight {

// Scales v down to max_length when it is longer (a negative limit leaves it unchanged).
inline void limit_length(Eigen::Vector2d& v, double max_length) {
  const double length = v.norm();
  if (max_length >= 0.0 && length > max_length && length > 0.0) v *= max_length / length;
}

}  // namespace staygo::flight
