#include "learning/anomaly_detector.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <stdexcept>

namespace staygo::learning {

std::string_view to_string(ResetMethod method) {
  switch (method) {
    case ResetMethod::none:
      return "none";
    case ResetMethod::reset1:
      return "reset1";
    case ResetMethod::reset2:
      return "reset2";
  }
  return "?";
}

Expected<ResetMethod> parse_reset_method(std::string_view text) {
  if (text == "none") return ResetMethod::none;
  if (text == "reset1") return ResetMethod::reset1;
  if (text == "reset2") return ResetMethod::reset2;
  return Error{ErrorCode::invalid_input,
               fmt::format("unknown reset method '{}' (none, reset1 or reset2)", text)};
}

AnomalyDetector::AnomalyDetector(ResetMethod method, std::optional<int> history_days)
    : method_(method), history_days_(history_days) {
  if (history_days_ && *history_days_ < 1) throw std::logic_error("AnomalyDetector: H < 1");
}

bool AnomalyDetector::observe(double daily_penalty_s, std::uint64_t seed) {
  bool anomaly = false;
  if (method_ != ResetMethod::none && history_days_ &&
      window_.size() >= static_cast<std::size_t>(*history_days_)) {
    const auto h = static_cast<std::ptrdiff_t>(*history_days_);
    if (method_ == ResetMethod::reset1) {
      anomaly = daily_penalty_s > *std::max_element(window_.begin(), window_.begin() + h);
    } else {
      last_.resize(h, 1);
      for (std::ptrdiff_t k = 0; k < h; ++k)
        last_(k, 0) = window_[window_.size() - static_cast<std::size_t>(h - k)];
      if (!forest_.fit(last_, seed)) throw std::logic_error("isolation forest fit failed");
      const double today[1] = {daily_penalty_s};
      anomaly = forest_.predict(today) == -1;
    }
  }
  if (anomaly) window_.clear();
  window_.push_back(daily_penalty_s);
  ++observed_days_;
  return anomaly;
}

Status AnomalyDetector::change_method(ResetMethod method, std::optional<int> history_days) {
  if (history_days && *history_days < 1) return Error{ErrorCode::invalid_input, "detector: H < 1"};
  if (method == method_ && history_days == history_days_) return Ok{};
  if (window_.size() != observed_days_)
    return Error{ErrorCode::invalid_input, "the detector has already reset the memory"};
  if (method != ResetMethod::none && history_days &&
      observed_days_ > static_cast<std::size_t>(*history_days))
    return Error{
        ErrorCode::invalid_input,
        fmt::format("{} with H = {} would have checked {} days already", to_string(method),
                    *history_days, observed_days_ - static_cast<std::size_t>(*history_days))};
  method_ = method;
  history_days_ = history_days;
  return Ok{};
}

}  // namespace staygo::learning
