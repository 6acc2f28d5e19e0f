#pragma once
// A trace (paper-setup §4): for every day, POI and hour, whether a detection event occurs.
// Generated from a World with SplitMix64(seed), one draw per (day, poi, hour) in that loop
// order, event iff draw < p; saved and loaded as CSV "day,poi,hour,event".
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/expected.hpp"

namespace staygo::world {

class World;

class Trace {
 public:
  Trace() = default;
  Trace(int day_count, int poi_count);

  int day_count() const { return day_count_; }
  int poi_count() const { return poi_count_; }
  bool event(int day, int poi, int hour) const { return events_[index(day, poi, hour)] != 0; }
  void set_event(int day, int poi, int hour, bool event) { events_[index(day, poi, hour)] = event; }
  bool operator==(const Trace&) const = default;

 private:
  std::size_t index(int day, int poi, int hour) const {
    return (static_cast<std::size_t>(day) * static_cast<std::size_t>(poi_count_) +
            static_cast<std::size_t>(poi - 1)) *
               24 +
           static_cast<std::size_t>(hour);
  }
  int day_count_ = 0;
  int poi_count_ = 0;
  std::vector<std::uint8_t> events_;
};

Trace generate_trace(const World& world, std::uint64_t seed);

void write_trace_csv(std::ostream& out, const Trace& trace);
// Every (day, poi, hour) of the grid it spans must appear exactly once.
Expected<Trace> parse_trace_csv(std::istream& in, const std::string& source);

}  // namespace staygo::world
