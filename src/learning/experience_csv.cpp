#include "learning/experience_csv.hpp"

#include <fmt/core.h>
#include <fmt/ostream.h>

#include <istream>
#include <ostream>

#include "core/limits.hpp"
#include "core/text.hpp"

namespace staygo::learning {

Expected<std::vector<Entry>> parse_experience_csv(std::istream& in, const std::string& source) {
  std::string line;
  int line_number = 0;
  bool with_mission = false;
  bool header_seen = false;
  std::vector<Entry> entries;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view text = trim(line_number == 1 ? skip_bom(line) : std::string_view(line));
    if (text.empty()) continue;
    const auto fields = split_csv(text);
    const auto where = [&] { return fmt::format("{}:{}", source, line_number); };
    if (!header_seen) {
      std::vector<std::string_view> names;
      names.reserve(fields.size());
      for (auto f : fields) names.push_back(trim(f));
      const bool three =
          names.size() == 3 && names[0] == "poi" && names[1] == "hour" && names[2] == "event";
      const bool four = names.size() == 4 && names[0] == "poi" && names[1] == "hour" &&
                        names[2] == "event" && names[3] == "mission";
      if (!three && !four)
        return Error{
            ErrorCode::invalid_input,
            fmt::format("{}: header must be 'poi,hour,event' (or with ',mission'), got '{}'",
                        where(), quote_value(text))};
      with_mission = four;
      header_seen = true;
      continue;
    }
    const std::size_t expected = with_mission ? 4 : 3;
    if (fields.size() != expected)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}: {} fields, expected {}", where(), fields.size(), expected)};
    const auto poi = parse_int(fields[0]);
    if (!poi)
      return Error{ErrorCode::invalid_input, fmt::format("{}: poi '{}' is not a whole number",
                                                         where(), quote_value(fields[0]))};
    if (*poi < 1 || *poi > limits::kMaxPois)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}: poi {} is outside 1..{}", where(), *poi, limits::kMaxPois)};
    const auto hour = parse_int(fields[1]);
    if (!hour)
      return Error{ErrorCode::invalid_input, fmt::format("{}: hour '{}' is not a whole number",
                                                         where(), quote_value(fields[1]))};
    if (*hour < 0 || *hour > 23)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}: hour {} is outside 0-23", where(), *hour)};
    const auto event = parse_int(fields[2]);
    if (!event || (*event != 0 && *event != 1))
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}: event '{}' is not 0 or 1", where(), quote_value(fields[2]))};
    std::int64_t mission = 0;
    if (with_mission) {
      const auto m = parse_int(fields[3]);
      if (!m || *m < 0)
        return Error{ErrorCode::invalid_input,
                     fmt::format("{}: mission '{}' is not a whole number >= 0", where(),
                                 quote_value(fields[3]))};
      if (!entries.empty() && *m < entries.back().mission)
        return Error{ErrorCode::invalid_input,
                     fmt::format("{}: mission {} comes after mission {} (oldest first)", where(),
                                 *m, entries.back().mission)};
      mission = *m;
    }
    entries.push_back(Entry{static_cast<int>(*poi), static_cast<int>(*hour), *event == 1, mission});
  }
  if (!header_seen)
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: empty file (no header 'poi,hour,event')", source)};
  return entries;
}

void write_experience_csv(std::ostream& out, std::span<const Entry> entries, bool with_mission) {
  out << (with_mission ? "poi,hour,event,mission\n" : "poi,hour,event\n");
  for (const Entry& e : entries) {
    if (with_mission) {
      fmt::print(out, "{},{},{},{}\n", e.poi, e.hour, e.event ? 1 : 0, e.mission);
    } else {
      fmt::print(out, "{},{},{}\n", e.poi, e.hour, e.event ? 1 : 0);
    }
  }
}

}  // namespace staygo::learning
