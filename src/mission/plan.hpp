#pragma once
// A mission plan (paper-setup §3): home and the points of interest in visiting order, in local
// metres (x east, y north) around home. POIs are numbered 1..n in visiting order.
#include <cstddef>
#include <string>
#include <vector>

namespace staygo::mission {

struct Point {
  double x_m = 0;
  double y_m = 0;
};
double distance_m(Point a, Point b);

// The per-visit task durations of paper-setup §3.
struct TaskTimes {
  double sense_s = 1.0;   // senseT: the paper's image capture
  double proc_s = 10.0;   // procT: the paper's default
  double action_s = 5.0;  // actionT (choice)
};

struct Plan {
  std::string name;
  Point home;
  std::vector<Point> pois;

  std::size_t poi_count() const { return pois.size(); }
  // Leg i, for i in 0..n: leg 0 is home -> POI 1, leg i is POI i -> POI i+1, leg n is POI n ->
  // home.
  double leg_m(std::size_t i) const;
  // A stable hash of the geometry (hex), so stored experience can be matched to its plan.
  std::string fingerprint() const;
};

// The paper's evaluation mission: 50 POIs on a 50 m grid, serpentine by columns, home (-50, 0).
Plan paper_plan();

}  // namespace staygo::mission
