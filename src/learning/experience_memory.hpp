#pragma once
// The experience memory (paper §V-B, paper-setup §5): entries <poi, hour, event>, one per visited
// POI per mission, kept in creation order. For each (poi, hour) only the H most recent entries are
// kept (H = nullopt: all). Training data for a mission are the entries of its context: the
// plan's POIs and the hours from hour(t_start) to hour(t_start + opT).
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/expected.hpp"
#include "core/text.hpp"
#include "learning/regressor.hpp"

namespace staygo::learning {

struct Observation {
  int poi = 0;   // >= 1
  int hour = 0;  // 0..23
  bool event = false;
};

struct Entry {
  int poi = 0;
  int hour = 0;
  bool event = false;
  std::int64_t mission = 0;  // sequence number of the mission that recorded it (0, 1, ...)
  bool operator==(const Entry&) const = default;
};

// Hours of day from hour(start) to hour(start + op_time), wrapping past midnight; all 24 if
// the span covers a day. In visiting order.
std::vector<int> context_hours(double start_clock_s, double op_time_s);

struct ContextFilter {
  IntRange pois{1, 1};
  std::vector<int> hours;  // any order; duplicates ignored
};

// Rows for a Regressor: features (poi, hour) as numbers, target the event (0/1), weight the
// number of entries the row stands for.
struct TrainingSet {
  Matrix features;  // n x 2
  Vector targets;
  Vector weights;
  Eigen::Index rows() const { return features.rows(); }
  double entries() const { return weights.sum(); }
};

class ExperienceMemory {
 public:
  // per_key_limit: H >= 1, nullopt = infinite.
  explicit ExperienceMemory(std::optional<int> per_key_limit = std::nullopt);

  std::optional<int> per_key_limit() const { return limit_; }
  // Records one mission's observations as the next mission (its sequence number is returned).
  std::int64_t record_mission(std::span<const Observation> observations);
  // Replaces the content with stored entries (oldest first), applying H. Entries must have
  // poi >= 1, hour 0..23 and non-decreasing mission numbers.
  Status load(std::span<const Entry> entries);
  void clear();
  // Keeps only the entries of the last recorded mission (the anomaly reset).
  void reset_to_last_mission();
  // Makes this the memory it would be had it been created with per_key_limit and been given
  // the same missions: refused, unchanged, unless the content stays the same (the limit so far
  // dropped nothing, and no key holds more entries than the new limit). For runs that share
  // their first days (reproduce flies them once).
  Status change_limit(std::optional<int> per_key_limit);

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::optional<std::int64_t> last_mission() const { return last_mission_; }
  // Every entry, oldest first (for export).
  std::vector<Entry> entries() const;

  // The context's entries as unique (poi, hour, event) rows weighted by their count, sorted by
  // (poi, hour, event): the fast path the learned policy uses.
  TrainingSet training_set(const ContextFilter& filter) const;
  // The same entries one row each, oldest first (what sklearn would be given).
  TrainingSet training_rows(const ContextFilter& filter) const;

 private:
  struct Stored {
    std::int64_t sequence;  // global creation order
    std::int64_t mission;
    bool event;
  };
  // A (poi, hour) key's entries, oldest first: stored[first..] are live. Dropping the oldest
  // only moves `first`; the dead front is cut off once it is as long as H, so a push costs
  // O(1) amortised instead of shifting the whole key's entries every mission.
  struct Slot {
    std::vector<Stored> stored;
    std::size_t first = 0;
    int events = 0;
    std::span<const Stored> live() const { return std::span<const Stored>(stored).subspan(first); }
    std::size_t size() const { return stored.size() - first; }
    bool empty() const { return stored.size() == first; }
  };
  Slot* slot(int poi, int hour, bool create);
  const Slot* slot(int poi, int hour) const;
  void push(int poi, int hour, bool event, std::int64_t mission);
  template <typename Visit>
  void for_each_context_slot(const ContextFilter& filter, Visit visit) const;

  std::optional<int> limit_;
  bool limit_dropped_ = false;  // the limit has dropped an entry since the last clear
  std::vector<Slot> slots_;     // index (poi - 1) * 24 + hour
  std::size_t size_ = 0;
  std::int64_t next_sequence_ = 0;
  std::optional<std::int64_t> last_mission_;
};

}  // namespace staygo::learning
