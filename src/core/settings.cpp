#include "core/settings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/text.hpp"

namespace staygo::settings {

namespace {

// Doubles in messages and help: shortest round-trip form, never 309 digits of 1e308.
std::string num(double x) {
  if (std::abs(x) >= 1e15 || (x != 0 && std::abs(x) < 1e-4)) return fmt::format("{:g}", x);
  return fmt::format("{}", x);
}

std::string quoted(const Value& v) {
  if (std::holds_alternative<std::string>(v.data))
    return fmt::format("'{}'", std::get<std::string>(v.data));
  return to_text(v);
}

bool all_digits(std::string_view t) {
  if (!t.empty() && (t.front() == '-' || t.front() == '+')) t.remove_prefix(1);
  return !t.empty() && std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

std::string to_text(const Value& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          return std::to_string(v);
        } else if constexpr (std::is_same_v<T, double>) {
          return num(v);
        } else if constexpr (std::is_same_v<T, std::string>) {
          return v;
        } else {
          std::string out;
          for (const auto& item : v) {
            if (!out.empty()) out += ',';
            out += to_text(item);
          }
          return out;
        }
      },
      value.data);
}

std::string Info::range_text() const {
  const std::string u = unit.empty() ? "" : " " + unit;
  switch (kind) {
    case Kind::number:
    case Kind::numbers:
      return fmt::format("{}{}, {}{}{}", min_open ? '(' : '[', num(min), num(max),
                         max_open ? ')' : ']', u);
    case Kind::count:
    case Kind::counts:
      return fmt::format(
          "{}..{}{}{}", static_cast<std::int64_t>(min),
          max >= 9.2e18 ? std::numeric_limits<std::int64_t>::max() : static_cast<std::int64_t>(max),
          infinite ? " or inf" : "", u);
    case Kind::choice: {
      std::string out;
      for (const auto& c : choices) {
        if (!out.empty()) out += " | ";
        out += c;
      }
      return out;
    }
    case Kind::text:
      return "text";
  }
  return "";
}

std::string Info::help() const {
  std::string extra;
  if (kind == Kind::numbers || kind == Kind::counts) extra = "comma-separated; ";
  if (kind == Kind::text) {
    return fmt::format("{} [{}default '{}']", description, extra, default_text);
  }
  return fmt::format("{} [{}{}; default {}]", description, extra, range_text(),
                     default_text.empty() ? "none" : default_text);
}

Expected<double> check_number(const Info& info, const Value& value) {
  double x = 0;
  if (const auto* i = std::get_if<std::int64_t>(&value.data)) {
    x = static_cast<double>(*i);
  } else if (const auto* d = std::get_if<double>(&value.data)) {
    x = *d;
  } else if (const auto* t = std::get_if<std::string>(&value.data)) {
    const auto parsed = parse_double(*t);  // refuses nan and inf
    if (!parsed)
      return Error{ErrorCode::invalid_input,
                   fmt::format("'{}' is not a finite number (expected {})", *t, info.range_text())};
    x = *parsed;
  } else {
    return Error{ErrorCode::invalid_input,
                 fmt::format("{} is not a number (expected {})", quoted(value), info.range_text())};
  }
  if (!std::isfinite(x))
    return Error{ErrorCode::invalid_input,
                 fmt::format("{} is not a finite number (expected {})", num(x), info.range_text())};
  if (x < info.min || x > info.max || (info.min_open && x == info.min) ||
      (info.max_open && x == info.max))
    return Error{ErrorCode::invalid_input,
                 fmt::format("{} is outside {}", num(x), info.range_text())};
  return x;
}

Expected<std::optional<std::int64_t>> check_count(const Info& info, const Value& value) {
  const auto outside = [&](const std::string& shown) {
    return Error{ErrorCode::invalid_input,
                 fmt::format("{} is outside {}", shown, info.range_text())};
  };
  std::int64_t n = 0;
  if (const auto* i = std::get_if<std::int64_t>(&value.data)) {
    n = *i;
  } else if (const auto* t = std::get_if<std::string>(&value.data)) {
    const auto s = trim(*t);
    if (info.infinite && s == "inf") return std::optional<std::int64_t>{};
    const auto parsed = parse_int(s);
    if (!parsed) {
      // Digits that do not fit 64 bits are out of range, not wrapped.
      if (all_digits(s)) return outside(std::string(s));
      return Error{ErrorCode::invalid_input,
                   fmt::format("'{}' is not a whole number (expected {})", *t, info.range_text())};
    }
    n = static_cast<std::int64_t>(*parsed);
  } else {
    return Error{ErrorCode::invalid_input, fmt::format("{} is not a whole number (expected {})",
                                                       quoted(value), info.range_text())};
  }
  // min and max are whole numbers within 2^53, so the comparison in double is exact enough:
  // compare as integers where they fit.
  const auto lo = static_cast<std::int64_t>(info.min);
  const auto hi = info.max >= 9.2e18 ? std::numeric_limits<std::int64_t>::max()
                                     : static_cast<std::int64_t>(info.max);
  if (n < lo || n > hi) return outside(std::to_string(n));
  return std::optional<std::int64_t>{n};
}

Expected<std::size_t> check_choice(const Info& info, const Value& value) {
  // Exactly a choice: 'learned ' is a typo, as the CLI's choices always refused it.
  const auto* t = std::get_if<std::string>(&value.data);
  const std::string given = t ? *t : to_text(value);
  for (std::size_t i = 0; i < info.choices.size(); ++i)
    if (info.choices[i] == given) return i;
  return Error{ErrorCode::invalid_input,
               fmt::format("'{}' is not one of {}{}", given, info.range_text(),
                           did_you_mean(given, info.choices))};
}

Expected<std::string> check_text(const Info& info, const Value& value) {
  (void)info;
  const auto* t = std::get_if<std::string>(&value.data);
  if (!t)
    return Error{ErrorCode::invalid_input,
                 fmt::format("{} is not text (write it in quotes)", quoted(value))};
  return *t;
}

Expected<Value::List> check_list(const Info& info, const Value& value) {
  Value::List items;
  if (const auto* list = std::get_if<Value::List>(&value.data)) {
    items = *list;
  } else if (const auto* t = std::get_if<std::string>(&value.data)) {
    for (auto part : split_csv(*t))
      if (!part.empty()) items.emplace_back(std::string(part));
  } else {
    items.push_back(value);
  }
  Value::List out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto fail = [&](const Error& e) { return e.prefixed(fmt::format("item {}", i + 1)); };
    if (info.kind == Kind::numbers) {
      auto x = check_number(info, items[i]);
      if (!x) return fail(x.error());
      out.emplace_back(*x);
    } else {
      auto n = check_count(info, items[i]);
      if (!n) return fail(n.error());
      out.push_back(*n ? Value(**n) : Value("inf"));
    }
  }
  if (out.empty())
    return Error{ErrorCode::invalid_input,
                 fmt::format("an empty list (expected {})", info.range_text())};
  return out;
}

Status check_type(const Info& info, const Value& value) {
  const auto* text = std::get_if<std::string>(&value.data);
  switch (info.kind) {
    case Kind::number:
    case Kind::count:
      if (text && !info.infinite)
        return Error{
            ErrorCode::invalid_input,
            fmt::format("'{}' is text, not a {} (write it without quotes; expected {})", *text,
                        info.kind == Kind::number ? "number" : "whole number", info.range_text())};
      return Ok{};
    case Kind::numbers:
    case Kind::counts: {
      const auto* list = std::get_if<Value::List>(&value.data);
      if (!list)
        return Error{ErrorCode::invalid_input,
                     fmt::format("{} is not a list (write [a, b, ...]; items {})", quoted(value),
                                 info.range_text())};
      Info item = info;
      item.kind = info.kind == Kind::numbers ? Kind::number : Kind::count;
      for (std::size_t i = 0; i < list->size(); ++i)
        if (auto ok = check_type(item, (*list)[i]); !ok)
          return ok.error().prefixed(fmt::format("item {}", i + 1));
      return Ok{};
    }
    case Kind::choice:
    case Kind::text:
      return Ok{};  // their checks refuse anything but text
  }
  return Ok{};
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  const auto c = closest_name(name, candidates);
  return c ? fmt::format(" (did you mean '{}'?)", *c) : std::string();
}

}  // namespace staygo::settings
