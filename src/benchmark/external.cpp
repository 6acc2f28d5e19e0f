#include "benchmark/external.hpp"

#include <fmt/format.h>

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "core/input_file.hpp"
#include "core/limits.hpp"
#include "core/text.hpp"

namespace staygo::benchmark {

namespace {

// A mission longer than a day is no mission: the bound keeps a typo from passing as a time.
constexpr double kMaxMissionTime_s = 86400.0;
constexpr std::array<std::string_view, 5> kRequired = {"world", "scenario", "trace", "day",
                                                       "mission_time_s"};

std::optional<std::size_t> column_of(const std::vector<std::string_view>& header,
                                     std::string_view name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (trim(header[i]) == name) return i;
  return std::nullopt;
}

}  // namespace

Expected<ExternalMissions> read_external_missions(const std::string& csv_file) {
  auto text = read_input_file(csv_file, "external missions");
  if (!text) return text.error();
  std::string_view rest = *text;
  int line_no = 0;
  auto next_line = [&]() -> std::optional<std::string_view> {
    while (!rest.empty()) {
      const auto end = rest.find('\n');
      std::string_view line = rest.substr(0, end);
      rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (!trim(line).empty()) return line;
    }
    return std::nullopt;
  };
  const auto header_line = next_line();
  if (!header_line)
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: empty file (a header line is needed)", csv_file)};
  const auto header = split_csv(*header_line);
  std::array<std::size_t, kRequired.size()> at{};
  for (std::size_t i = 0; i < kRequired.size(); ++i) {
    const auto c = column_of(header, kRequired[i]);
    if (!c)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: no column '{}' (needed: world,scenario,trace,day,"
                               "mission_time_s)",
                               csv_file, line_no, kRequired[i])};
    at[i] = *c;
  }
  const auto penalty_at = column_of(header, "daily_penalty_s");
  const auto go_at = column_of(header, "go_count");
  const auto events_at = column_of(header, "event_count");
  const auto reset_at = column_of(header, "reset");

  ExternalMissions missions;
  while (const auto line = next_line()) {
    const auto fields = split_csv(*line);
    if (fields.size() != header.size())
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: {} fields, the header has {}", csv_file, line_no,
                               fields.size(), header.size())};
    auto where = [&](std::string_view column) {
      return fmt::format("{}:{}: {}", csv_file, line_no, column);
    };
    const auto world = std::string(trim(fields[at[0]]));
    const auto scenario = std::string(trim(fields[at[1]]));
    if (world.empty()) return Error{ErrorCode::invalid_input, where("world") + ": empty"};
    if (scenario.empty()) return Error{ErrorCode::invalid_input, where("scenario") + ": empty"};
    const auto trace = parse_int_in(trim(fields[at[2]]), 0, kIntMax);
    if (!trace) return trace.error().prefixed(where("trace"));
    const auto day = parse_int_in(trim(fields[at[3]]), 0, limits::kMaxDays - 1);
    if (!day) return day.error().prefixed(where("day"));
    const auto time = parse_double_in(trim(fields[at[4]]), 0, kMaxMissionTime_s);
    if (!time) return time.error().prefixed(where("mission_time_s"));
    if (*time <= 0)
      return Error{ErrorCode::invalid_input,
                   where("mission_time_s") + ": a mission takes more than 0 s"};
    ExternalMission m;
    m.mission_time_s = *time;
    m.line = line_no;
    if (penalty_at) {
      const auto v = parse_double_in(trim(fields[*penalty_at]), 0, kMaxMissionTime_s);
      if (!v) return v.error().prefixed(where("daily_penalty_s"));
      m.daily_penalty_s = *v;
    }
    if (go_at) {
      const auto v = parse_int_in(trim(fields[*go_at]), 0, limits::kMaxPois);
      if (!v) return v.error().prefixed(where("go_count"));
      m.go_count = static_cast<int>(*v);
    }
    if (events_at) {
      const auto v = parse_int_in(trim(fields[*events_at]), 0, limits::kMaxPois);
      if (!v) return v.error().prefixed(where("event_count"));
      m.event_count = static_cast<int>(*v);
    }
    if (reset_at) {
      const auto v = parse_int_in(trim(fields[*reset_at]), 0, 1);
      if (!v) return v.error().prefixed(where("reset"));
      m.reset = *v == 1;
    }
    ExternalKey key{world, scenario, static_cast<int>(*trace), static_cast<int>(*day)};
    const auto [it, added] = missions.emplace(key, m);
    if (!added)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: world {}, scenario {}, trace {}, day {} is given twice "
                               "(first on line {})",
                               csv_file, line_no, world, scenario, *trace, *day, it->second.line)};
  }
  return missions;
}

}  // namespace staygo::benchmark
