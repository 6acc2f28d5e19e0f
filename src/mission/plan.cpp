#include "mission/plan.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace staygo::mission {

double distance_m(Point a, Point b) { return std::hypot(b.x_m - a.x_m, b.y_m - a.y_m); }

double Plan::leg_m(std::size_t i) const {
  const std::size_t n = pois.size();
  if (i > n) throw std::out_of_range(fmt::format("leg {} of a plan with {} POIs", i, n));
  const Point from = i == 0 ? home : pois[i - 1];
  const Point to = i == n ? home : pois[i];
  return distance_m(from, to);
}

namespace {

// FNV-1a 64 over explicit little-endian bytes, so the hash does not depend on the host.
struct Fnv1a64 {
  std::uint64_t state = 0xcbf29ce484222325ULL;
  void add(std::int64_t value) {
    auto bits = static_cast<std::uint64_t>(value);
    for (int b = 0; b < 8; ++b) {
      state ^= (bits >> (8 * b)) & 0xffU;
      state *= 0x100000001b3ULL;
    }
  }
  // Millimetres: coordinates that print alike hash alike, whatever the last bits.
  void add_mm(double metres) { add(static_cast<std::int64_t>(std::llround(metres * 1000.0))); }
};

}  // namespace

std::string Plan::fingerprint() const {
  Fnv1a64 h;
  h.add(static_cast<std::int64_t>(pois.size()));
  h.add_mm(home.x_m);
  h.add_mm(home.y_m);
  for (const auto& p : pois) {
    h.add_mm(p.x_m);
    h.add_mm(p.y_m);
  }
  return fmt::format("{:016x}", h.state);
}

Plan paper_plan() {
  // paper-setup §3: 10 columns x = 0..450, 5 rows y = 0..200, 50 m apart; serpentine by columns,
  // column 0 going up.
  constexpr int kColumns = 10;
  constexpr int kRows = 5;
  constexpr double kSpacing_m = 50.0;
  Plan plan;
  plan.name = "paper";
  plan.home = {-50.0, 0.0};
  for (int c = 0; c < kColumns; ++c) {
    for (int k = 0; k < kRows; ++k) {
      const int row = c % 2 == 0 ? k : kRows - 1 - k;
      plan.pois.push_back({c * kSpacing_m, row * kSpacing_m});
    }
  }
  return plan;
}

}  // namespace staygo::mission
