// The emulated ArduCopter, in process, over TCP on 127.0.0.1 (ephemeral port), on a manual
// clock: every loop is bounded, nothing depends on wall-clock timing.
#include "vehicle/emulator.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>

#include "flight/ardupilot_params.hpp"
#include "flight/flight_model.hpp"

namespace staygo::vehicle {

using namespace staygo::mavlink;  // NOLINT(google-build-using-namespace)
namespace {

constexpr double kDt_s = 0.02;  // manual clock step per pump; telemetry at 50 Hz

class Harness {
 public:
  explicit Harness(VehicleConfig config = {}) : vehicle_(config, clock_) {
    auto server_link = open_link("tcp:127.0.0.1:0", LinkMode::listen);
    EXPECT_TRUE(server_link) << server_link.error().message;
    const uint16_t port = (*server_link)->local_port();
    server_conn_ = std::make_unique<Connection>(std::move(*server_link), 1, 1);
    server_ = std::make_unique<VehicleServer>(vehicle_, *server_conn_);
    auto client_link = open_link(fmt::format("tcp:127.0.0.1:{}", port), LinkMode::connect);
    EXPECT_TRUE(client_link) << client_link.error().message;
    client_ = std::make_unique<Connection>(std::move(*client_link), 255, 190);
    // Accept the client before anything is sent.
    for (int i = 0; i < 200 && !server_conn_->link().has_peer(); ++i) EXPECT_TRUE(server_->poll(5));
  }

  void send(const Message& m) { ASSERT_TRUE(client_->send(m)); }

  // One clock step: the vehicle handles what came and answers; the client takes it all.
  void pump() {
    clock_.advance(kDt_s);
    // Loopback TCP delivers within the send call; the short waits are only a safety margin.
    ASSERT_TRUE(server_->poll(0));
    for (int i = 0; i < 1000; ++i) {
      auto f = client_->receive(0);
      ASSERT_TRUE(f);
      if (!*f) break;
      auto m = decode(**f);
      if (!m) continue;
      if (auto* hb = std::get_if<Heartbeat>(&*m)) last_heartbeat = *hb;
      if (auto* lp = std::get_if<LocalPositionNed>(&*m)) last_local = *lp;
      if (auto* gp = std::get_if<GlobalPositionInt>(&*m)) last_global = *gp;
      if (auto* es = std::get_if<ExtendedSysState>(&*m)) last_ext = *es;
      if (auto* st = std::get_if<StatusText>(&*m)) texts.push_back(st->text_string());
      if (auto* a = std::get_if<CommandAck>(&*m)) acks.push_back(*a);
      if (auto* v = std::get_if<ParamValue>(&*m)) params.push_back(*v);
    }
  }

  // Sends a command and pumps until its COMMAND_ACK arrives.
  std::optional<MavResult> command(const Message& m, uint16_t acked_as) {
    acks.clear();
    send(m);
    for (int i = 0; i < 100; ++i) {
      pump();
      for (const CommandAck& a : acks)
        if (a.command == acked_as) return static_cast<MavResult>(a.result);
    }
    return std::nullopt;
  }
  std::optional<MavResult> command_long(uint16_t c, std::array<float, 7> p = {}) {
    return command(make_command(1, 1, c, p), c);
  }
  std::optional<MavResult> set_mode(uint32_t mode) {
    return command(SetMode{1, mode_flag::custom_mode_enabled, mode}, SetMode::kId);
  }

  // Pumps until pred() holds (true) or max_s of simulated time passed (false).
  template <typename Pred>
  bool pump_until(Pred pred, double max_s) {
    for (double t = 0; t < max_s; t += kDt_s) {
      pump();
      if (pred()) return true;
    }
    return false;
  }

  ManualClock clock_;
  Vehicle vehicle_;
  std::unique_ptr<Connection> server_conn_;
  std::unique_ptr<VehicleServer> server_;
  std::unique_ptr<Connection> client_;
  std::optional<Heartbeat> last_heartbeat;
  std::optional<LocalPositionNed> last_local;
  std::optional<GlobalPositionInt> last_global;
  std::optional<ExtendedSysState> last_ext;
  std::vector<std::string> texts;
  std::vector<CommandAck> acks;
  std::vector<ParamValue> params;
};

bool hovering_at(const LocalPositionNed& l, double x, double y, double z, double radius_m) {
  const double d = std::hypot(l.x_m - x, l.y_m - y, l.z_m - z);
  const double v = std::hypot(l.vx_mps, l.vy_mps, l.vz_mps);
  return d < radius_m && v < 0.2;
}

TEST(Vehicle, HeartbeatAsArduCopterSendsIt) {
  Harness h;
  ASSERT_TRUE(h.pump_until([&] { return h.last_heartbeat.has_value(); }, 2.0));
  EXPECT_EQ(h.last_heartbeat->type, static_cast<uint8_t>(MavType::quadrotor));
  EXPECT_EQ(h.last_heartbeat->autopilot, static_cast<uint8_t>(MavAutopilot::ardupilotmega));
  EXPECT_TRUE(h.last_heartbeat->base_mode & mode_flag::custom_mode_enabled);
  EXPECT_FALSE(h.last_heartbeat->base_mode & mode_flag::safety_armed);
  EXPECT_EQ(h.last_heartbeat->custom_mode, copter_mode::stabilize);
  EXPECT_EQ(h.last_heartbeat->system_status, static_cast<uint8_t>(MavState::standby));
  // 1 Hz: over 5 s of simulated time, 5 heartbeats (+-1 for the phase).
  int count = 0;
  for (double t = 0; t < 5.0; t += kDt_s) {
    h.last_heartbeat.reset();
    h.pump();
    count += h.last_heartbeat.has_value();
  }
  EXPECT_NEAR(count, 5, 1);
}

TEST(Vehicle, ModeChangesAreAcknowledged) {
  Harness h;
  EXPECT_EQ(h.set_mode(copter_mode::guided), MavResult::accepted);
  ASSERT_TRUE(
      h.pump_until([&] { return h.last_heartbeat && h.last_heartbeat->custom_mode == 4; }, 2.0));
  EXPECT_TRUE(h.last_heartbeat->base_mode & mode_flag::guided_enabled);
  EXPECT_EQ(h.command_long(cmd::do_set_mode, {mode_flag::custom_mode_enabled, copter_mode::brake}),
            MavResult::accepted);
  EXPECT_EQ(h.vehicle_.mode(), copter_mode::brake);
  EXPECT_EQ(h.set_mode(99), MavResult::unsupported);
  EXPECT_EQ(h.vehicle_.mode(), copter_mode::brake);
  EXPECT_NE(std::find(h.texts.begin(), h.texts.end(), "Mode GUIDED"), h.texts.end());
}

TEST(Vehicle, RefusesWhatArduCopterRefuses) {
  Harness h;
  ASSERT_EQ(h.set_mode(copter_mode::guided), MavResult::accepted);
  EXPECT_EQ(h.command_long(cmd::nav_takeoff, {0, 0, 0, 0, 0, 0, 10}), MavResult::failed);
  ASSERT_EQ(h.set_mode(copter_mode::land), MavResult::accepted);
  EXPECT_EQ(h.command_long(cmd::component_arm_disarm, {1}), MavResult::failed);
  EXPECT_FALSE(h.vehicle_.armed());
  ASSERT_EQ(h.set_mode(copter_mode::stabilize), MavResult::accepted);
  EXPECT_EQ(h.command_long(cmd::component_arm_disarm, {1}), MavResult::accepted);
  // Armed but not in GUIDED: no takeoff.
  EXPECT_EQ(h.command_long(cmd::nav_takeoff, {0, 0, 0, 0, 0, 0, 10}), MavResult::failed);
  EXPECT_EQ(h.command_long(cmd::set_message_interval, {9999, 1e5f}), MavResult::failed);
  EXPECT_EQ(h.command_long(4242), MavResult::unsupported);
  // DISARM_DELAY: armed on the ground without taking off disarms by itself.
  EXPECT_TRUE(h.pump_until([&] { return !h.vehicle_.armed(); }, 12.0));
}

TEST(Vehicle, TakeoffLegAndLandMatchTheFlightModel) {
  VehicleConfig config;
  config.home_lat_deg = 35.0;
  config.home_lon_deg = 25.0;
  Harness h(config);
  for (uint32_t id : {LocalPositionNed::kId, GlobalPositionInt::kId, ExtendedSysState::kId})
    ASSERT_EQ(h.command_long(cmd::set_message_interval, {static_cast<float>(id), 20000}),
              MavResult::accepted);
  ASSERT_EQ(h.set_mode(copter_mode::guided), MavResult::accepted);
  ASSERT_EQ(h.command_long(cmd::component_arm_disarm, {1}), MavResult::accepted);
  const double alt_m = config.params.mission_alt_m;
  ASSERT_TRUE(h.last_local);
  const uint32_t takeoff_ms = h.last_local->time_boot_ms;
  ASSERT_EQ(h.command_long(cmd::nav_takeoff, {0, 0, 0, 0, 0, 0, static_cast<float>(alt_m)}),
            MavResult::accepted);
  ASSERT_TRUE(h.pump_until([&] { return hovering_at(*h.last_local, 0, 0, -alt_m, 0.3); }, 60.0));
  const auto model = flight::make_kinematic_model(config.params, flight::Profile::guided);
  const double takeoff_s = (h.last_local->time_boot_ms - takeoff_ms) * 1e-3;
  EXPECT_NEAR(takeoff_s, model->takeoff_time_s(), 0.02 * model->takeoff_time_s());
  EXPECT_EQ(h.last_ext->landed_state, static_cast<uint8_t>(LandedState::in_air));
  EXPECT_EQ(h.last_heartbeat->system_status, static_cast<uint8_t>(MavState::active));
  h.pump_until([] { return false; }, 3.0);  // settle into a still hover

  // A 50 m local leg north, timed by time_boot_ms as a companion computer would.
  const double leg_m = 50.0;
  const uint32_t start_ms = h.last_local->time_boot_ms;
  SetPositionTargetLocalNed target;
  target.target_system = 1;
  target.target_component = 1;
  target.x_m = static_cast<float>(leg_m);
  target.z_m = static_cast<float>(-alt_m);
  h.send(target);
  ASSERT_TRUE(
      h.pump_until([&] { return hovering_at(*h.last_local, leg_m, 0, -alt_m, 1.0); }, 60.0));
  const double leg_s = (h.last_local->time_boot_ms - start_ms) * 1e-3;
  EXPECT_NEAR(leg_s, model->leg_time_s(leg_m), 0.02 * model->leg_time_s(leg_m));
  RecordProperty("takeoff_s",
                 fmt::format("{:.3f} model {:.3f}", takeoff_s, model->takeoff_time_s()));
  RecordProperty("leg_s", fmt::format("{:.3f} model {:.3f}", leg_s, model->leg_time_s(leg_m)));

  // A global target 30 m east (GLOBAL_RELATIVE_ALT_INT), by ArduPilot's flat-earth scaling.
  h.pump_until([] { return false; }, 2.0);
  SetPositionTargetGlobalInt g;
  g.target_system = 1;
  g.lat_degE7 = h.last_global->lat_degE7;
  const double m_per_e7_lon = 0.011131884502145034 * std::cos(35.0 * M_PI / 180);
  g.lon_degE7 = static_cast<int32_t>(std::lround(25.0e7 + 30.0 / m_per_e7_lon));
  g.alt_m = static_cast<float>(alt_m);
  h.send(g);
  ASSERT_TRUE(
      h.pump_until([&] { return hovering_at(*h.last_local, leg_m, 30, -alt_m, 1.0); }, 60.0));

  // NAV_LAND: LAND mode, touchdown, disarmed, STANDBY.
  ASSERT_EQ(h.command_long(cmd::nav_land), MavResult::accepted);
  EXPECT_EQ(h.vehicle_.mode(), copter_mode::land);
  ASSERT_TRUE(h.pump_until([&] { return !h.vehicle_.armed(); }, 60.0));
  h.pump_until([] { return false; }, 1.5);
  EXPECT_NEAR(h.last_local->z_m, 0.0, 0.05);
  EXPECT_EQ(h.last_ext->landed_state, static_cast<uint8_t>(LandedState::on_ground));
  EXPECT_EQ(h.last_heartbeat->system_status, static_cast<uint8_t>(MavState::standby));
  EXPECT_FALSE(h.last_heartbeat->base_mode & mode_flag::safety_armed);
}

// Parameters as ArduPilot's GCS_Param.cpp serves them: a read by name answers with that name,
// the value C-cast to float, MAV_PARAM_TYPE (LAND_SPEED an AP_Int16) and index 65535 (its -1);
// a read by index answers with the index; an unknown name gets no answer; the list gives
// every parameter with its index and the count. Values are the vehicle's VehicleConfig::params
// (ArduCopter's defaults from flight::arducopter_defaults(): WPNAV_SPEED 1000 cm/s, the
// firmware's default in AC_WPNav.cpp, where the paper's vehicle has 400).
TEST(Emulator, AnswersParameterReadsAsArduPilotDoes) {
  VehicleConfig config;
  config.params = flight::arducopter_defaults();
  config.params.wpnav_accel_mps2 = 1.25;  // WPNAV_ACCEL 125 cm/s/s: the vehicle's own value
  Harness h(config);
  const auto read = [&](const std::string& name, int16_t index) -> std::optional<ParamValue> {
    h.params.clear();
    ParamRequestRead r;
    r.target_system = 1;
    r.target_component = 1;
    r.param_id = make_param_id(name);
    r.param_index = index;
    h.send(r);
    for (int i = 0; i < 5; ++i) h.pump();
    if (h.params.empty()) return std::nullopt;
    EXPECT_EQ(h.params.size(), 1u);
    return h.params.front();
  };
  const auto count = static_cast<uint16_t>(flight::vehicle_params().size());
  auto speed = read("WPNAV_SPEED", -1);
  ASSERT_TRUE(speed);
  EXPECT_EQ(param_id_string(speed->param_id), "WPNAV_SPEED");
  EXPECT_EQ(speed->param_value, 1000.0f);
  EXPECT_EQ(speed->param_type, static_cast<uint8_t>(MavParamType::real32));
  EXPECT_EQ(speed->param_index, 65535);
  EXPECT_EQ(speed->param_count, count);
  auto accel = read("WPNAV_ACCEL", -1);
  ASSERT_TRUE(accel);
  EXPECT_EQ(accel->param_value, 125.0f);
  auto land = read("LAND_SPEED", -1);
  ASSERT_TRUE(land);
  EXPECT_EQ(land->param_value, 50.0f);
  EXPECT_EQ(land->param_type, static_cast<uint8_t>(MavParamType::int16));
  EXPECT_FALSE(read("NO_SUCH_PARAM", -1));
  EXPECT_FALSE(read("STAYGO_TAKEOFF_DELAY", -1));  // staygo's own: not an ArduPilot parameter
  auto first = read("", 0);
  ASSERT_TRUE(first);
  EXPECT_EQ(param_id_string(first->param_id), flight::vehicle_params().front().name);
  EXPECT_EQ(first->param_index, 0);
  EXPECT_FALSE(read("", static_cast<int16_t>(count)));

  h.params.clear();
  h.send(ParamRequestList{1, 1});
  for (int i = 0; i < 5; ++i) h.pump();
  ASSERT_EQ(h.params.size(), count);
  for (uint16_t i = 0; i < count; ++i) {
    const auto& p = flight::vehicle_params()[i];
    EXPECT_EQ(param_id_string(h.params[i].param_id), p.name);
    EXPECT_EQ(h.params[i].param_index, i);
    EXPECT_EQ(h.params[i].param_value, static_cast<float>(p.get(config.params))) << p.name;
  }
}

}  // namespace
}  // namespace staygo::vehicle
