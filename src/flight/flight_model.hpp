#pragma once
// Flight timings of a multicopter (paper-setup §2): takeoff, landing, hover-to-hover legs and the
// abort-and-return penalty. SI units inside; ArduPilot's centimetre parameters are converted
// once, when a parameter file is read (flight/params.hpp).
//
// How to use:
//  1. Build a model: make_kinematic_model(params, Profile::guided) for the physics model, or
//     parse_calibration_table() for measured timings.
//  2. Ask it for timings; the simulator asks once per distinct leg and caches the answers,
//     so the model may be slow (it may integrate a trajectory) but must be deterministic.
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>

#include "core/expected.hpp"
#include "flight/params.hpp"

namespace staygo::flight {

enum class Profile {
  guided,        // GUIDED-mode position targets: the position controller's jerk-limited shaping
  auto_mission,  // AUTO-mission S-curves
};
std::string_view to_string(Profile profile);
Expected<Profile> parse_profile(std::string_view text);  // "guided" | "auto"

class FlightModel {
 public:
  virtual ~FlightModel() = default;

  // From the takeoff command on the ground until hovering at the mission altitude.
  virtual double takeoff_time_s() const = 0;
  // From hovering at the mission altitude until landed.
  virtual double land_time_s() const = 0;
  // Hover to hover over a straight leg, until the arrival rule holds at the target.
  virtual double leg_time_s(double distance_m) const = 0;
  // The vehicle is sent from wp_i to wp_{i+1} (leg_m away); proc_s after that command it is
  // told to return (proc_s counts from the command, as leg_time_s does: an AUTO leg starts
  // STAYGO_AUTO_START_DELAY after it). Time from the return command until the arrival rule
  // holds at wp_i again. If the vehicle has already arrived at wp_{i+1} by then
  // (proc_s >= leg_time_s(leg_m)) it returns from a hover there: leg_time_s(leg_m).
  virtual double penalty_time_s(double leg_m, double proc_s) const = 0;

  // Short human description, e.g. "guided profile, WPNAV_SPEED 4 m/s".
  virtual std::string describe() const = 0;

  // Whether the model answers these questions: the kinematic model answers every one, a
  // calibration table only with the rows it has and inside its measured range. Callers check
  // first (sim::MissionSetup::make does), so a timing itself never fails; asking what a check
  // refused is a broken invariant (std::logic_error).
  virtual Status check_takeoff() const { return Ok{}; }
  virtual Status check_land() const { return Ok{}; }
  virtual Status check_leg(double distance_m) const {
    (void)distance_m;
    return Ok{};
  }
  virtual Status check_penalty(double leg_m, double proc_s) const {
    (void)leg_m;
    (void)proc_s;
    return Ok{};
  }
};

// The kinematic model of paper-setup §2 for the given parameters and profile.
std::unique_ptr<FlightModel> make_kinematic_model(const FlightParams& params, Profile profile);

// A calibration table, CSV with header kind,leg_m,proc_s,time_s (kind: takeoff, land, leg,
// penalty), interpolated. Its rows are checked when it is parsed (file:line: the field and its
// range); its check_* name the table and the range a question falls outside. `source` names
// the file in error messages.
Expected<std::unique_ptr<FlightModel>> parse_calibration_table(std::istream& in,
                                                               const std::string& source);
// The same from a file (a directory, a missing or unreadable file: an error naming it).
Expected<std::unique_ptr<FlightModel>> load_calibration_table(const std::string& path);

}  // namespace staygo::flight
