#pragma once
// The settings model: every setting staygo has (the mission's task times, the learner's, the
// experiments') is declared ONCE, with its name, unit, range or choices, default and a
// one-line description, as ns-3 declares an object's attributes (TypeId::AddAttribute: name,
// help text, initial value, accessor, checker). Every front end goes through the declaration:
//
//   TOML (app/setup.cpp)           a typed node  -> Schema::set(s, "memory", value)
//   command line (cli/settings_options.cpp)  text -> Schema::set(s, "memory", Value{"inf"})
//   experience store (storage/store_settings.cpp)  a column -> Schema::set(...)
//   --help, Python bindings, sweeps  Schema::fields() (each Info) and set by name from a string
//
// so a bad value is refused with the same words wherever it comes from; only the prefix that
// says where ("setup.toml:12: learning.memory: ", "--memory: ") differs.
//
// A setting's default is its struct member's initialiser (the one place it is written); the
// schema reads it from a default-constructed struct for --help and the listings.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "core/expected.hpp"

namespace staygo::settings {

// A value as a front end holds it before the model checks it: a TOML node, an SQLite column or
// an option's text (text is read by the setting's kind: "12", "inf", "tree", "8,12,inf").
struct Value {
  using List = std::vector<Value>;
  std::variant<bool, std::int64_t, double, std::string, List> data;

  Value(std::string text) : data(std::move(text)) {}    // NOLINT(google-explicit-constructor)
  Value(const char* text) : data(std::string(text)) {}  // NOLINT(google-explicit-constructor)
  Value(std::int64_t number) : data(number) {}          // NOLINT(google-explicit-constructor)
  Value(double number) : data(number) {}                // NOLINT(google-explicit-constructor)
  explicit Value(bool flag) : data(flag) {}
  explicit Value(List items) : data(std::move(items)) {}
};
// The value as it is written in a file or on a command line ("12", "0.2", "tree", "8,12,inf").
std::string to_text(const Value& value);

enum class Kind {
  number,   // a finite real in [min, max], in `unit`
  count,    // a whole number in [min, max]; with `infinite` also the word "inf"
  choice,   // one of `choices`
  text,     // free text (a file name, a world name)
  numbers,  // a list of `number`
  counts,   // a list of `count`
};

struct Info {
  std::string name{};         // as in the TOML section and the store: "memory", "proc_time_s"
  std::string option{};       // the command-line option: "--memory" (empty: none)
  std::string unit{};         // "s", "entries", "%" (empty: none)
  std::string description{};  // one line, for --help and the listings
  Kind kind = Kind::number;
  double min = 0;
  double max = 0;
  bool min_open = false;  // number: min itself is outside ("(0, 1)": a probability never 0)
  bool max_open = false;  // number: max itself is outside
  bool infinite = false;  // count: "inf" allowed (read as nullopt)
  std::vector<std::string> choices{};  // choice
  std::string default_text{};          // filled from the struct's initialiser

  // "Experience memory H per (POI, hour) [entries; 1..1000000 or inf; default 12]".
  std::string help() const;
  // "1..1000000 or inf", "[0, 86400] s", "(0, 1)", "linear | tree | bayes", "text".
  std::string range_text() const;
};

// Checks `value` against `info`; the message says what is wrong without saying where, so each
// front end prefixes its location. A count's range is checked before any conversion: no value
// wraps or is clamped.
Expected<double> check_number(const Info& info, const Value& value);
Expected<std::optional<std::int64_t>> check_count(const Info& info, const Value& value);
Expected<std::size_t> check_choice(const Info& info, const Value& value);  // index in choices
Expected<std::string> check_text(const Info& info, const Value& value);
// An element list: a TOML array, or comma-separated text.
Expected<Value::List> check_list(const Info& info, const Value& value);

// For a typed front end (TOML): the value's type is the setting's. A number or a count given
// as text ("10" in quotes) is refused, but a count that may be "inf" is text too ("12",
// "inf", as config/paper.toml writes memory); a list must be an array, its items typed alike.
// The command line has only text: it does not call this.
Status check_type(const Info& info, const Value& value);

// " (did you mean 'memory'?)" or "": core/text.hpp's closest_name, the one did-you-mean every
// reader uses (world TOML, setup TOML, options, commands).
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

// One declared setting bound to a member of S.
template <typename S>
struct Field {
  Info info;
  std::function<Status(S&, const Value&)> set;
  std::function<Value(const S&)> get;
};

// The declarations of one struct's settings (one TOML section).
template <typename S>
class Schema {
 public:
  Schema(std::string section, std::vector<Field<S>> fields)
      : section_(std::move(section)), fields_(std::move(fields)) {
    const S defaults{};
    for (auto& f : fields_) f.info.default_text = to_text(f.get(defaults));
  }

  const std::string& section() const { return section_; }
  const std::vector<Field<S>>& fields() const { return fields_; }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& f : fields_) out.push_back(f.info.name);
    return out;
  }
  const Field<S>* find(std::string_view name) const {
    for (const auto& f : fields_)
      if (f.info.name == name) return &f;
    return nullptr;
  }

  // Sets one setting by name. Errors: "unknown setting 'x' in [learning] (did you mean ...)"
  // or the value's refusal, without a location.
  Status set(S& s, std::string_view name, const Value& value) const {
    const auto* f = find(name);
    if (!f)
      return Error{ErrorCode::invalid_input, "unknown setting '" + std::string(name) + "' in [" +
                                                 section_ + "]" + did_you_mean(name, names())};
    return f->set(s, value);
  }
  // The current value as text ("12", "inf", "tree"), or nullopt for an unknown name.
  std::optional<std::string> text(const S& s, std::string_view name) const {
    const auto* f = find(name);
    if (!f) return std::nullopt;
    return to_text(f->get(s));
  }
  // Every setting of s within its declaration (for values built in code, or stored):
  // "memory: 0 is outside 1..1000000 or inf".
  Status validate(const S& s) const {
    S copy = s;
    for (const auto& f : fields_)
      if (auto ok = f.set(copy, f.get(s)); !ok) return ok.error().prefixed(f.info.name);
    return Ok{};
  }

 private:
  std::string section_;
  std::vector<Field<S>> fields_;
};

// ---- declaring fields --------------------------------------------------------------------

template <typename S>
Field<S> number(Info info, double S::*member) {
  info.kind = Kind::number;
  return {info,
          [member, info](S& s, const Value& v) -> Status {
            auto x = check_number(info, v);
            if (!x) return x.error();
            s.*member = *x;
            return Ok{};
          },
          [member](const S& s) { return Value(s.*member); }};
}

// A whole number member (int, std::uint64_t, ...): min and max must fit the member's type.
template <typename S, typename I>
Field<S> count(Info info, I S::*member) {
  info.kind = Kind::count;
  info.infinite = false;
  return {info,
          [member, info](S& s, const Value& v) -> Status {
            auto x = check_count(info, v);
            if (!x) return x.error();
            s.*member = static_cast<I>(**x);  // within [min, max], which fits I
            return Ok{};
          },
          [member](const S& s) { return Value(static_cast<std::int64_t>(s.*member)); }};
}

// A count where "inf" means unbounded (nullopt).
template <typename S>
Field<S> count_or_inf(Info info, std::optional<int> S::*member) {
  info.kind = Kind::count;
  info.infinite = true;
  return {info,
          [member, info](S& s, const Value& v) -> Status {
            auto x = check_count(info, v);
            if (!x) return x.error();
            s.*member = *x ? std::optional<int>(static_cast<int>(**x)) : std::nullopt;
            return Ok{};
          },
          [member](const S& s) {
            const auto& m = s.*member;
            return m ? Value(static_cast<std::int64_t>(*m)) : Value("inf");
          }};
}

template <typename S, typename E>
Field<S> choice(Info info, E S::*member, std::vector<std::pair<std::string, E>> choices) {
  info.kind = Kind::choice;
  info.choices.clear();
  for (const auto& c : choices) info.choices.push_back(c.first);
  return {info,
          [member, info, choices](S& s, const Value& v) -> Status {
            auto i = check_choice(info, v);
            if (!i) return i.error();
            s.*member = choices[*i].second;
            return Ok{};
          },
          [member, choices](const S& s) {
            for (const auto& c : choices)
              if (c.second == s.*member) return Value(c.first);
            // A value outside this declaration's subset (a store's policy 'wait'): its own name.
            if constexpr (requires(E e) { to_string(e); })
              return Value(std::string(to_string(s.*member)));
            return Value("?");
          }};
}

template <typename S>
Field<S> text(Info info, std::string S::*member) {
  info.kind = Kind::text;
  return {info,
          [member, info](S& s, const Value& v) -> Status {
            auto t = check_text(info, v);
            if (!t) return t.error();
            s.*member = std::move(*t);
            return Ok{};
          },
          [member](const S& s) { return Value(s.*member); }};
}

template <typename S>
Field<S> numbers(Info info, std::vector<double> S::*member) {
  info.kind = Kind::numbers;
  return {info,
          [member, info](S& s, const Value& v) -> Status {
            auto items = check_list(info, v);
            if (!items) return items.error();
            std::vector<double> out;
            for (const auto& item : *items) out.push_back(std::get<double>(item.data));
            s.*member = std::move(out);
            return Ok{};
          },
          [member](const S& s) {
            Value::List out;
            for (double x : s.*member) out.emplace_back(x);
            return Value(std::move(out));
          }};
}

// A list of counts.
template <typename S>
Field<S> counts(Info info, std::vector<int> S::*member) {
  info.kind = Kind::counts;
  return {info,
          [member, info](S& s, const Value& v) -> Status {
            auto items = check_list(info, v);
            if (!items) return items.error();
            std::vector<int> out;
            for (const auto& item : *items)
              out.push_back(static_cast<int>(std::get<std::int64_t>(item.data)));
            s.*member = std::move(out);
            return Ok{};
          },
          [member](const S& s) {
            Value::List out;
            for (int x : s.*member) out.emplace_back(static_cast<std::int64_t>(x));
            return Value(std::move(out));
          }};
}

// A list of counts or "inf" (nullopt).
template <typename S>
Field<S> counts_or_inf(Info info, std::vector<std::optional<int>> S::*member) {
  info.kind = Kind::counts;
  info.infinite = true;
  return {info,
          [member, info](S& s, const Value& v) -> Status {
            auto items = check_list(info, v);
            if (!items) return items.error();
            std::vector<std::optional<int>> out;
            for (const auto& item : *items) {
              if (std::holds_alternative<std::string>(item.data))
                out.emplace_back(std::nullopt);
              else
                out.emplace_back(static_cast<int>(std::get<std::int64_t>(item.data)));
            }
            s.*member = std::move(out);
            return Ok{};
          },
          [member](const S& s) {
            Value::List out;
            for (const auto& m : s.*member)
              out.push_back(m ? Value(static_cast<std::int64_t>(*m)) : Value("inf"));
            return Value(std::move(out));
          }};
}

// The fields of an inner struct's schema, as fields of the struct holding it (a section
// inside a larger setup): the same declarations, reached through `member`.
template <typename S, typename Inner>
std::vector<Field<S>> nest(const Schema<Inner>& inner, Inner S::*member) {
  std::vector<Field<S>> out;
  for (const auto& f : inner.fields()) {
    out.push_back({f.info,
                   [set = f.set, member](S& s, const Value& v) { return set(s.*member, v); },
                   [get = f.get, member](const S& s) { return get(s.*member); }});
  }
  return out;
}

}  // namespace staygo::settings
