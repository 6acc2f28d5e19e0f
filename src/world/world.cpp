#include "world/world.hpp"

#include "core/input_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <system_error>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/text.hpp"
#include "mission/plan.hpp"
#include "world/builtin_worlds.hpp"

namespace staygo::world {

World::World(std::string name, int day_count, int poi_count, double initial)
    : name_(std::move(name)), day_count_(day_count), poi_count_(poi_count) {
  if (day_count < 0 || poi_count < 0)
    throw std::logic_error(fmt::format("World({} days, {} POIs)", day_count, poi_count));
  table_.assign(static_cast<std::size_t>(day_count) * static_cast<std::size_t>(poi_count) * 24,
                initial);
}

void World::set_p(int day, int poi, int hour, double probability) {
  // Callers (the TOML reader, tests) validate their input; a bad index here is a bug.
  if (day < 0 || day >= day_count_ || poi < 1 || poi > poi_count_ || hour < 0 || hour > 23 ||
      !(probability >= 0.0 && probability <= 1.0))
    throw std::logic_error(
        fmt::format("World::set_p(day {}, poi {}, hour {}, p {})", day, poi, hour, probability));
  table_[index(day, poi, hour)] = probability;
}

int World::change_day() const {
  const auto per_day = static_cast<std::ptrdiff_t>(poi_count_) * 24;
  for (int day = 1; day < day_count_; ++day) {
    const auto first = table_.begin() + day * per_day;
    if (!std::equal(first, first + per_day, table_.begin())) return day;
  }
  return -1;
}

World World::extended(int day_count) const {
  if (day_count <= day_count_) return *this;
  World out(name_, day_count, poi_count_);
  const auto per_day = static_cast<std::size_t>(poi_count_) * 24;
  std::copy(table_.begin(), table_.end(), out.table_.begin());
  for (int day = day_count_; day < day_count; ++day)
    std::copy(
        table_.end() - static_cast<std::ptrdiff_t>(per_day), table_.end(),
        out.table_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(day) * per_day));
  return out;
}

Expected<World> builtin_world(const std::string& name) {
  return load_world(name, mission::paper_plan());
}

Expected<World> load_world(const std::string& name_or_path, const mission::Plan& plan,
                           const WorldParameterValues& values) {
  if (const auto builtin = builtin_world_text(name_or_path)) {
    std::istringstream in{std::string(builtin->toml)};
    return parse_world_toml(in, std::string(builtin->source), plan, values);
  }
  std::error_code ec;
  if (!std::filesystem::exists(name_or_path, ec))
    return Error{ErrorCode::not_found,
                 fmt::format("{}: cannot open the world file (built-in worlds: {})", name_or_path,
                             fmt::join(builtin_world_names(), ", "))};
  auto text = read_input_file(name_or_path, "world");
  if (!text) return text.error();
  std::istringstream in(*text);
  return parse_world_toml(in, name_or_path, plan, values);
}

Expected<std::pair<std::string, double>> parse_parameter_assignment(std::string_view text) {
  const auto eq = text.find('=');
  const auto name = trim(text.substr(0, eq == std::string_view::npos ? 0 : eq));
  if (eq == std::string_view::npos || name.empty())
    return Error{ErrorCode::invalid_input,
                 fmt::format("'{}' is not NAME=VALUE (e.g. high=0.7)", quote_value(text))};
  const auto value_text = trim(text.substr(eq + 1));
  const auto value = parse_double(value_text);
  if (!value || !(*value >= 0.0 && *value <= 1.0))
    return Error{ErrorCode::invalid_input, fmt::format("{}: '{}' is not a probability in [0, 1]",
                                                       name, quote_value(value_text))};
  return std::pair<std::string, double>{std::string(name), *value};
}

}  // namespace staygo::world
