#pragma once
// Small text helpers shared by every file reader: ranges, clock times, CSV fields, numbers.
#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/expected.hpp"

namespace staygo {

inline constexpr int kIntMin = -2147483647 - 1;
inline constexpr int kIntMax = 2147483647;

struct IntRange {
  int first = 0;
  int last = 0;  // inclusive
  bool contains(int v) const { return v >= first && v <= last; }
  int size() const { return last - first + 1; }
};

// "A-B" or "A" (then A-A). Both ends inclusive, first <= last, and both within [lo, hi]:
// checked on the text's full value before any conversion, so nothing wraps or clamps.
Expected<IntRange> parse_int_range(std::string_view text, int lo = kIntMin, int hi = kIntMax);

// "HH:MM" or "HH:MM:SS" -> seconds since midnight.
Expected<double> parse_clock(std::string_view text);
// Seconds since midnight (may exceed a day) -> "HH:MM:SS.sss" (hours wrap at 24).
std::string format_clock(double clock_s, int decimals = 3);
// hour_of for a clock beyond ±2^53 hours or not finite (0), in doubles.
int hour_of_far(double clock_s);
// Hour of day 0..23 of a clock time in seconds since midnight. Inline: the simulator asks it at
// every visit (with fmod out of line it was 7 % of `staygo reproduce`'s instructions, callgrind).
inline int hour_of(double clock_s) {
  const double hours = std::floor(clock_s / 3600.0);
  // Whole hours within ±2^53 fit a long long exactly: the same answer as fmod(hours, 24).
  if (hours >= -9007199254740992.0 && hours <= 9007199254740992.0) {
    const long long h = static_cast<long long>(hours) % 24;
    return static_cast<int>(h < 0 ? h + 24 : h);
  }
  return hour_of_far(clock_s);
}

// Appends `value` with `decimals` digits after the point: the very bytes of fmt's "{:.Nf}" (both
// print the exact binary value correctly rounded, ties to even; "nan", "inf"), without parsing
// a format string per number: the reproduction's CSVs hold half a million numbers.
void append_fixed(std::string& out, double value, int decimals);
// Appends a whole number in decimal, as fmt's "{}".
void append_int(std::string& out, long long value);

std::string_view trim(std::string_view s);
// Splits one CSV line on commas (no quoting: staygo's CSV files never need it).
std::vector<std::string_view> split_csv(std::string_view line);
// A finite number (no nan, no inf, no trailing text), or nothing.
std::optional<double> parse_double(std::string_view s);
// A whole number that fits a long long (no wrapping: too large is nothing), or nothing.
std::optional<long long> parse_int(std::string_view s);
std::optional<unsigned long long> parse_uint(std::string_view s);

// A whole number in [lo, hi]; the error says "'x' is not a whole number" or "x is outside
// lo..hi" (the caller prefixes the option or the file and line).
Expected<long long> parse_int_in(std::string_view s, long long lo, long long hi);
// A finite number in [lo, hi]; bounds print with {:g}, never as a 309-digit number.
Expected<double> parse_double_in(std::string_view s, double lo, double hi);

// Text without a leading UTF-8 byte order mark (editors on Windows write one).
std::string_view skip_bom(std::string_view text);
// The candidate nearest to `name` (edit distance at most 2, or a third of its length), for an
// "unknown key 'x' (did you mean 'y'?)"; nothing when none is close.
std::optional<std::string> closest_name(std::string_view name,
                                        std::initializer_list<std::string_view> candidates);
std::optional<std::string> closest_name(std::string_view name,
                                        const std::vector<std::string>& candidates);
// The first n characters of a user's value for an error message, printable ASCII only.
std::string quote_value(std::string_view text, std::size_t n = 40);

}  // namespace staygo
