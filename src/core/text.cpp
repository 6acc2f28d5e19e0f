#include "core/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>

namespace staygo {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split_csv(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::optional<double> parse_double(std::string_view s) {
  s = trim(s);
  if (s.empty()) return std::nullopt;
  if (s.front() == '+') {
    s.remove_prefix(1);
    if (s.empty() || s.front() == '-') return std::nullopt;  // "+-3"
  }
  double value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

namespace {

// Digits with an optional sign: a whole number, however large.
bool looks_whole(std::string_view s) {
  s = trim(s);
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) s.remove_prefix(1);
  return !s.empty() && s.find_first_not_of("0123456789") == std::string_view::npos;
}

template <typename Int>
std::optional<Int> parse_integer(std::string_view s) {
  s = trim(s);
  if (s.empty()) return std::nullopt;
  if (s.front() == '+') {
    s.remove_prefix(1);
    if (s.empty() || s.front() == '-' || s.front() == '+') return std::nullopt;  // "+-3"
  }
  Int value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return value;
}

}  // namespace

std::optional<long long> parse_int(std::string_view s) { return parse_integer<long long>(s); }

std::optional<unsigned long long> parse_uint(std::string_view s) {
  if (!trim(s).empty() && trim(s).front() == '-') return std::nullopt;
  return parse_integer<unsigned long long>(s);
}

Expected<long long> parse_int_in(std::string_view s, long long lo, long long hi) {
  const auto v = parse_int(s);
  if (!v) {
    if (looks_whole(s))
      return Error{ErrorCode::invalid_input,
                   fmt::format("{} is outside {}..{}", quote_value(trim(s)), lo, hi)};
    return Error{ErrorCode::invalid_input,
                 fmt::format("'{}' is not a whole number", quote_value(trim(s)))};
  }
  if (*v < lo || *v > hi)
    return Error{ErrorCode::invalid_input, fmt::format("{} is outside {}..{}", *v, lo, hi)};
  return *v;
}

Expected<double> parse_double_in(std::string_view s, double lo, double hi) {
  const auto v = parse_double(s);
  if (!v)
    return Error{ErrorCode::invalid_input,
                 fmt::format("'{}' is not a finite number", quote_value(trim(s)))};
  if (!(*v >= lo && *v <= hi))
    return Error{ErrorCode::invalid_input, fmt::format("{:g} is outside [{:g}, {:g}]", *v, lo, hi)};
  return *v;
}

std::string_view skip_bom(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
}

namespace {
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

template <typename Range>
std::optional<std::string> closest_in(std::string_view name, const Range& candidates) {
  if (name.size() > 64) return std::nullopt;  // not a typo of a key; and bounded work
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = std::string(c);
    }
  }
  return best;
}
}  // namespace

std::optional<std::string> closest_name(std::string_view name,
                                        std::initializer_list<std::string_view> candidates) {
  return closest_in(name, candidates);
}
std::optional<std::string> closest_name(std::string_view name,
                                        const std::vector<std::string>& candidates) {
  return closest_in(name, candidates);
}

std::string quote_value(std::string_view text, std::size_t n) {
  std::string out;
  for (const char c : text.substr(0, n)) {
    const auto u = static_cast<unsigned char>(c);
    out += u >= 0x20 && u < 0x7f ? c : '?';
  }
  if (text.size() > n) out += "...";
  return out;
}

Expected<IntRange> parse_int_range(std::string_view text, int lo, int hi) {
  const auto t = trim(text);
  // A leading '-' would be a negative number, so look for the separator after the first char.
  const auto dash = t.size() > 1 ? t.find('-', 1) : std::string_view::npos;
  const auto a_text = t.substr(0, dash);
  const auto b_text = dash == std::string_view::npos ? a_text : t.substr(dash + 1);
  if (!looks_whole(a_text) || !looks_whole(b_text))
    return Error{ErrorCode::invalid_input,
                 fmt::format("'{}' is not a range A-B of whole numbers", quote_value(text))};
  // Checked on the full value (long long, or more digits than that: outside too).
  auto a = parse_int_in(a_text, lo, hi);
  if (!a)
    return Error{ErrorCode::invalid_input,
                 fmt::format("range '{}': {}", quote_value(text), a.error().message)};
  auto b = parse_int_in(b_text, lo, hi);
  if (!b)
    return Error{ErrorCode::invalid_input,
                 fmt::format("range '{}': {}", quote_value(text), b.error().message)};
  if (*a > *b)
    return Error{ErrorCode::invalid_input,
                 fmt::format("range '{}' is empty: {} > {}", quote_value(text), *a, *b)};
  return IntRange{static_cast<int>(*a), static_cast<int>(*b)};
}

Expected<double> parse_clock(std::string_view text) {
  const auto t = trim(text);
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const auto colon = t.find(':', start);
    parts.push_back(t.substr(start, colon - start));
    if (colon == std::string_view::npos) break;
    start = colon + 1;
  }
  const auto bad = Error{ErrorCode::invalid_input,
                         fmt::format("'{}' is not a clock time HH:MM or HH:MM:SS", text)};
  if (parts.size() < 2 || parts.size() > 3) return bad;
  const auto h = parse_int(parts[0]);
  const auto m = parse_int(parts[1]);
  const auto s = parts.size() == 3 ? parse_double(parts[2]) : std::optional<double>(0.0);
  if (!h || !m || !s || *h < 0 || *h > 23 || *m < 0 || *m > 59 || *s < 0 || *s >= 60) return bad;
  return static_cast<double>(*h * 3600 + *m * 60) + *s;
}

std::string format_clock(double clock_s, int decimals) {
  // Beyond ~3e5 years a clock is not a time of day (and the tick count would overflow).
  if (!std::isfinite(clock_s) || std::fabs(clock_s) > 1e13) return fmt::format("{:g}s", clock_s);
  const double scale = std::pow(10.0, decimals);
  const auto ticks = static_cast<long long>(std::llround(clock_s * scale));
  const long long whole = ticks / static_cast<long long>(scale);
  const long long frac = ticks % static_cast<long long>(scale);
  const long long h = (whole / 3600) % 24;
  const long long m = (whole / 60) % 60;
  const long long s = whole % 60;
  if (decimals <= 0) return fmt::format("{:02}:{:02}:{:02}", h, m, s);
  return fmt::format("{:02}:{:02}:{:02}.{:0{}}", h, m, s, frac, decimals);
}

namespace {

// 10^k for the decimals the fast path of append_fixed takes.
constexpr std::array<std::uint64_t, 10> kPowersOfTen{
    1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000};

// append_fixed's exact path: value = m 2^e (m < 2^53) times 10^decimals is formed in 128-bit
// integers and rounded to the nearest whole number, ties to even, as to_chars and fmt round the
// exact binary value; then written as digits. False (nothing written) unless decimals is 0..9, the
// value is finite and normal, and the rounded result fits in 64 bits: the caller's general path
// takes those.
bool append_fixed_exact(std::string& out, double value, int decimals) {
  __extension__ using U128 = unsigned __int128;
  if (decimals < 0 || decimals >= static_cast<int>(kPowersOfTen.size())) return false;
  std::uint64_t bits = 0;
  static_assert(sizeof bits == sizeof value);
  std::memcpy(&bits, &value, sizeof bits);
  const auto biased_exponent = static_cast<int>((bits >> 52) & 0x7FF);
  if (biased_exponent == 0 || biased_exponent == 0x7FF) return false;  // 0, subnormal, inf, NaN
  const std::uint64_t mantissa = (bits & ((std::uint64_t{1} << 52) - 1)) | (std::uint64_t{1} << 52);
  const int exponent = biased_exponent - 1075;  // value = mantissa * 2^exponent
  const std::uint64_t scale = kPowersOfTen[static_cast<std::size_t>(decimals)];
  const U128 scaled = static_cast<U128>(mantissa) * scale;  // < 2^83
  U128 rounded = 0;
  if (exponent >= 0) {
    if (exponent > 40) return false;
    rounded = scaled << exponent;
  } else {
    const int shift = -exponent;
    if (shift > 126) return false;
    const U128 one = 1;
    rounded = scaled >> shift;
    const U128 rest = scaled & ((one << shift) - 1);
    const U128 half = one << (shift - 1);
    if (rest > half || (rest == half && (rounded & 1) != 0)) ++rounded;
  }
  if ((rounded >> 64) != 0) return false;
  const auto units = static_cast<std::uint64_t>(rounded);
  char buffer[48];
  char* end = buffer;
  if (bits >> 63) *end++ = '-';
  end = std::to_chars(end, buffer + sizeof buffer, units / scale).ptr;
  if (decimals > 0) {
    *end++ = '.';
    std::uint64_t fraction = units % scale;
    for (int k = decimals - 1; k >= 0; --k) {
      end[k] = static_cast<char>('0' + fraction % 10);
      fraction /= 10;
    }
    end += decimals;
  }
  out.append(buffer, end);
  return true;
}

}  // namespace

void append_fixed(std::string& out, double value, int decimals) {
  if (append_fixed_exact(out, value, decimals)) return;
  char buffer[64];
  const auto [end, ec] =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  if (ec == std::errc()) {
    out.append(buffer, end);
  } else {  // too long for the buffer (|value| near 1e50 or more): fmt sizes its own
    fmt::format_to(std::back_inserter(out), "{:.{}f}", value, decimals);
  }
}

void append_int(std::string& out, long long value) {
  char buffer[24];  // 19 digits and a sign
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  out.append(buffer, end);
}

int hour_of_far(double clock_s) {
  // In doubles, so a huge clock cannot overflow a conversion; exact for whole hours.
  if (!std::isfinite(clock_s)) return 0;
  const double h = std::fmod(std::floor(clock_s / 3600.0), 24.0);
  return static_cast<int>(h < 0 ? h + 24.0 : h);
}

}  // namespace staygo
