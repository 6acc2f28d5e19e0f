#include "cli/option_checks.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/text.hpp"

namespace staygo::cli {

CLI::Validator finite_positive(double max, const std::string& unit) {
  return CLI::Validator(
      [max, unit](std::string& text) -> std::string {
        const auto value = parse_double(text);
        if (value && std::isfinite(*value) && *value > 0 && *value <= max) return {};
        return fmt::format("'{}' must be a finite number of {} in (0, {:g}]", text, unit, max);
      },
      fmt::format("{} in (0, {:g}]", unit, max));
}

}  // namespace staygo::cli
