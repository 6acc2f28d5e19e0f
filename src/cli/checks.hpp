#pragma once
// CLI11 checks for options that are not settings (counts, indices, seeds, ids, durations): the
// option's text is checked before CLI11 converts it, so nothing wraps, clamps or reads "nan".
// A failed check is one line naming the option, exit status 2 (main.cpp).
#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <string>

#include "core/text.hpp"

namespace staygo::cli {

// A whole number in [lo, hi].
inline CLI::Validator whole_number(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        auto v = parse_int_in(text, lo, hi);
        return v ? std::string() : v.error().message;
      },
      fmt::format("INT in {}..{}", lo, hi));
}

// A whole number in 0..2^64-1 (a seed).
inline CLI::Validator unsigned_64() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (parse_uint(text)) return {};
        if (!trim(text).empty() && trim(text).find_first_not_of("0123456789") == std::string::npos)
          return fmt::format("{} is outside 0..18446744073709551615", quote_value(trim(text)));
        return fmt::format("'{}' is not a whole number >= 0", quote_value(trim(text)));
      },
      "UINT64");
}

// A finite number in [lo, hi] (no nan, no inf).
inline CLI::Validator finite_number(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        auto v = parse_double_in(text, lo, hi);
        return v ? std::string() : v.error().message;
      },
      fmt::format("NUMBER in [{:g}, {:g}]", lo, hi));
}

// A range A-B of whole numbers, both in [lo, hi].
inline CLI::Validator int_range(int lo, int hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        auto v = parse_int_range(text, lo, hi);
        return v ? std::string() : v.error().message;
      },
      fmt::format("A-B in {}..{}", lo, hi));
}

}  // namespace staygo::cli
