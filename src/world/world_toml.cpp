// The TOML world format (src/world/README.md): regions, then ordered rules that paint the
// probability table; a later rule overrides an earlier one where they overlap.
#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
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
    return Error{fmt::format("{}:{}: {}: {}", source_, where.begin.line, key, what)};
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

  Expected<double> probability(const toml::node& node, const std::string& key) const {
    std::optional<double> p;
    if (node.is_integer()) p = static_cast<double>(node.as_integer()->get());
    if (node.is_floating_point()) p = node.as_floating_point()->get();
    if (!p) return error(node.source(), key, "expected a number");
    if (!(*p >= 0.0 && *p <= 1.0))
      return error(node.source(), key, fmt::format("probability {} is outside [0, 1]", *p));
    return *p;
  }

  Expected<double> number(const toml::node& node, const std::string& key) const {
    if (node.is_integer()) return static_cast<double>(node.as_integer()->get());
    if (node.is_floating_point()) return node.as_floating_point()->get();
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
          const auto range = parse_int_range(part, lo, hi);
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
};

}  // namespace

Expected<World> parse_world_toml(std::istream& in, const std::string& source,
                                 const mission::Plan& plan) {
  const std::string text_read(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>{});
  const std::string_view text = skip_bom(text_read);
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    return Error{fmt::format("{}:{}: invalid TOML: {}", source, e.source().begin.line,
                             quote_value(e.description(), 120))};
  }
  const Reader r(source, plan);
  if (auto s = r.check_keys(root, "", {"name", "days", "default_probability", "regions", "rules"});
      !s)
    return s.error();

  std::string name = std::filesystem::path(source).stem().string();
  if (const auto* node = root.get("name")) {
    if (!node->is_string()) return r.error(node->source(), "name", "expected a string");
    name = node->as_string()->get();
  }

  const auto* days_node = root.get("days");
  if (!days_node) return Error{fmt::format("{}: days: missing (the number of days)", source)};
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

  std::map<std::string, std::vector<int>, std::less<>> regions;
  if (const auto* node = root.get("regions")) {
    const auto* table = node->as_table();
    if (!table) return r.error(node->source(), "regions", "expected a table of regions");
    for (auto&& [key, value] : *table) {
      auto pois = r.region(value, fmt::format("regions.{}", key.str()));
      if (!pois) return pois.error();
      regions.emplace(std::string(key.str()), std::move(*pois));
    }
  }

  World world(name, day_count, r.poi_count(), initial);
  std::vector<int> all_pois(static_cast<std::size_t>(r.poi_count()));
  for (int i = 0; i < r.poi_count(); ++i) all_pois[static_cast<std::size_t>(i)] = i + 1;

  if (const auto* node = root.get("rules")) {
    const auto* rules = node->as_array();
    if (!rules) return r.error(node->source(), "rules", "expected an array of tables [[rules]]");
    for (std::size_t i = 0; i < rules->size(); ++i) {
      const auto& rule_node = *rules->get(i);
      const std::string path = fmt::format("rules[{}]", i);
      const auto* rule = rule_node.as_table();
      if (!rule) return r.error(rule_node.source(), path, "expected a table");
      if (auto s = r.check_keys(*rule, path, {"pois", "region", "hours", "days", "probability"});
          !s)
        return s.error();
      const auto* p_node = rule->get("probability");
      if (!p_node) return r.error(rule->source(), path, "probability: missing");
      auto p = r.probability(*p_node, path + ".probability");
      if (!p) return p.error();

      // No pois and no region: every POI of the plan.
      std::vector<int> pois = all_pois;
      const auto* pois_node = rule->get("pois");
      const auto* region_node = rule->get("region");
      if (pois_node && region_node)
        return r.error(rule->source(), path, "give either pois or region, not both");
      if (pois_node) {
        auto set = r.int_set(*pois_node, path + ".pois", "POI", 1, r.poi_count());
        if (!set) return set.error();
        pois = std::move(*set);
      } else if (region_node) {
        if (!region_node->is_string())
          return r.error(region_node->source(), path + ".region", "expected a region name");
        const auto it = regions.find(region_node->as_string()->get());
        if (it == regions.end()) {
          std::vector<std::string> names;
          for (const auto& [region_name, unused] : regions) names.push_back(region_name);
          const auto close = closest_name(region_node->as_string()->get(), names);
          return r.error(
              region_node->source(), path + ".region",
              fmt::format("unknown region '{}'{}", quote_value(region_node->as_string()->get()),
                          close ? fmt::format(" (did you mean '{}'?)", *close) : ""));
        }
        pois = it->second;
      }
      std::vector<int> hours, days;
      if (const auto* h = rule->get("hours")) {
        auto set = r.int_set(*h, path + ".hours", "hour", 0, 23);
        if (!set) return set.error();
        hours = std::move(*set);
      } else {
        for (int h = 0; h < 24; ++h) hours.push_back(h);
      }
      if (const auto* d = rule->get("days")) {
        auto set = r.int_set(*d, path + ".days", "day", 0, day_count - 1);
        if (!set) return set.error();
        days = std::move(*set);
      } else {
        for (int d = 0; d < day_count; ++d) days.push_back(d);
      }
      for (int day : days)
        for (int poi : pois)
          for (int hour : hours) world.set_p(day, poi, hour, *p);
    }
  }
  return world;
}

}  // namespace staygo::world
