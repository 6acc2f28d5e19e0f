#include "learning/experience_memory.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace staygo::learning {

namespace {
// The memory keys an experience by (POI, hour of day): slots_ holds 24 hour slots per POI.
constexpr int kHoursPerDay = 24;
constexpr double kSecondsPerHour = 3600.0;
}  // namespace

std::vector<int> context_hours(double start_clock_s, double op_time_s) {
  std::vector<int> hours;
  const int first = hour_of(start_clock_s);
  // Number of hour boundaries crossed between start and start + opT.
  const double start_hours = std::floor(start_clock_s / kSecondsPerHour);
  const double end_hours = std::floor((start_clock_s + op_time_s) / kSecondsPerHour);
  const int span =
      static_cast<int>(std::min(kHoursPerDay - 1.0, std::max(0.0, end_hours - start_hours)));
  for (int k = 0; k <= span; ++k) hours.push_back((first + k) % kHoursPerDay);
  return hours;
}

ExperienceMemory::ExperienceMemory(std::optional<int> per_key_limit) : limit_(per_key_limit) {
  if (limit_ && *limit_ < 1) throw std::logic_error("ExperienceMemory: H must be >= 1");
}

ExperienceMemory::Slot* ExperienceMemory::slot(int poi, int hour, bool create) {
  const auto index =
      static_cast<std::size_t>(poi - 1) * kHoursPerDay + static_cast<std::size_t>(hour);
  if (index >= slots_.size()) {
    if (!create) return nullptr;
    // Whole POIs at a time, so a mission's first visits do not regrow the table each time.
    slots_.resize((index / kHoursPerDay + 1) * kHoursPerDay);
  }
  return &slots_[index];
}

const ExperienceMemory::Slot* ExperienceMemory::slot(int poi, int hour) const {
  if (poi < 1 || hour < 0 || hour > 23) return nullptr;
  const auto index =
      static_cast<std::size_t>(poi - 1) * kHoursPerDay + static_cast<std::size_t>(hour);
  return index < slots_.size() ? &slots_[index] : nullptr;
}

void ExperienceMemory::push(int poi, int hour, bool event, std::int64_t mission) {
  if (poi < 1 || hour < 0 || hour > 23)
    throw std::logic_error(fmt::format("ExperienceMemory: bad entry poi {} hour {}", poi, hour));
  const auto index =
      static_cast<std::size_t>(poi - 1) * kHoursPerDay + static_cast<std::size_t>(hour);
  Slot& s = index < slots_.size() ? slots_[index] : *slot(poi, hour, true);
  s.stored.push_back({next_sequence_++, mission, event});
  s.events += event ? 1 : 0;
  ++size_;
  if (limit_ && s.size() > static_cast<std::size_t>(*limit_)) {
    s.events -= s.stored[s.first].event ? 1 : 0;
    ++s.first;
    --size_;
    limit_dropped_ = true;
    if (s.first >= static_cast<std::size_t>(*limit_)) {
      s.stored.erase(s.stored.begin(), s.stored.begin() + static_cast<std::ptrdiff_t>(s.first));
      s.first = 0;
    }
  }
}

std::int64_t ExperienceMemory::record_mission(std::span<const Observation> observations) {
  const std::int64_t mission = last_mission_ ? *last_mission_ + 1 : 0;
  for (const Observation& o : observations) push(o.poi, o.hour, o.event, mission);
  last_mission_ = mission;
  return mission;
}

void ExperienceMemory::clear() {
  slots_.clear();
  size_ = 0;
  next_sequence_ = 0;
  last_mission_.reset();
  limit_dropped_ = false;
}

Status ExperienceMemory::change_limit(std::optional<int> per_key_limit) {
  if (per_key_limit && *per_key_limit < 1)
    return Error{ErrorCode::invalid_input, fmt::format("memory limit {} < 1", *per_key_limit)};
  if (per_key_limit == limit_) return Ok{};
  if (limit_dropped_)
    return Error{ErrorCode::invalid_input,
                 "the memory's limit has dropped entries another limit might keep"};
  if (per_key_limit) {
    for (const Slot& s : slots_)
      if (s.size() > static_cast<std::size_t>(*per_key_limit))
        return Error{ErrorCode::invalid_input,
                     fmt::format("a key holds {} entries, more than {}", s.size(), *per_key_limit)};
  }
  limit_ = per_key_limit;
  return Ok{};
}

Status ExperienceMemory::load(std::span<const Entry> entries) {
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Entry& e = entries[k];
    if (e.poi < 1)
      return Error{ErrorCode::invalid_input, fmt::format("entry {}: poi {} < 1", k + 1, e.poi)};
    if (e.hour < 0 || e.hour > 23)
      return Error{ErrorCode::invalid_input,
                   fmt::format("entry {}: hour {} outside 0-23", k + 1, e.hour)};
    if (k > 0 && e.mission < entries[k - 1].mission)
      return Error{ErrorCode::invalid_input, fmt::format("entry {}: mission {} before mission {}",
                                                         k + 1, e.mission, entries[k - 1].mission)};
  }
  clear();
  for (const Entry& e : entries) push(e.poi, e.hour, e.event, e.mission);
  if (!entries.empty()) last_mission_ = entries.back().mission;
  return Ok{};
}

void ExperienceMemory::reset_to_last_mission() {
  if (!last_mission_) return;
  size_ = 0;
  for (Slot& s : slots_) {
    s.stored.erase(s.stored.begin(), s.stored.begin() + static_cast<std::ptrdiff_t>(s.first));
    s.first = 0;
    std::erase_if(s.stored, [&](const Stored& e) { return e.mission != *last_mission_; });
    s.events = static_cast<int>(
        std::count_if(s.stored.begin(), s.stored.end(), [](const Stored& e) { return e.event; }));
    size_ += s.stored.size();
  }
}

std::vector<Entry> ExperienceMemory::entries() const {
  std::vector<std::pair<std::int64_t, Entry>> all;
  all.reserve(size_);
  for (std::size_t index = 0; index < slots_.size(); ++index) {
    const int poi = static_cast<int>(index / kHoursPerDay) + 1;
    const int hour = static_cast<int>(index % kHoursPerDay);
    for (const Stored& s : slots_[index].live())
      all.push_back({s.sequence, Entry{poi, hour, s.event, s.mission}});
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Entry> out;
  out.reserve(all.size());
  for (auto& [sequence, entry] : all) out.push_back(entry);
  return out;
}

template <typename Visit>
void ExperienceMemory::for_each_context_slot(const ContextFilter& filter, Visit visit) const {
  std::array<bool, kHoursPerDay> wanted{};
  for (int h : filter.hours)
    if (h >= 0 && h < kHoursPerDay) wanted[static_cast<std::size_t>(h)] = true;
  // The wanted hours in ascending order, so only they are looked at for each POI.
  std::array<int, kHoursPerDay> hours{};
  std::size_t hour_count = 0;
  for (int h = 0; h < kHoursPerDay; ++h)
    if (wanted[static_cast<std::size_t>(h)]) hours[hour_count++] = h;
  const int stored_pois =
      static_cast<int>(slots_.size() / kHoursPerDay);  // slots_ holds whole POIs
  const int last = std::min(filter.pois.last, stored_pois);
  for (int poi = std::max(1, filter.pois.first); poi <= last; ++poi) {
    const Slot* row = &slots_[static_cast<std::size_t>(poi - 1) * kHoursPerDay];
    for (std::size_t k = 0; k < hour_count; ++k) {
      const Slot& s = row[hours[k]];
      if (!s.empty()) visit(poi, hours[k], s);
    }
  }
}

TrainingSet ExperienceMemory::training_set(const ContextFilter& filter) const {
  Eigen::Index rows = 0;
  for_each_context_slot(filter, [&](int, int, const Slot& s) {
    rows += (s.events > 0) + (s.events < static_cast<int>(s.size()));
  });
  TrainingSet t{Matrix(rows, 2), Vector(rows), Vector(rows)};
  Eigen::Index r = 0;
  for_each_context_slot(filter, [&](int poi, int hour, const Slot& s) {
    const int ones = s.events;
    const int zeros = static_cast<int>(s.size()) - ones;
    for (int event = 0; event <= 1; ++event) {
      const int count = event ? ones : zeros;
      if (count == 0) continue;
      t.features(r, 0) = poi;
      t.features(r, 1) = hour;
      t.targets[r] = event;
      t.weights[r] = count;
      ++r;
    }
  });
  return t;
}

TrainingSet ExperienceMemory::training_rows(const ContextFilter& filter) const {
  std::vector<std::pair<std::int64_t, std::array<int, 3>>> picked;
  for_each_context_slot(filter, [&](int poi, int hour, const Slot& s) {
    for (const Stored& e : s.live()) picked.push_back({e.sequence, {poi, hour, e.event ? 1 : 0}});
  });
  std::sort(picked.begin(), picked.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  const auto rows = static_cast<Eigen::Index>(picked.size());
  TrainingSet t{Matrix(rows, 2), Vector(rows), Vector::Ones(rows)};
  for (Eigen::Index r = 0; r < rows; ++r) {
    const auto& v = picked[static_cast<std::size_t>(r)].second;
    t.features(r, 0) = v[0];
    t.features(r, 1) = v[1];
    t.targets[r] = v[2];
  }
  return t;
}

}  // namespace staygo::learning
