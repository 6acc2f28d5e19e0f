// The TOML world format (src/world/README.md): regions, then ordered rules that paint the
// probability table; a later rule overrides an earlier one where they overlap.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "core/limits.hpp"
#include "core/text.hpp"
#include "mission/plan.hpp"
#include "world/world.hpp"

namespace staygo::world {

namespace {

class Reader {
 public:
  Reader(std::string source, const mission::Plan& plan) : source_(std::move(source)), plan_(plan) {}

  Error error(const toml::source_region& where, const std::string& key,
              const std::string& what) const {
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}:{}: {}: {}", source_, where.begin.line, key, what)};
  }

  // Only the listed keys; a misspelt key would otherwise be ignored silently.
  Status check_keys(const toml::table& table, const std::string& path,
                    std::initializer_list<std::string_view> allowed) const {
    for (auto&& [key, node] : table) {
      if (std::find(allowed.begin(), allowed.end(), key.str()) != allowed.end()) continue;
      std::string list;
      for (auto a : allowed) list += fmt::format("{}{}", list.empty() ? "" : ", ", a);
      const auto close = closest_name(key.str(), allowed);
      return error(key.source(),
                   path.empty() ? std::string(key.str()) : path + "." + std::string(key.str()),
                   close ? fmt::format("unknown key (did you mean '{}'?)", *close)
                         : fmt::format("unknown key (expected one of: {})", list));
    }
    return Ok{};
  }

  // A number in [0, 1], or the name of a declared parameter (its value as set).
  Expected<double> probability(const toml::node& node, const std::string& key) const {
    if (const auto* name = node.as_string()) {
      const auto it = parameters_.find(name->get());
      if (it != parameters_.end()) return it->second;
      std::vector<std::string> names;
      for (const auto& [declared, unused] : parameters_) names.push_back(declared);
      const auto close = closest_name(name->get(), names);
      return error(node.source(), key,
                   names.empty() ? fmt::format("'{}' is not a number, and the world declares no "
                                               "[parameters]",
                                               quote_value(name->get()))
                                 : fmt::format("unknown parameter '{}'{}", quote_value(name->get()),
                                               close ? fmt::format(" (did you mean '{}'?)", *close)
                                                     : fmt::format(" (parameters: {})",
                                                                   fmt::join(names, ", "))));
    }
    std::optional<double> p;
    if (node.is_integer()) p = static_cast<double>(node.as_integer()->get());
    if (node.is_floating_point()) p = node.as_floating_point()->get();
    if (!p) return error(node.source(), key, "expected a number or a parameter's name");
    if (!(*p >= 0.0 && *p <= 1.0))
      return error(node.source(), key, fmt::format("probability {} is outside [0, 1]", *p));
    return *p;
  }

  // [parameters]: name = probability, or name = { value = p, description = "..." }. `values`
  // then replaces declared defaults; a name the file does not declare is refused.
  Expected<std::vector<WorldParameter>> read_parameters(const toml::node* node,
                                                        const WorldParameterValues& values) {
    std::vector<WorldParameter> out;
    if (node) {
      const auto* table = node->as_table();
      if (!table)
        return error(node->source(), "parameters",
                     "expected a table: [parameters] high = 0.6, low = { value = 0.1, "
                     "description = \"...\" }");
      for (auto&& [key, value] : *table) {
        const std::string at = fmt::format("parameters.{}", key.str());
        WorldParameter parameter{std::string(key.str()), 0, ""};
        const toml::node* p_node = &value;
        if (const auto* detail = value.as_table()) {
          if (auto s = check_keys(*detail, at, {"value", "description"}); !s) return s.error();
          p_node = detail->get("value");
          if (!p_node) return error(detail->source(), at, "value: missing");
          if (const auto* d = detail->get("description")) {
            if (!d->is_string()) return error(d->source(), at + ".description", "expected text");
            parameter.description = d->as_string()->get();
          }
        }
        if (p_node->is_string())
          return error(p_node->source(), at, "a parameter's value is a number in [0, 1]");
        auto p = probability(*p_node, at);
        if (!p) return p.error();
        parameter.value = *p;
        out.push_back(std::move(parameter));
      }
    }
    for (const auto& value : values) {
      // Not a structured binding: clang 14 refuses one captured by the lambda below.
      const std::string& name = value.first;
      const double v = value.second;
      auto it = std::find_if(out.begin(), out.end(),
                             [&](const WorldParameter& p) { return p.name == name; });
      if (it == out.end()) {
        std::vector<std::string> names;
        names.reserve(out.size());
        for (const auto& p : out) names.push_back(p.name);
        const auto close = closest_name(name, names);
        return Error{
            ErrorCode::invalid_input,
            fmt::format("{}: world parameter '{}' is not declared{}", source_, quote_value(name),
                        close ? fmt::format(" (did you mean '{}'?)", *close)
                        : names.empty()
                            ? std::string(" (the world has no [parameters])")
                            : fmt::format(" (parameters: {})", fmt::join(names, ", ")))};
      }
      if (!(v >= 0.0 && v <= 1.0))
        return Error{
            ErrorCode::invalid_input,
            fmt::format("{}: world parameter '{}': {} is outside [0, 1]", source_, name, v)};
      it->value = v;
    }
    for (const auto& p : out) parameters_[p.name] = p.value;
    return out;
  }

  Expected<double> number(const toml::node& node, const std::string& key) const {
    if (node.is_integer()) return static_cast<double>(node.as_integer()->get());
    if (node.is_floating_point()) {
      const double v = node.as_floating_point()->get();
      if (std::isfinite(v)) return v;
      return error(node.source(), key, fmt::format("{} is not a finite number of metres", v));
    }
    return error(node.source(), key, "expected a number");
  }

  // An integer, a string of comma-separated ranges ("1-20, 46-50"), or an array of those;
  // every value must lie in [lo, hi].
  Expected<std::vector<int>> int_set(const toml::node& node, const std::string& key,
                                     const char* what, int lo, int hi) const {
    std::set<int> values;
    auto add_range = [&](const toml::node& n, long long first, long long last) -> Status {
      if (first < lo || last > hi) {
        const long long bad = first < lo ? first : last;
        // For POIs the bound is the plan's size, so say so.
        const bool poi = std::string_view(what) == "POI";
        return error(n.source(), key,
                     poi ? fmt::format("POI {} is outside the plan (POIs {}..{})", bad, lo, hi)
                         : fmt::format("{} {} is outside {}..{}", what, bad, lo, hi));
      }
      for (long long v = first; v <= last; ++v) values.insert(static_cast<int>(v));
      return Ok{};
    };
    auto add = [&](const toml::node& n) -> Status {
      if (n.is_integer()) {
        const auto v = n.as_integer()->get();
        return add_range(n, v, v);
      }
      if (n.is_string()) {
        for (auto part : split_csv(n.as_string()->get())) {
          // int bounds here (no wrapping); add_range then names the plan's or the day's bound.
          const auto range = parse_int_range(part);
          if (!range) return error(n.source(), key, range.error().message);
          if (auto s = add_range(n, range->first, range->last); !s) return s;
        }
        return Ok{};
      }
      return error(n.source(), key,
                   fmt::format("expected {}s as a number, a range string like \"21-45\", or an "
                               "array of those",
                               what));
    };
    if (const auto* array = node.as_array()) {
      for (const auto& element : *array)
        if (auto s = add(element); !s) return s.error();
    } else if (auto s = add(node); !s) {
      return s.error();
    }
    if (values.empty()) return error(node.source(), key, fmt::format("no {} given", what));
    return std::vector<int>(values.begin(), values.end());
  }

  Expected<std::vector<int>> rectangle(const toml::table& table, const std::string& path) const {
    double bounds[4];
    static constexpr const char* kKeys[4] = {"x_min_m", "x_max_m", "y_min_m", "y_max_m"};
    for (int i = 0; i < 4; ++i) {
      const auto* node = table.get(kKeys[i]);
      if (!node)
        return error(table.source(), path,
                     fmt::format("a rectangle needs x_min_m, x_max_m, y_min_m and y_max_m ({} is "
                                 "missing)",
                                 kKeys[i]));
      auto v = number(*node, path + "." + kKeys[i]);
      if (!v) return v.error();
      bounds[i] = *v;
    }
    if (bounds[0] > bounds[1] || bounds[2] > bounds[3])
      return error(table.source(), path, "empty rectangle (a minimum exceeds its maximum)");
    std::vector<int> pois;
    for (std::size_t i = 0; i < plan_.pois.size(); ++i) {
      const auto& p = plan_.pois[i];
      if (p.x_m >= bounds[0] && p.x_m <= bounds[1] && p.y_m >= bounds[2] && p.y_m <= bounds[3])
        pois.push_back(static_cast<int>(i) + 1);
    }
    if (pois.empty())
      return error(table.source(), path, "the rectangle contains no POI of the plan");
    return pois;
  }

  Expected<std::vector<int>> region(const toml::node& node, const std::string& path) const {
    const auto* table = node.as_table();
    if (!table)
      return error(node.source(), path,
                   "expected a table: { pois = \"21-45\" } or { x_min_m = .., x_max_m = .., "
                   "y_min_m = .., y_max_m = .. }");
    if (auto s = check_keys(*table, path, {"pois", "x_min_m", "x_max_m", "y_min_m", "y_max_m"}); !s)
      return s.error();
    if (const auto* pois = table->get("pois")) {
      if (table->size() != 1)
        return error(table->source(), path, "give either pois or a rectangle, not both");
      return int_set(*pois, path + ".pois", "POI", 1, poi_count());
    }
    return rectangle(*table, path);
  }

  int poi_count() const { return static_cast<int>(plan_.pois.size()); }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  const mission::Plan& plan_;
  WorldParameterValues parameters_;  // declared, with the values set
};

}  // namespace

namespace {

// One rule's cells: its POIs, hours and (without a schedule) days.
struct RuleCells {
  std::vector<int> pois, hours, days;
  double p = 0;
};

using RegionMap = std::map<std::string, std::vector<int>, std::less<>>;

// Reads the rules at `path` (an array of tables). `allow_days`: whether a rule may name its
// days (not under a day schedule, whose keyframes give the days).
Expected<std::vector<RuleCells>> read_rules(const Reader& r, const toml::node& node,
                                            const std::string& path, const RegionMap& regions,
                                            int day_count, bool allow_days) {
  const auto* rules = node.as_array();
  if (!rules) return r.error(node.source(), path, "expected an array of tables [[" + path + "]]");
  std::vector<int> all_pois(static_cast<std::size_t>(r.poi_count()));
  for (int i = 0; i < r.poi_count(); ++i) all_pois[static_cast<std::size_t>(i)] = i + 1;
  std::vector<RuleCells> out;
  for (std::size_t i = 0; i < rules->size(); ++i) {
    const auto& rule_node = *rules->get(i);
    const std::string at = fmt::format("{}[{}]", path, i);
    const auto* rule = rule_node.as_table();
    if (!rule) return r.error(rule_node.source(), at, "expected a table");
    if (!allow_days) {
      if (const auto* d = rule->get("days"))
        return r.error(d->source(), at + ".days",
                       "not allowed with [[keyframes]]: the day schedule gives the days");
    }
    if (auto s = r.check_keys(*rule, at, {"pois", "region", "hours", "days", "probability"}); !s)
      return s.error();
    RuleCells cells;
    const auto* p_node = rule->get("probability");
    if (!p_node) return r.error(rule->source(), at, "probability: missing");
    auto p = r.probability(*p_node, at + ".probability");
    if (!p) return p.error();
    cells.p = *p;

    // No pois and no region: every POI of the plan.
    cells.pois = all_pois;
    const auto* pois_node = rule->get("pois");
    const auto* region_node = rule->get("region");
    if (pois_node && region_node)
      return r.error(rule->source(), at, "give either pois or region, not both");
    if (pois_node) {
      auto set = r.int_set(*pois_node, at + ".pois", "POI", 1, r.poi_count());
      if (!set) return set.error();
      cells.pois = std::move(*set);
    } else if (region_node) {
      if (!region_node->is_string())
        return r.error(region_node->source(), at + ".region", "expected a region name");
      const auto it = regions.find(region_node->as_string()->get());
      if (it == regions.end()) {
        std::vector<std::string> names;
        for (const auto& [region_name, unused] : regions) names.push_back(region_name);
        const auto close = closest_name(region_node->as_string()->get(), names);
        return r.error(
            region_node->source(), at + ".region",
            fmt::format("unknown region '{}'{}", quote_value(region_node->as_string()->get()),
                        close ? fmt::format(" (did you mean '{}'?)", *close) : ""));
      }
      cells.pois = it->second;
    }
    if (const auto* h = rule->get("hours")) {
      auto set = r.int_set(*h, at + ".hours", "hour", 0, 23);
      if (!set) return set.error();
      cells.hours = std::move(*set);
    } else {
      for (int h = 0; h < 24; ++h) cells.hours.push_back(h);
    }
    if (const auto* d = rule->get("days")) {
      auto set = r.int_set(*d, at + ".days", "day", 0, day_count - 1);
      if (!set) return set.error();
      cells.days = std::move(*set);
    } else {
      for (int d = 0; d < day_count; ++d) cells.days.push_back(d);
    }
    out.push_back(std::move(cells));
  }
  return out;
}

// A table of one day: (poi - 1) * 24 + hour.
using DayTable = std::vector<double>;

void paint(DayTable& table, const std::vector<RuleCells>& rules) {
  for (const auto& rule : rules)
    for (int poi : rule.pois)
      for (int hour : rule.hours)
        table[static_cast<std::size_t>(poi - 1) * 24 + static_cast<std::size_t>(hour)] = rule.p;
}

enum class Interpolation { step, linear, cosine };

struct Keyframe {
  int day = 0;
  DayTable table;
};

// The day schedule (src/world/README.md): keyframes held (step) or interpolated between
// (linear, or cosine: a half cosine from one keyframe to the next), optionally repeating
// with a period. Day d of a periodic schedule is day d mod period of one cycle, whose last
// keyframe moves toward the first keyframe of the next cycle.
void apply_schedule(World& world, const std::vector<Keyframe>& keys, Interpolation how,
                    std::optional<int> period) {
  const int poi_count = world.poi_count();
  auto set_day = [&](int day, const DayTable& a, const DayTable& b, double s) {
    for (int poi = 1; poi <= poi_count; ++poi)
      for (int hour = 0; hour < 24; ++hour) {
        const auto i = static_cast<std::size_t>(poi - 1) * 24 + static_cast<std::size_t>(hour);
        // s = 0 exactly at a keyframe (and always for step): its value, bit for bit.
        world.set_p(day, poi, hour, s == 0.0 ? a[i] : a[i] + (b[i] - a[i]) * s);
      }
  };
  const auto m = keys.size();
  for (int day = 0; day < world.day_count(); ++day) {
    const int phase = period ? day % *period : day;
    // The segment [from, to) holding phase, in the (periodically extended) keyframe list.
    const Keyframe* from = nullptr;
    const Keyframe* to = nullptr;
    int from_day = 0;
    int to_day = 0;
    // The last keyframe on or before phase (keyframe days increase): a binary search, since a
    // periodic schedule may have as many keyframes as days.
    const auto after = std::upper_bound(keys.begin(), keys.end(), phase,
                                        [](int d, const Keyframe& key) { return d < key.day; });
    if (after != keys.begin()) from = &*(after - 1);
    if (from == nullptr) {  // before the first keyframe
      if (!period) {
        set_day(day, keys.front().table, keys.front().table, 0.0);
        continue;
      }
      from = &keys.back();
      from_day = keys.back().day - *period;
      to = &keys.front();
      to_day = keys.front().day;
    } else {
      from_day = from->day;
      const auto k = static_cast<std::size_t>(from - keys.data());
      if (k + 1 < m) {
        to = &keys[k + 1];
        to_day = to->day;
      } else if (period) {
        to = &keys.front();
        to_day = keys.front().day + *period;
      }
    }
    if (to == nullptr || how == Interpolation::step || phase == from_day) {
      set_day(day, from->table, from->table, 0.0);
      continue;
    }
    const double t = static_cast<double>(phase - from_day) / static_cast<double>(to_day - from_day);
    constexpr double kPi = 3.14159265358979323846;
    const double s = how == Interpolation::linear ? t : (1.0 - std::cos(kPi * t)) / 2.0;
    set_day(day, from->table, to->table, s);
  }
}

}  // namespace

Expected<World> parse_world_toml(std::istream& in, const std::string& source,
                                 const mission::Plan& plan, const WorldParameterValues& values) {
  const std::string text_read(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>{});
  const std::string_view text = skip_bom(text_read);
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}:{}: invalid TOML: {}", source, e.source().begin.line,
                             quote_value(e.description(), 120))};
  }
  Reader r(source, plan);
  if (auto s = r.check_keys(root, "",
                            {"name", "days", "default_probability", "parameters", "regions",
                             "rules", "schedule", "keyframes"});
      !s)
    return s.error();
  auto parameters = r.read_parameters(root.get("parameters"), values);
  if (!parameters) return parameters.error();

  std::string name = std::filesystem::path(source).stem().string();
  if (const auto* node = root.get("name")) {
    if (!node->is_string()) return r.error(node->source(), "name", "expected a string");
    name = node->as_string()->get();
  }

  const auto* days_node = root.get("days");
  if (!days_node)
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: days: missing (the number of days)", source)};
  if (!days_node->is_integer() || days_node->as_integer()->get() < 1 ||
      days_node->as_integer()->get() > limits::kMaxDays)
    return r.error(days_node->source(), "days",
                   fmt::format("expected a whole number of days, 1..{}", limits::kMaxDays));
  const int day_count = static_cast<int>(days_node->as_integer()->get());
  if (static_cast<std::int64_t>(day_count) * r.poi_count() * 24 > limits::kMaxWorldCells)
    return r.error(days_node->source(), "days",
                   fmt::format("{} days x {} POIs x 24 hours is more than the {} probabilities a "
                               "world may have",
                               day_count, r.poi_count(), limits::kMaxWorldCells));

  double initial = 0.0;
  if (const auto* node = root.get("default_probability")) {
    auto p = r.probability(*node, "default_probability");
    if (!p) return p.error();
    initial = *p;
  }

  RegionMap regions;
  if (const auto* node = root.get("regions")) {
    const auto* table = node->as_table();
    if (!table) return r.error(node->source(), "regions", "expected a table of regions");
    for (auto&& [key, value] : *table) {
      auto pois = r.region(value, fmt::format("regions.{}", key.str()));
      if (!pois) return pois.error();
      regions.emplace(std::string(key.str()), std::move(*pois));
    }
  }

  const auto* keyframes_node = root.get("keyframes");
  const auto* schedule_node = root.get("schedule");
  if (schedule_node && !keyframes_node)
    return r.error(schedule_node->source(), "schedule",
                   "a day schedule needs [[keyframes]] (each with a day and its rules)");

  std::vector<RuleCells> rules;
  if (const auto* node = root.get("rules")) {
    auto read = read_rules(r, *node, "rules", regions, day_count, keyframes_node == nullptr);
    if (!read) return read.error();
    rules = std::move(*read);
  }

  World world(name, day_count, r.poi_count(), initial);
  world.set_parameters(std::move(*parameters));
  if (!keyframes_node) {
    for (const auto& rule : rules)
      for (int day : rule.days)
        for (int poi : rule.pois)
          for (int hour : rule.hours) world.set_p(day, poi, hour, rule.p);
    return world;
  }

  // A day schedule: interpolation and period first, since the period bounds the keyframes.
  Interpolation how = Interpolation::step;
  std::optional<int> period;
  const toml::node* period_node = nullptr;
  if (schedule_node) {
    const auto* table = schedule_node->as_table();
    if (!table)
      return r.error(schedule_node->source(), "schedule",
                     "expected a table: [schedule] interpolation = \"step\", period_days = 14");
    if (auto s = r.check_keys(*table, "schedule", {"interpolation", "period_days"}); !s)
      return s.error();
    if (const auto* node = table->get("interpolation")) {
      const auto* value = node->as_string();
      const std::string v = value ? value->get() : std::string();
      if (v == "step") {
        how = Interpolation::step;
      } else if (v == "linear") {
        how = Interpolation::linear;
      } else if (v == "cosine") {
        how = Interpolation::cosine;
      } else {
        const auto close = value ? closest_name(v, {"step", "linear", "cosine"}) : std::nullopt;
        return r.error(node->source(), "schedule.interpolation",
                       close ? fmt::format("unknown interpolation '{}' (did you mean '{}'?)",
                                           quote_value(v), *close)
                             : "expected \"step\", \"linear\" or \"cosine\"");
      }
    }
    if ((period_node = table->get("period_days"))) {
      if (!period_node->is_integer() || period_node->as_integer()->get() < 1 ||
          period_node->as_integer()->get() > limits::kMaxDays)
        return r.error(period_node->source(), "schedule.period_days",
                       fmt::format("expected a whole number of days, 1..{}", limits::kMaxDays));
      period = static_cast<int>(period_node->as_integer()->get());
    }
  }

  const auto* keyframes = keyframes_node->as_array();
  if (!keyframes || keyframes->empty())
    return r.error(keyframes_node->source(), "keyframes",
                   "expected one or more tables [[keyframes]] with a day and rules");
  std::vector<Keyframe> keys;
  for (std::size_t i = 0; i < keyframes->size(); ++i) {
    const auto& key_node = *keyframes->get(i);
    const std::string at = fmt::format("keyframes[{}]", i);
    const auto* key = key_node.as_table();
    if (!key) return r.error(key_node.source(), at, "expected a table");
    if (auto s = r.check_keys(*key, at, {"day", "rules"}); !s) return s.error();
    const auto* day_node = key->get("day");
    if (!day_node) return r.error(key->source(), at, "day: missing");
    // A periodic schedule's keyframes are bounded by the period (checked below), others by
    // the world's days.
    const long long last_day = period ? limits::kMaxDays : day_count - 1;
    if (!day_node->is_integer() || day_node->as_integer()->get() < 0 ||
        day_node->as_integer()->get() > last_day)
      return r.error(day_node->source(), at + ".day",
                     fmt::format("expected a day 0..{}", last_day));
    const int day = static_cast<int>(day_node->as_integer()->get());
    if (!keys.empty() && day <= keys.back().day)
      return r.error(day_node->source(), at + ".day",
                     fmt::format("day {} does not come after the previous keyframe's day {} "
                                 "(keyframe days must increase)",
                                 day, keys.back().day));
    if (static_cast<std::int64_t>(i + 1) * r.poi_count() * 24 > limits::kMaxWorldCells)
      return r.error(key_node.source(), at,
                     fmt::format("{} keyframes x {} POIs x 24 hours is more than the {} "
                                 "probabilities a world may have",
                                 i + 1, r.poi_count(), limits::kMaxWorldCells));
    Keyframe frame{day, DayTable(static_cast<std::size_t>(r.poi_count()) * 24, initial)};
    paint(frame.table, rules);  // the rules shared by every keyframe first
    if (const auto* own = key->get("rules")) {
      auto read = read_rules(r, *own, at + ".rules", regions, day_count, false);
      if (!read) return read.error();
      paint(frame.table, *read);
    }
    keys.push_back(std::move(frame));
  }
  if (period && keys.back().day >= *period)
    return r.error(period_node->source(), "schedule.period_days",
                   fmt::format("a period of {} days is shorter than the keyframes (the last is on "
                               "day {}; the period must exceed it)",
                               *period, keys.back().day));
  apply_schedule(world, keys, how, period);
  return world;
}

}  // namespace staygo::world
