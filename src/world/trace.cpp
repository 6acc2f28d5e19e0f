#include "world/trace.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <istream>
#include <iterator>
#include <ostream>
#include <stdexcept>
#include <string>

#include "core/splitmix64.hpp"
#include "core/text.hpp"
#include "world/world.hpp"

namespace staygo::world {

Trace::Trace(int day_count, int poi_count) : day_count_(day_count), poi_count_(poi_count) {
  if (day_count < 0 || poi_count < 0)
    throw std::logic_error(fmt::format("Trace({} days, {} POIs)", day_count, poi_count));
  events_.assign(static_cast<std::size_t>(day_count) * static_cast<std::size_t>(poi_count) * 24, 0);
}

Trace generate_trace(const World& world, std::uint64_t seed) {
  // paper-setup §4: one draw per (day, poi, hour), in exactly this loop order.
  SplitMix64 rng(seed);
  Trace trace(world.day_count(), world.poi_count());
  for (int day = 0; day < world.day_count(); ++day)
    for (int poi = 1; poi <= world.poi_count(); ++poi)
      for (int hour = 0; hour < 24; ++hour)
        trace.set_event(day, poi, hour, rng.next_unit() < world.p(day, poi, hour));
  return trace;
}

void write_trace_csv(std::ostream& out, const Trace& trace) {
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf), "day,poi,hour,event\n");
  for (int day = 0; day < trace.day_count(); ++day)
    for (int poi = 1; poi <= trace.poi_count(); ++poi)
      for (int hour = 0; hour < 24; ++hour)
        fmt::format_to(std::back_inserter(buf), "{},{},{},{}\n", day, poi, hour,
                       trace.event(day, poi, hour) ? 1 : 0);
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

namespace {

struct Row {
  int day, poi, hour;
  bool event;
  int line;
};

// Far beyond any experiment; a typo like day 1e9 must not allocate gigabytes.
constexpr long long kMaxDays = 100000;
constexpr long long kMaxPois = 100000;
constexpr long long kMaxCells = 200'000'000;

}  // namespace

Expected<Trace> parse_trace_csv(std::istream& in, const std::string& source) {
  std::string line;
  int line_no = 0;
  bool header_seen = false;
  std::vector<Row> rows;
  int max_day = -1, max_poi = 0;
  static constexpr const char* kNames[4] = {"day", "poi", "hour", "event"};
  while (std::getline(in, line)) {
    ++line_no;
    const auto t = trim(line_no == 1 ? skip_bom(line) : std::string_view(line));
    if (t.empty()) continue;
    const auto fields = split_csv(t);
    if (!header_seen) {
      if (fields.size() != 4 || fields[0] != "day" || fields[1] != "poi" || fields[2] != "hour" ||
          fields[3] != "event")
        return Error{
            ErrorCode::invalid_input,
            fmt::format("{}:{}: expected the header 'day,poi,hour,event'", source, line_no)};
      header_seen = true;
      continue;
    }
    if (fields.size() != 4)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: expected 4 fields day,poi,hour,event, got {}", source,
                               line_no, fields.size())};
    long long v[4];
    for (int f = 0; f < 4; ++f) {
      const auto x = parse_int(fields[static_cast<std::size_t>(f)]);
      if (!x)
        return Error{ErrorCode::invalid_input,
                     fmt::format("{}:{}: {} is not a whole number: '{}'", source, line_no,
                                 kNames[f], quote_value(fields[static_cast<std::size_t>(f)]))};
      v[f] = *x;
    }
    if (v[0] < 0 || v[0] >= kMaxDays)
      return Error{ErrorCode::invalid_input, fmt::format("{}:{}: day {} is outside 0..{}", source,
                                                         line_no, v[0], kMaxDays - 1)};
    if (v[1] < 1 || v[1] > kMaxPois)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: poi {} is outside 1..{}", source, line_no, v[1], kMaxPois)};
    if (v[2] < 0 || v[2] > 23)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: hour {} is outside 0..23", source, line_no, v[2])};
    if (v[3] != 0 && v[3] != 1)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: event {} is not 0 or 1", source, line_no, v[3])};
    rows.push_back({static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]),
                    v[3] == 1, line_no});
    max_day = std::max(max_day, rows.back().day);
    max_poi = std::max(max_poi, rows.back().poi);
  }
  if (!header_seen)
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: empty: expected the header 'day,poi,hour,event'", source)};
  if (rows.empty())
    return Error{ErrorCode::invalid_input, fmt::format("{}: no rows after the header", source)};
  const long long cells = (max_day + 1LL) * max_poi * 24;
  if (cells > kMaxCells)
    return Error{
        ErrorCode::invalid_input,
        fmt::format("{}: a grid of {} days x {} POIs is too large", source, max_day + 1, max_poi)};
  Trace trace(max_day + 1, max_poi);
  // The line that gave each cell, 0 while none has: duplicates and gaps are both errors.
  std::vector<int> given(static_cast<std::size_t>(cells), 0);
  auto cell = [&](int day, int poi, int hour) {
    return (static_cast<std::size_t>(day) * static_cast<std::size_t>(max_poi) +
            static_cast<std::size_t>(poi - 1)) *
               24 +
           static_cast<std::size_t>(hour);
  };
  for (const auto& r : rows) {
    auto& g = given[cell(r.day, r.poi, r.hour)];
    if (g != 0)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: day {}, poi {}, hour {} is given twice (first on line {})",
                               source, r.line, r.day, r.poi, r.hour, g)};
    g = r.line;
    trace.set_event(r.day, r.poi, r.hour, r.event);
  }
  for (int day = 0; day <= max_day; ++day)
    for (int poi = 1; poi <= max_poi; ++poi)
      for (int hour = 0; hour < 24; ++hour)
        if (given[cell(day, poi, hour)] == 0)
          // The line named is where the row belongs in the written order.
          return Error{
              ErrorCode::invalid_input,
              fmt::format(
                  "{}:{}: missing the row for day {}, poi {}, hour {} (the trace spans days 0..{}, "
                  "POIs 1..{})",
                  source, cell(day, poi, hour) + 2, day, poi, hour, max_day, max_poi)};
  return trace;
}

}  // namespace staygo::world
