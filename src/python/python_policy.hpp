#pragma once
// A policy written in Python, flown by the simulator as any policies::Policy: a callable
// (visit -> "wait" | "go") or an object with decide(visit) and, optionally, begin_mission(context),
// observe(outcome), end_mission(mission). Every call into Python takes the GIL, so the
// simulator around it runs with the GIL released.
#include <pybind11/pybind11.h>

#include <string>

#include "policies/policy.hpp"

namespace staygo::python {

// What a Python policy sees at a POI: what the drone knows when it decides.
struct Visit {
  int poi = 0;   // 1-based, in visiting order
  int hour = 0;  // hour of day sensing started
  double clock_s = 0;
  double gain_s = 0;     // saved by going when no event follows
  double penalty_s = 0;  // penaltyT: lost by going when an event follows
  double proc_s = 0;     // procT of this mission
  int day = 0;
  double x_m = 0, y_m = 0;  // the POI in the plan's local frame
  pybind11::list results;   // this mission's outcomes so far (Outcome), oldest first
};

struct Outcome {
  int poi = 0;
  int hour = 0;
  double clock_s = 0;
  std::string decision;  // "wait" | "go"
  bool event = false;
  double gain_s = 0;
  double penalty_s = 0;
};

policies::Decision parse_decision(const pybind11::handle& value);

class PythonPolicy final : public policies::Policy {
 public:
  explicit PythonPolicy(pybind11::object policy);  // called with the GIL held
  ~PythonPolicy() override;
  PythonPolicy(const PythonPolicy&) = delete;
  PythonPolicy& operator=(const PythonPolicy&) = delete;

  std::string name() const override { return name_; }
  void begin_mission(const policies::MissionContext& context) override;
  policies::Decision decide(const policies::VisitContext& visit) override;
  void observe(const policies::VisitOutcome& visit) override;
  policies::MissionReport end_mission(const policies::MissionOutcome& outcome) override;

 private:
  pybind11::object policy_;
  pybind11::object decide_, observe_, begin_, end_;  // None when the object has no such method
  pybind11::list results_;
  std::string name_;
  policies::MissionContext context_;
};

}  // namespace staygo::python
