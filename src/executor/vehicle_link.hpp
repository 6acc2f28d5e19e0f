#pragma once
// The companion computer's side of a MAVLink link to an ArduCopter: the vehicle's clock,
// position telemetry, acknowledged commands and GUIDED position targets.
//
// Time: every time the executor reports is the vehicle's (time_boot_ms of its telemetry).
// Between telemetry frames it is extrapolated with the local clock times the observed rate of
// the vehicle clock (1 on a real vehicle, the --speedup of an emulator), so a command can be
// sent at a given vehicle time and runs at any speedup compare with `staygo simulate`. The
// local clock is injected (core/clock.hpp): the steady clock for a real link, the emulator's
// simulated clock for an EmulatedLink (vehicle/emulated_link.hpp), where every wait and
// timeout then passes in simulated time.
#include <Eigen/Core>

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/clock.hpp"
#include "core/expected.hpp"
#include "mavlink/messages.hpp"
#include "mavlink/transport.hpp"

namespace staygo::executor {

// The vehicle's clock as seen through its telemetry.
class VehicleClock {
 public:
  void observe(double local_s, double vehicle_s);
  // Vehicle seconds at local time local_s (never less than the last observed value).
  double at(double local_s) const;
  double rate() const { return rate_; }  // vehicle seconds per local second
  bool valid() const { return !window_.empty(); }

 private:
  std::deque<std::pair<double, double>> window_;  // (local, vehicle), the last few seconds
  double rate_ = 1.0;
};

struct PositionSample {
  double t_s = 0;  // vehicle time
  Eigen::Vector3d pos_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();
};

// The vehicle's GLOBAL_POSITION_INT: where it is on the Earth (the mission's items are there).
struct GlobalSample {
  double t_s = 0;  // vehicle time
  int32_t lat_degE7 = 0, lon_degE7 = 0;
  double alt_msl_m = 0, relative_alt_m = 0;
};

struct LinkOptions {
  double heartbeat_timeout_s = 5.0;  // local seconds without the vehicle's HEARTBEAT: link lost
  double connect_timeout_s = 30.0;   // local seconds to wait for the first HEARTBEAT
  double ack_timeout_s = 1.5;        // local seconds to wait for a COMMAND_ACK
  double retry_delay_s = 1.0;        // before the one retry of a refused command
  // Parameter reads (mavlink.io Parameter Protocol, "Read Single Parameter": re-request on
  // timeout, fail after the resends; the timeout and count are the GCS's choice): each
  // PARAM_REQUEST_READ waits this long for its PARAM_VALUE, and is resent this many times.
  double param_timeout_s = 1.0;
  int param_retries = 3;
  // A component on board the vehicle sends with the vehicle's system id (and its own component
  // id, the Connection's): the connection takes the autopilot's system id from its first
  // HEARTBEAT. false: the Connection's system id stays (fly --sysid).
  bool sysid_of_vehicle = true;
};

// Every timeout must be a finite time in (0, kMaxTimeoutS]: callers check with validate();
// VehicleLink refuses (std::invalid_argument) options that would make a wait endless.
inline constexpr double kMaxTimeoutS = 86400.0;
Status validate(const LinkOptions& options);
// pump() drains arrived frames for at most its timeout plus this, then returns.
inline constexpr double kMaxDrainS = 0.05;

using Logger = std::function<void(const std::string&)>;

class VehicleLink {
 public:
  // `local_clock` times the waits and timeouts (and must outlive the link).
  VehicleLink(mavlink::Connection& connection, LinkOptions options, Logger log,
              const Clock& local_clock = steady_clock());

  // Waits for a HEARTBEAT from an autopilot (not a GCS, not another component on board) and
  // targets it from then on: commands go to its system and component, and only its messages,
  // and of those only the ones for everyone or for us (target_system / target_component), are
  // read. A ground station's traffic on the same link (its commands, the vehicle's answers to
  // its mission download) is ignored.
  Status wait_heartbeat();
  // Reads what has arrived, waiting at most timeout_ms for the first frame; once the vehicle is
  // known, sends our own HEARTBEAT once a second (MAV_TYPE_ONBOARD_CONTROLLER, autopilot
  // MAV_AUTOPILOT_INVALID: a component on board, not a ground station); fails when the vehicle's
  // HEARTBEAT stopped.
  Status pump(int timeout_ms);

  double now_s() const;  // the vehicle clock now
  double local_now_s() const { return local_clock_.now_s(); }
  // Pumps until the vehicle clock reaches t_s (or `stop` holds); precise to the link's latency.
  Status wait_until(double t_s, const std::function<bool()>& stop = {});

  // COMMAND_LONG with acknowledgement: a refusal or a missing ack is retried once after
  // retry_delay_s, then reported. Returns the vehicle time at which the accepted command was
  // sent.
  Expected<double> command(uint16_t command, std::array<float, 7> params = {});
  // Reads parameters by name (PARAM_REQUEST_READ, param_index -1), all requests at once, each
  // unanswered one resent after param_timeout_s, param_retries times; the values as sent
  // (ArduPilot: C-cast to float), in the order asked; nullopt for a parameter never answered
  // (ArduPilot does not answer a name it does not have). Errors: the link's.
  Expected<std::vector<std::optional<float>>> read_params(const std::vector<std::string>& names);
  // MAV_CMD_DO_SET_MODE with an ArduCopter custom mode.
  Expected<double> set_mode(uint32_t custom_mode);
  Status set_message_rate(uint32_t message_id, double rate_hz);
  // SET_POSITION_TARGET_LOCAL_NED, MAV_FRAME_LOCAL_NED (relative to the EKF origin), position
  // only (type_mask 0x0DF8). Not acknowledged by ArduPilot. Returns the vehicle send time.
  Expected<double> send_position_target(const Eigen::Vector3d& ned_m);

  // Position samples received since the last call, oldest first.
  std::vector<PositionSample> take_samples();
  const std::optional<PositionSample>& last_position() const { return last_position_; }
  bool armed() const { return armed_; }
  uint32_t mode() const { return mode_; }
  // Vehicle time at which the vehicle last said it was on the ground (EXTENDED_SYS_STATE
  // ON_GROUND, or a disarmed HEARTBEAT after having been armed); -inf if never.
  double on_ground_seen_s() const { return on_ground_seen_s_; }
  // Whether the vehicle is on the ground now: its last EXTENDED_SYS_STATE says ON_GROUND (or,
  // without that message, it is disarmed). A climb after an accepted takeoff is not.
  bool on_ground() const;
  double clock_rate() const { return clock_.rate(); }
  const LinkOptions& options() const { return options_; }
  uint8_t target_system() const { return target_system_; }
  uint8_t target_component() const { return target_component_; }
  // Our own ids on the link (the vehicle's system id once it is known, our component id).
  uint8_t own_system() const { return connection_.sysid(); }
  uint8_t own_component() const { return connection_.compid(); }
  const std::optional<GlobalSample>& last_global() const { return last_global_; }

  // Any message to the vehicle (the mission protocol's; executor/mission_transfer.hpp).
  Status send_message(const mavlink::Message& message) { return send(message); }
  // The mission protocol's messages from the vehicle (MISSION_COUNT, MISSION_REQUEST(_INT),
  // MISSION_ITEM_INT, MISSION_ACK), oldest first, each taken once.
  std::optional<mavlink::Message> take_mission_message();
  void clear_mission_messages() { mission_inbox_.clear(); }
  // The current mission item the vehicle last reported (MISSION_CURRENT), and the items it
  // reported done since the last call (MISSION_ITEM_REACHED).
  std::optional<uint16_t> mission_current() const { return mission_current_; }
  std::vector<uint16_t> take_items_reached();

 private:
  void handle(const mavlink::Frame& frame, const mavlink::Message& message);
  bool addressed_to_us(const mavlink::Message& message) const;
  Status send(const mavlink::Message& message);
  Expected<bool> await_ack(uint16_t command, double deadline_local_s, uint8_t& result);

  mavlink::Connection& connection_;
  LinkOptions options_;
  Logger log_;
  const Clock& local_clock_;
  VehicleClock clock_;
  uint8_t target_system_ = 1, target_component_ = 1;
  bool have_target_ = false;
  double last_heartbeat_local_s_ = 0;
  double last_own_heartbeat_local_s_ = -1e9;
  std::optional<PositionSample> last_position_;
  std::vector<PositionSample> new_samples_;
  bool armed_ = false;
  bool was_armed_ = false;
  uint32_t mode_ = 0;
  double on_ground_seen_s_ = -1e300;
  std::optional<uint8_t> landed_state_;  // MAV_LANDED_STATE of the last EXTENDED_SYS_STATE
  std::deque<mavlink::CommandAck> acks_;
  std::map<std::string, float> param_values_;  // PARAM_VALUEs received, by name
  std::optional<GlobalSample> last_global_;
  std::deque<mavlink::Message> mission_inbox_;
  std::optional<uint16_t> mission_current_;
  std::vector<uint16_t> items_reached_;
};

}  // namespace staygo::executor
