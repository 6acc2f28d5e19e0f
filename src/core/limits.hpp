#pragma once
// Limits on the sizes of users' inputs, checked by every reader at the boundary, so that no
// file or option can make staygo run for hours, exhaust memory or overflow the stack. Each is
// far above what a drone mission needs (the paper flies 50 POIs within 600 m of home).
#include <cstdint>

namespace staygo::limits {

// POIs in one plan, and the largest POI number any file may name.
inline constexpr int kMaxPois = 10000;
// Every POI lies within this distance of home (in the plan's local frame): a copter at
// 20 m/s (WPNAV_SPEED's maximum) needs 1.4 h to fly it, beyond any battery.
inline constexpr double kMaxMissionRadius_m = 100000.0;
// Nesting depth of a JSON document (QGroundControl plans nest 3 to 5 deep).
inline constexpr int kMaxJsonDepth = 64;
// Cells of a world's probability table, days x POIs x 24 hours (8 bytes each: 400 MB).
inline constexpr std::int64_t kMaxWorldCells = 50'000'000;
// Days of a world or a campaign.
inline constexpr int kMaxDays = 100000;
// Bytes of an input text file read whole (plans, worlds, setups).
inline constexpr std::int64_t kMaxTextFileBytes = 64LL << 20;

}  // namespace staygo::limits
