#pragma once
// What staygo shows the operator's ground station while it flies (QGroundControl, Mission
// Planner): it is a component on board, beside the autopilot, so it says what it does as
// components do, with its own system and component ids (VehicleLink::own_system/component).
//  - STATUSTEXT, severity INFO, at most 50 characters (the field's length: nothing is chunked):
//      "staygo POI 7: go p=0.12"     a decision (p̂ as the policy saw it; "p=?" without one)
//      "staygo POI 7: event"         a result ("no event")
//      "staygo POI 7: return"        flying back for the action
//      "staygo: mission done 812.4 s" landed
//    and severity WARNING when staygo stops commanding: "staygo: pilot override, stopped"
//    (the pilot's mode change is respected), "staygo abort: link_lost" (the safe action
//    follows). Ground stations show INFO in their messages list and speak WARNING and above.
//  - NAMED_VALUE_FLOAT at each decision: "staygo_p" (p̂, when the policy has one) and
//    "staygo_go" (1 go, 0 wait), stamped with the vehicle's time: the values QGroundControl's
//    MAVLink Inspector and Mission Planner's Quick / Tuning views plot.
// Sending is best effort: a line that cannot be written changes nothing in the flight (a lost
// link is seen by the next VehicleLink::pump).
#include <optional>
#include <string>
#include <string_view>

#include "core/expected.hpp"
#include "executor/vehicle_link.hpp"
#include "mavlink/messages.hpp"
#include "policies/policy.hpp"

namespace staygo::executor {

inline constexpr std::size_t kStatusTextChars = 50;  // STATUSTEXT.text
inline constexpr std::string_view kValueP = "staygo_p";
inline constexpr std::string_view kValueGo = "staygo_go";

// The lines (each at most kStatusTextChars).
std::string decision_text(int poi, policies::Decision decision, std::optional<double> p);
std::string result_text(int poi, bool event);
std::string return_text(int poi);
std::string done_text(double mission_time_s);
// The WARNING when a mission ends before landing: the pilot's override, or an abort.
std::string stopped_text(const Error& why);

class OperatorReport {
 public:
  explicit OperatorReport(VehicleLink& link) : link_(link) {}
  void decision(int poi, policies::Decision decision, std::optional<double> p);
  void result(int poi, bool event);
  void returning(int poi);
  void done(double mission_time_s);
  void stopped(const Error& why);

 private:
  void text(mavlink::Severity severity, const std::string& line);
  void value(std::string_view name, double value);

  VehicleLink& link_;
};

}  // namespace staygo::executor
