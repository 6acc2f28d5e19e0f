// The executor against an in-process emulated ArduCopter in simulated time: its timeline equals
// the simulator's for the same plan, policy and events; failures end in the safe action. The
// clock is simulated (SimulatedVehicle), so none of this depends on the machine's load.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include "../storage/store_fixtures.hpp"
#include "core/splitmix64.hpp"
#include "executor/calibrate.hpp"
#include "executor/mission_executor.hpp"
#include "executor/mission_transfer.hpp"
#include "executor/operator_mission.hpp"
#include "executor/recorded_flight.hpp"
#include "executor/vehicle_params.hpp"
#include "fake_vehicle.hpp"
#include "flight/ardupilot_params.hpp"
#include "flight/flight_model.hpp"
#include "flight/timings.hpp"
#include "policies/static_policies.hpp"
#include "sim/simulator.hpp"
#include "storage/store.hpp"

namespace staygo::executor {
namespace {

using policies::Decision;
using testing::SimulatedVehicle;

// Per-interval tolerance: the emulator's position controller against the flight model's
// closed-form legs, telemetry at 50 Hz and the vehicle clock's millisecond steps.
constexpr double kIntervalTolerance_s = 0.1;

mission::Plan small_plan() {
  mission::Plan p;
  p.name = "test-square";
  p.home = {10, -20};  // not at the origin: the executor must fly relative to home
  p.pois = {{60, -20}, {110, -20}, {110, 30}, {60, 30}};
  return p;
}

struct Flown {
  Expected<sim::MissionResult> result = Error{ErrorCode::invalid_input, "not flown"};
  std::vector<std::string> errors;
};

Flown fly_on(SimulatedVehicle& vehicle, const sim::MissionSetup& setup, policies::Policy& policy,
             Processing& processing, LinkOptions link_options = {}, ExecutorOptions options = {}) {
  Flown out;
  const Logger log = [&](const std::string& line) { out.errors.push_back(line); };
  VehicleLink vl(vehicle.connection(), link_options, log, vehicle.clock());
  if (auto s = vl.wait_heartbeat(); !s) {
    out.result = s.error();
    return out;
  }
  MissionExecutor ex(vl, setup, options, log);
  out.result = ex.fly(policy, processing, {8 * 3600.0, 0, 0});
  return out;
}

ExecutorOptions auto_options() {
  ExecutorOptions o;
  o.mode = FlightMode::auto_mission;
  return o;
}

// Same events in the same order; every interval between consecutive events within 0.1 s;
// the mission time within 0.5 %.
void expect_same_timeline(const sim::MissionResult& sim, const sim::MissionResult& flown) {
  ASSERT_EQ(sim.timeline.size(), flown.timeline.size());
  for (std::size_t i = 0; i < sim.timeline.size(); ++i) {
    const auto& a = sim.timeline[i];
    const auto& b = flown.timeline[i];
    EXPECT_EQ(a.kind, b.kind) << "event " << i;
    EXPECT_EQ(a.poi, b.poi) << "event " << i;
    EXPECT_EQ(a.detail, b.detail) << "event " << i;
    if (i > 0) {
      const double da = a.clock_s - sim.timeline[i - 1].clock_s;
      const double db = b.clock_s - flown.timeline[i - 1].clock_s;
      EXPECT_NEAR(da, db, kIntervalTolerance_s)
          << "interval before event " << i << " (" << sim::to_string(a.kind) << " " << a.poi << ")";
    }
  }
  EXPECT_NEAR(flown.mission_time_s, sim.mission_time_s, 0.005 * sim.mission_time_s);
  ASSERT_EQ(sim.visits.size(), flown.visits.size());
  for (std::size_t i = 0; i < sim.visits.size(); ++i) {
    EXPECT_EQ(sim.visits[i].decision, flown.visits[i].decision);
    EXPECT_EQ(sim.visits[i].event, flown.visits[i].event);
    EXPECT_EQ(sim.visits[i].hour, flown.visits[i].hour);
  }
}

// Every call a policy gets, in order, and when it was told each outcome (`now`): the
// simulator and the executor fly one state machine, so they make the same calls, each observe
// as the result comes in (before the action or the return it asks for).
class LoggedPolicy final : public policies::Policy {
 public:
  LoggedPolicy(std::vector<Decision> decisions, std::function<double()> now)
      : scripted_(std::move(decisions)), now_(std::move(now)) {}
  std::string name() const override { return "logged"; }
  void begin_mission(const policies::MissionContext& c) override {
    calls.push_back(fmt::format("begin day {} stream {} clock {} proc {}", c.day, c.stream,
                                c.start_clock_s, c.proc_s));
    scripted_.begin_mission(c);
  }
  Decision decide(const policies::VisitContext& v) override {
    const Decision d = scripted_.decide(v);
    calls.push_back(fmt::format("decide {} hour {} gain {} penalty {}: {}", v.poi, v.hour, v.gain_s,
                                v.penalty_s, policies::to_string(d)));
    return d;
  }
  void observe(const policies::VisitOutcome& v) override {
    calls.push_back(fmt::format("observe {} hour {} {} event {} gain {} penalty {}", v.poi, v.hour,
                                policies::to_string(v.decision), v.event, v.gain_s, v.penalty_s));
    observed_at_s.push_back(now_());
  }
  std::vector<std::string> calls;
  std::vector<double> observed_at_s;

 private:
  policies::ScriptedPolicy scripted_;
  std::function<double()> now_;
};

// The clock time of each POI's result event, in POI order.
std::vector<double> result_times(const sim::MissionResult& r) {
  std::vector<double> out;
  for (const auto& e : r.timeline)
    if (e.kind == sim::EventKind::result) out.push_back(e.clock_s);
  return out;
}

struct Case {
  std::string name;
  std::vector<Decision> decisions;
  double proc_s = 10.0;  // the small plan's legs take ~14 s: 30 s reaches the next POI first
};

class ExecutorVsSimulator : public ::testing::TestWithParam<Case> {};

TEST_P(ExecutorVsSimulator, TimelineVisitsAndPolicyCallsMatch) {
  const auto model = flight::make_kinematic_model({}, flight::Profile::guided);
  const sim::MissionSetup setup(small_plan(), *model, {1.0, GetParam().proc_s, 5.0});
  const sim::FixedEvents events({true, false, true, false});
  for (const auto& leg : setup.legs())
    ASSERT_EQ(leg.result_after_arrival, GetParam().proc_s >= 30.0) << leg.leg_m << " m";

  sim::MissionResult expected;
  // In the simulator the policy learns an outcome when the result is the latest event.
  LoggedPolicy sim_policy(GetParam().decisions, [&] {
    const auto& last = expected.timeline.back();
    return last.kind == sim::EventKind::result ? last.clock_s
                                               : std::numeric_limits<double>::quiet_NaN();
  });
  sim::fly_mission(setup, sim_policy, events, {8 * 3600.0, 0, 0, true}, expected);

  SimulatedVehicle vehicle;
  LoggedPolicy policy(GetParam().decisions, [&] { return vehicle.clock().now_s(); });
  ReplayedProcessing processing(events, setup.tasks().proc_s);
  auto flown = fly_on(vehicle, setup, policy, processing);
  ASSERT_TRUE(flown.result.has_value()) << flown.result.error().message;
  expect_same_timeline(expected, *flown.result);
  EXPECT_FALSE(vehicle.armed());  // landed and disarmed
  // The whole visit records: the same but for the clock, which the vehicle measures.
  ASSERT_EQ(expected.visits.size(), flown.result->visits.size());
  for (std::size_t i = 0; i < expected.visits.size(); ++i) {
    const auto& a = expected.visits[i];
    const auto& b = flown.result->visits[i];
    EXPECT_EQ(a.poi, b.poi);
    EXPECT_EQ(a.gain_s, b.gain_s);
    EXPECT_EQ(a.penalty_s, b.penalty_s);
    EXPECT_NEAR(a.clock_s, b.clock_s, 0.005 * expected.mission_time_s) << "visit " << i;
  }

  EXPECT_EQ(sim_policy.calls, policy.calls);
  // Observed at the result: in the simulator exactly; on the vehicle within the telemetry
  // step after it (vehicle seconds, so intervals from the first result are compared).
  const auto sim_results = result_times(expected);
  const auto flown_results = result_times(*flown.result);
  ASSERT_EQ(sim_policy.observed_at_s.size(), sim_results.size());
  ASSERT_EQ(policy.observed_at_s.size(), flown_results.size());
  for (std::size_t i = 0; i < sim_results.size(); ++i) {
    EXPECT_EQ(sim_policy.observed_at_s[i], sim_results[i]) << "POI " << i + 1;
    EXPECT_NEAR(policy.observed_at_s[i] - policy.observed_at_s[0],
                flown_results[i] - flown_results[0], kIntervalTolerance_s)
        << "POI " << i + 1;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Decisions, ExecutorVsSimulator,
    ::testing::Values(Case{"WaitEverywhere", {Decision::wait}},
                      // two wrong goes, each back to the POI for the action
                      Case{"GoEverywhere", {Decision::go}},
                      Case{"GoWaitWaitGo",
                           {Decision::go, Decision::wait, Decision::wait, Decision::go}},
                      // procT >= flightT: each go reaches the next POI before its result; a
                      // wrong go flies the whole leg back for the action.
                      Case{"GoEverywhereProcLongerThanLegs", {Decision::go}, 30.0},
                      Case{"GoGoWaitGoProcLongerThanLegs",
                           {Decision::go, Decision::go, Decision::wait, Decision::go},
                           30.0}),
    [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// AUTO (fly --mode auto): the plan uploaded as a mission and flown in AUTO on the emulator,
// whose legs are flight::AutoNavigator, against `simulate --profile auto` (the same class times
// its legs and penalties). Same events, visits and policy calls; every interval within 0.1 s
// (returns included: the model's penalty counts procT from the go command, as the emulator's
// vehicle starting its leg STAYGO_AUTO_START_DELAY after that command flies it); the mission
// time within 0.1 %.
class AutoExecutorVsSimulator : public ::testing::TestWithParam<Case> {};

TEST_P(AutoExecutorVsSimulator, TimelineVisitsAndPolicyCallsMatch) {
  const auto model = flight::make_kinematic_model({}, flight::Profile::auto_mission);
  const sim::MissionSetup setup(small_plan(), *model, {1.0, GetParam().proc_s, 5.0});
  const sim::FixedEvents events({true, false, true, false});
  sim::MissionResult expected;
  LoggedPolicy sim_policy(GetParam().decisions, [] { return 0.0; });
  sim::fly_mission(setup, sim_policy, events, {8 * 3600.0, 0, 0, true}, expected);

  SimulatedVehicle vehicle;
  LoggedPolicy policy(GetParam().decisions, [] { return 0.0; });
  ReplayedProcessing processing(events, setup.tasks().proc_s);
  auto flown = fly_on(vehicle, setup, policy, processing, {}, auto_options());
  ASSERT_TRUE(flown.result.has_value()) << flown.result.error().message;
  const auto& got = *flown.result;
  EXPECT_EQ(sim_policy.calls, policy.calls);
  ASSERT_EQ(expected.timeline.size(), got.timeline.size());
  for (std::size_t i = 1; i < expected.timeline.size(); ++i) {
    const auto& a = expected.timeline[i];
    const auto& b = got.timeline[i];
    EXPECT_EQ(a.kind, b.kind) << "event " << i;
    EXPECT_EQ(a.poi, b.poi) << "event " << i;
    const double da = a.clock_s - expected.timeline[i - 1].clock_s;
    const double db = b.clock_s - got.timeline[i - 1].clock_s;
    EXPECT_NEAR(da, db, kIntervalTolerance_s)
        << "interval before event " << i << " (" << sim::to_string(a.kind) << " " << a.poi << ")";
  }
  EXPECT_NEAR(got.mission_time_s, expected.mission_time_s, 0.001 * expected.mission_time_s);
  EXPECT_FALSE(vehicle.armed());  // landed and disarmed
  EXPECT_EQ(vehicle.vehicle().mission().size(), small_plan().poi_count() + 2);
}

INSTANTIATE_TEST_SUITE_P(
    Decisions, AutoExecutorVsSimulator,
    ::testing::Values(Case{"WaitEverywhere", {Decision::wait}},
                      Case{"GoEverywhere", {Decision::go}},
                      Case{"GoWaitWaitGo",
                           {Decision::go, Decision::wait, Decision::wait, Decision::go}},
                      Case{"GoEverywhereProcLongerThanLegs", {Decision::go}, 30.0}),
    [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// ---- abandoned missions in the store (issue 15.5): the pilot's switch, an abort ----

// A store whose one mission (day 0 at 08:00, the small plan, events at POIs 1 and 3) teaches the
// learned policy to wait at POIs 1 and 3 and go at 2 and 4: the decisions ScriptedPolicy({wait,
// go}) makes in the mode-change tests, now the store's advisor's own.
void make_taught_store(const std::string& path, const sim::MissionSetup& setup) {
  auto advisor = advisor::Advisor::open(path);
  ASSERT_TRUE(advisor) << advisor.error().message;
  ASSERT_TRUE(advisor->begin_mission(setup, 8 * 3600.0, 0));
  for (int poi = 1; poi <= 4; ++poi)
    ASSERT_TRUE(advisor->record_visit(poi, 8 * 3600.0 + 60.0 * poi, Decision::wait, poi % 2 == 1));
  ASSERT_TRUE(advisor->end_mission(8 * 3600.0 + 300));
}

// The next mission's estimates and decisions as a store's advisor begins it (day 1, 08:00).
std::vector<std::pair<double, Decision>> next_estimates(const std::string& path,
                                                        const sim::MissionSetup& setup) {
  std::vector<std::pair<double, Decision>> out;
  auto advisor = advisor::Advisor::open(path);
  if (!advisor) {
    ADD_FAILURE() << advisor.error().message;
    return out;
  }
  auto begun = advisor->begin_mission(setup, 8 * 3600.0, 1);
  if (!begun) {
    ADD_FAILURE() << begun.error().message;
    return out;
  }
  for (const auto& e : begun->estimates) out.emplace_back(e.p, e.decision);
  return out;
}

struct RecordedFly {
  Expected<RecordedFlight> flown = Error{ErrorCode::invalid_input, "not flown"};
  std::vector<std::string> lines;  // the log
};

// fly_and_record as `staygo fly --db` runs it: the store's advisor decides (day 1, stream 0).
RecordedFly fly_with_store(SimulatedVehicle& vehicle, const sim::MissionSetup& setup,
                           const std::string& db, Processing& processing,
                           LinkOptions link_options = {}, ExecutorOptions options = {}) {
  RecordedFly out;
  const Logger log = [&](const std::string& line) { out.lines.push_back(line); };
  auto advisor = advisor::Advisor::open(db);
  if (!advisor) {
    out.flown = advisor.error();
    return out;
  }
  if (auto begun = advisor->begin_mission(setup, 8 * 3600.0, 1, 0); !begun) {
    out.flown = begun.error();
    return out;
  }
  VehicleLink vl(vehicle.connection(), link_options, log, vehicle.clock());
  if (auto s = vl.wait_heartbeat(); !s) {
    out.flown = s.error();
    return out;
  }
  MissionExecutor ex(vl, setup, options, log);
  out.flown = fly_and_record(ex, processing, {8 * 3600.0, 1, 0}, {&*advisor, nullptr}, log);
  return out;
}

// The store after a flight that ended without completing: no new mission, one abandoned mission
// with the flight's code and message, whose results are the first ones of the uninterrupted
// flight `full` (the same decisions and events: the flights are the same until the switch), as
// many as that flight had by the time this one stopped; the next mission is decided exactly as
// by the store that never saw it (`taught`).
// The results the store's one abandoned mission holds (0 without one).
std::size_t abandoned_results(const std::string& db) {
  storage::OpenOptions read_only;
  read_only.mode = storage::OpenMode::read_only;
  auto store = storage::Store::open(db, read_only);
  if (!store) return 0;
  auto abandoned = store->abandoned_missions();
  return abandoned && abandoned->size() == 1 ? abandoned->front().visits.size() : 0;
}

void expect_abandoned_in(const std::string& db, const std::string& taught,
                         const sim::MissionSetup& setup, const Error& error,
                         const sim::MissionResult& full, const std::string& where) {
  storage::OpenOptions read_only;
  read_only.mode = storage::OpenMode::read_only;
  auto store = storage::Store::open(db, read_only);
  ASSERT_TRUE(store) << store.error().message;
  EXPECT_TRUE(store->problems().empty()) << store->problem_summary();
  EXPECT_EQ(*store->mission_count(), 1) << where;
  auto abandoned = store->abandoned_missions();
  ASSERT_TRUE(abandoned);
  ASSERT_EQ(abandoned->size(), 1u) << where;
  const auto& a = abandoned->front();
  EXPECT_EQ(a.code, error.code) << where;
  EXPECT_EQ(a.reason, error.message) << where;
  EXPECT_EQ(a.day, 1);
  EXPECT_EQ(a.start_clock_s, 8 * 3600.0);
  EXPECT_EQ(a.poi_count, 4);
  ASSERT_LE(a.visits.size(), full.visits.size()) << where;
  for (std::size_t i = 0; i < a.visits.size(); ++i) {
    EXPECT_EQ(a.visits[i].poi, full.visits[i].poi) << where;
    EXPECT_EQ(a.visits[i].decision, full.visits[i].decision) << where;
    EXPECT_EQ(a.visits[i].event, full.visits[i].event) << where;
  }
  std::size_t results_by_end = 0;  // of the full flight, by the moment this one stopped
  std::size_t results_before = 0;  // ... and 1.5 s before it (the switch is seen within 1.2 s)
  for (const auto& e : full.timeline) {
    if (e.kind != sim::EventKind::result) continue;
    results_by_end += e.clock_s <= a.end_clock_s ? 1 : 0;
    results_before += e.clock_s <= a.end_clock_s - 1.5 ? 1 : 0;
  }
  EXPECT_LE(a.visits.size(), results_by_end) << where << ": ended at " << a.end_clock_s;
  EXPECT_GE(a.visits.size(), results_before) << where << ": ended at " << a.end_clock_s;
  if (!a.visits.empty()) {
    EXPECT_GE(a.end_clock_s, a.visits.back().clock_s);
  }
  EXPECT_EQ(next_estimates(db, setup), next_estimates(taught, setup)) << where;
}

TEST(AutoExecutor, RefusedUploadAbortsOnTheGroundWithAClearMessage) {
  const auto model = flight::make_kinematic_model({}, flight::Profile::auto_mission);
  const sim::MissionSetup setup(small_plan(), *model, {1.0, 10.0, 5.0});
  vehicle::VehicleConfig config;
  config.max_mission_items = 3;  // the plan needs 6
  SimulatedVehicle vehicle({}, config);
  policies::ScriptedPolicy policy({Decision::wait});
  const sim::FixedEvents events({false, false, false, false});
  ReplayedProcessing processing(events, 10.0);
  auto flown = fly_on(vehicle, setup, policy, processing, {}, auto_options());
  ASSERT_FALSE(flown.result.has_value());
  EXPECT_EQ(flown.result.error().code, ErrorCode::vehicle_refused);
  EXPECT_NE(flown.result.error().message.find(
                "mission upload refused by the vehicle: MAV_MISSION_NO_SPACE"),
            std::string::npos)
      << flown.result.error().message;
  EXPECT_FALSE(vehicle.armed());  // never armed: nothing flew
  for (const auto& c : vehicle.log()) EXPECT_NE(c, "400:1") << "armed after a refused upload";
  ASSERT_FALSE(flown.errors.empty());
  EXPECT_NE(flown.errors.back().find("mission aborted"), std::string::npos);
}

TEST(AutoExecutor, MissingRequestsAndALostLinkAbortTheUploadCleanly) {
  const auto model = flight::make_kinematic_model({}, flight::Profile::auto_mission);
  const sim::MissionSetup setup(small_plan(), *model, {1.0, 10.0, 5.0});
  const sim::FixedEvents events({false, false, false, false});
  {
    SimulatedVehicle vehicle;
    vehicle.drop([](const mavlink::Message& m) {
      return std::holds_alternative<mavlink::MissionRequestInt>(m);
    });
    policies::ScriptedPolicy policy({Decision::wait});
    ReplayedProcessing processing(events, 10.0);
    auto flown = fly_on(vehicle, setup, policy, processing, {}, auto_options());
    ASSERT_FALSE(flown.result.has_value());
    EXPECT_EQ(flown.result.error().code, ErrorCode::link_timeout);
    EXPECT_NE(flown.result.error().message.find("no MISSION_REQUEST_INT for item 0"),
              std::string::npos)
        << flown.result.error().message;
    EXPECT_FALSE(vehicle.armed());
  }
  {
    SimulatedVehicle vehicle;
    bool cut = false;
    vehicle.drop([&](const mavlink::Message& m) {
      if (const auto* r = std::get_if<mavlink::MissionRequestInt>(&m); r && r->seq == 3) cut = true;
      return cut;  // the link dies at the request for item 3
    });
    policies::ScriptedPolicy policy({Decision::wait});
    ReplayedProcessing processing(events, 10.0);
    LinkOptions lo;
    lo.heartbeat_timeout_s = 1.0;
    auto flown = fly_on(vehicle, setup, policy, processing, lo, auto_options());
    ASSERT_FALSE(flown.result.has_value());
    EXPECT_EQ(flown.result.error().code, ErrorCode::link_lost);
    EXPECT_NE(flown.result.error().message.find("mission upload: link lost"), std::string::npos)
        << flown.result.error().message;
    EXPECT_FALSE(vehicle.armed());
    EXPECT_EQ(vehicle.vehicle().mission().size(), 0u);  // nothing half-stored
  }
}

// The pilot's choice stands in AUTO too: a switch to LOITER at any moment ends the mission as
// pilot_override, without BRAKE or RTL, recorded in the store as an abandoned mission.
TEST(AutoExecutor, APilotsModeChangeIsRespected) {
  const auto model = flight::make_kinematic_model({}, flight::Profile::auto_mission);
  const sim::MissionSetup setup(small_plan(), *model, {1.0, 10.0, 5.0});
  const sim::FixedEvents events({true, false, true, false});
  storage::testing::fixtures::TempDir dir;
  const auto taught = dir.file("taught.db");
  make_taught_store(taught, setup);
  sim::MissionResult full;
  {
    SimulatedVehicle vehicle;
    const auto db = dir.file("full.db");
    std::filesystem::copy_file(taught, db);
    ReplayedProcessing processing(events, 10.0);
    auto flown = fly_with_store(vehicle, setup, db, processing, {}, auto_options());
    ASSERT_TRUE(flown.flown.has_value()) << flown.flown.error().message;
    full = flown.flown->result;
  }
  SplitMix64 rng(15);
  std::set<std::size_t> results_seen;
  for (int k = 0; k < 6; ++k) {
    const double at_s = 25.0 + 85.0 * rng.next_unit();  // in AUTO: after takeoff, before LAND
    SimulatedVehicle vehicle;
    vehicle.pilot_sets_mode_at(at_s, mavlink::copter_mode::loiter);
    const auto db = dir.file(fmt::format("switch{}.db", k));
    std::filesystem::copy_file(taught, db);
    ReplayedProcessing processing(events, 10.0);
    auto flown = fly_with_store(vehicle, setup, db, processing, {}, auto_options());
    ASSERT_FALSE(flown.flown.has_value()) << at_s;
    const Error& error = flown.flown.error();
    EXPECT_EQ(error.code, ErrorCode::pilot_override) << at_s << " s: " << error.message;
    EXPECT_NE(error.message.find("left AUTO"), std::string::npos) << error.message;
    EXPECT_LE(vehicle.clock().now_s() - vehicle.pilot_switched_s(), 1.2) << at_s;
    for (const auto& c : vehicle.log()) {
      EXPECT_NE(c, "176:17") << at_s << " s: BRAKE over the pilot";
      EXPECT_NE(c, "176:6") << at_s << " s: RTL over the pilot";
    }
    expect_abandoned_in(db, taught, setup, error, full, fmt::format("AUTO, switch at {} s", at_s));
    results_seen.insert(abandoned_results(db));
  }
  EXPECT_GT(results_seen.size(), 2u) << "the moments hardly differ in what was flown";
}

// Processing that never answers (a hung on-board job): the executor's own timeout ends it.
class SilentProcessing final : public Processing {
 public:
  Status start(int, int, double, double) override {
    ++started;
    return Ok{};
  }
  Expected<std::optional<ProcessingResult>> poll(double) override {
    return std::optional<ProcessingResult>{};
  }
  int started = 0;
};

// Issue 25.7: a vehicle's and a processing job's failures carry their own codes into the
// store's abandoned mission (once they were all invalid_input, as if the user had erred).
TEST(Executor, VehicleFailuresAreRecordedWithTheirOwnCodes) {
  const auto model = flight::make_kinematic_model({}, flight::Profile::guided);
  const sim::MissionSetup setup(small_plan(), *model, {1.0, 10.0, 5.0});
  storage::testing::fixtures::TempDir dir;
  const auto taught = dir.file("taught.db");
  make_taught_store(taught, setup);
  const auto abandoned_code = [](const std::string& db) -> std::string {
    auto store = storage::Store::open(db);
    if (!store) return store.error().message;
    auto abandoned = store->abandoned_missions();
    if (!abandoned || abandoned->size() != 1) return "not one abandoned mission";
    EXPECT_TRUE(store->problems().empty()) << store->problem_summary();
    return std::string(to_string(abandoned->front().code));
  };
  {
    // The processing of POI 1 never answers: process_timeout after process_timeout_s.
    SimulatedVehicle vehicle;
    const auto db = dir.file("timeout.db");
    std::filesystem::copy_file(taught, db);
    SilentProcessing processing;
    ExecutorOptions options;
    options.process_timeout_s = 20;
    auto flown = fly_with_store(vehicle, setup, db, processing, {}, options);
    ASSERT_FALSE(flown.flown.has_value());
    EXPECT_EQ(flown.flown.error().code, ErrorCode::process_timeout) << flown.flown.error().message;
    EXPECT_EQ(processing.started, 1);
    EXPECT_EQ(abandoned_code(db), "process_timeout");
    ASSERT_FALSE(flown.lines.empty());
    EXPECT_NE(flown.lines.back().find("process_timeout: recorded in the store"), std::string::npos)
        << flown.lines.back();
  }
  {
    // No LOCAL_POSITION_NED ever arrives (no EKF origin): no_position, nothing flown.
    SimulatedVehicle vehicle;
    vehicle.drop([](const mavlink::Message& m) {
      return std::holds_alternative<mavlink::LocalPositionNed>(m);
    });
    const auto db = dir.file("nopos.db");
    std::filesystem::copy_file(taught, db);
    const sim::FixedEvents events({false, false, false, false});
    ReplayedProcessing processing(events, 10.0);
    auto flown = fly_with_store(vehicle, setup, db, processing, {}, {});
    ASSERT_FALSE(flown.flown.has_value());
    EXPECT_EQ(flown.flown.error().code, ErrorCode::no_position) << flown.flown.error().message;
    EXPECT_FALSE(vehicle.armed());
    EXPECT_EQ(abandoned_code(db), "no_position");
  }
}

// staygo's own AUTO mission read back as the operator's (fly --mode auto without --plan): its
// held waypoints are the plan's POIs, the last one the way home.
TEST(AutoExecutor, DownloadedMissionIsThePlan) {
  SimulatedVehicle vehicle;
  const Logger log = [](const std::string&) {};
  VehicleLink vl(vehicle.connection(), {}, log, vehicle.clock());
  ASSERT_TRUE(vl.wait_heartbeat().has_value());
  const mission::Plan plan = small_plan();
  GlobalSample ground;
  ground.lat_degE7 = 0;
  ground.lon_degE7 = 0;
  ASSERT_TRUE(upload_mission(vl, mission_items(plan, ground, ExecutorOptions{})).has_value());
  auto items = download_mission(vl);
  ASSERT_TRUE(items.has_value()) << items.error().message;
  auto back = read_operator_mission(*items, {}, ExecutorOptions{}.mission_alt_m);
  ASSERT_TRUE(back.has_value()) << back.error().message;
  ASSERT_EQ(back->plan.poi_count(), plan.poi_count());  // the last waypoint, at home, is not a POI
  for (std::size_t i = 0; i < plan.poi_count(); ++i) {
    // degE7 rounding: within 1 cm of the plan's offsets from home
    EXPECT_NEAR(back->plan.pois[i].x_m, plan.pois[i].x_m - plan.home.x_m, 0.01) << i;
    EXPECT_NEAR(back->plan.pois[i].y_m, plan.pois[i].y_m - plan.home.y_m, 0.01) << i;
  }
  // A mission with another kind of item is refused, naming it.
  auto odd = *items;
  odd[2].command = 183;  // DO_SET_SERVO
  auto refused = read_operator_mission(odd, {}, ExecutorOptions{}.mission_alt_m);
  ASSERT_FALSE(refused.has_value());
  EXPECT_NE(refused.error().message.find("item 2 (MAV_CMD 183)"), std::string::npos)
      << refused.error().message;
}

TEST(Executor, DeniedTakeoffDisarmsOnTheGround) {
  const auto model = flight::make_kinematic_model({}, flight::Profile::guided);
  const sim::MissionSetup setup(small_plan(), *model, {1.0, 10.0, 5.0});
  SimulatedVehicle vehicle([](uint16_t c, float) { return c == mavlink::cmd::nav_takeoff; });
  policies::ScriptedPolicy policy({Decision::wait});
  const sim::FixedEvents events({false, false, false, false});
  ReplayedProcessing processing(events, 10.0);
  auto flown = fly_on(vehicle, setup, policy, processing);
  ASSERT_FALSE(flown.result.has_value());
  EXPECT_NE(flown.result.error().message.find("MAV_CMD_NAV_TAKEOFF refused (DENIED) twice"),
            std::string::npos)
      << flown.result.error().message;
  const auto log = vehicle.log();
  // Two takeoff attempts (the retry), then the disarm: on the ground, not BRAKE and RTL.
  EXPECT_EQ(std::count(log.begin(), log.end(), "22:0"), 2);
  EXPECT_FALSE(vehicle.armed());
  EXPECT_EQ(log.back(), "400:0");  // our disarm (MAV_CMD_COMPONENT_ARM_DISARM 0), not BRAKE/RTL
}

TEST(Executor, DeniedLandingBrakesThenReturnsToLaunch) {
  const auto model = flight::make_kinematic_model({}, flight::Profile::guided);
  mission::Plan plan = small_plan();
  plan.pois.resize(1);
  const sim::MissionSetup setup(plan, *model, {1.0, 2.0, 5.0});
  SimulatedVehicle vehicle([](uint16_t c, float p) {
    return c == mavlink::cmd::do_set_mode && p == float(mavlink::copter_mode::land);
  });
  policies::ScriptedPolicy policy({Decision::wait});
  const sim::FixedEvents events({false});
  ReplayedProcessing processing(events, 2.0);
  auto flown = fly_on(vehicle, setup, policy, processing);
  ASSERT_FALSE(flown.result.has_value());
  EXPECT_NE(flown.result.error().message.find("LAND"), std::string::npos);
  const auto log = vehicle.log();
  ASSERT_GE(log.size(), 2u);
  EXPECT_EQ(log[log.size() - 2], "176:17");  // BRAKE
  EXPECT_EQ(log.back(), "176:6");            // then RTL
  EXPECT_EQ(vehicle.mode(), mavlink::copter_mode::rtl);
}

TEST(Executor, LinkLossIsDetectedAndReported) {
  const auto model = flight::make_kinematic_model({}, flight::Profile::guided);
  mission::Plan plan = small_plan();
  plan.pois.resize(1);
  const sim::MissionSetup setup(plan, *model, {1.0, 2.0, 5.0});
  SimulatedVehicle vehicle;
  policies::ScriptedPolicy policy({Decision::wait});
  const sim::FixedEvents events({false});
  ReplayedProcessing processing(events, 2.0);
  vehicle.silent_from(15.0);  // in the air, on the way to the POI
  LinkOptions lo;
  lo.heartbeat_timeout_s = 0.5;
  auto flown = fly_on(vehicle, setup, policy, processing, lo);
  ASSERT_FALSE(flown.result.has_value());
  EXPECT_NE(flown.result.error().message.find("link lost: no HEARTBEAT from the vehicle for 0.5 s"),
            std::string::npos)
      << flown.result.error().message;
}

// A pilot (a second GCS) switches the vehicle to LOITER at moments spread over the whole
// mission: takeoff, legs, sensing, processing, the actions, the landing. Each time the mission
// is abandoned within about one HEARTBEAT (1 s) of the switch, never at the end of a wait,
// staygo sends nothing after it (no BRAKE, no RTL over the pilot's choice), and the store holds
// it as an abandoned mission (pilot_override), not learned from. The store's advisor decides
// (wait at POIs 1 and 3, go at 2 and 4), as `fly --db` does.
TEST(Executor, APilotsModeChangeIsSeenAtOnceAndRespected) {
  const auto model = flight::make_kinematic_model({}, flight::Profile::guided);
  const sim::MissionSetup setup(small_plan(), *model, {1.0, 30.0, 5.0});
  const sim::FixedEvents events({true, false, true, false});
  storage::testing::fixtures::TempDir dir;
  const auto taught = dir.file("taught.db");
  make_taught_store(taught, setup);
  double mission_end_s = 0;
  sim::MissionResult full;
  {
    SimulatedVehicle vehicle;
    const auto db = dir.file("full.db");
    std::filesystem::copy_file(taught, db);
    ReplayedProcessing processing(events, 30.0);
    auto flown = fly_with_store(vehicle, setup, db, processing);
    ASSERT_TRUE(flown.flown.has_value()) << flown.flown.error().message;
    full = flown.flown->result;
    mission_end_s = vehicle.clock().now_s();
    std::vector<Decision> decided;
    for (const auto& v : full.visits) decided.push_back(v.decision);
    ASSERT_EQ(decided,
              (std::vector<Decision>{Decision::wait, Decision::go, Decision::wait, Decision::go}));
  }
  // The mode comes in the 1 Hz HEARTBEAT: a switch less than a HEARTBEAT before staygo's own
  // LAND command is not seen yet, and LAND replaces it (README, "Failures"). Such moments are
  // not drawn. The vehicle time of that command: the landing's clock, from the end's.
  double land_command_s = 0;
  for (const auto& e : full.timeline)
    if (e.kind == sim::EventKind::land_start)
      land_command_s = mission_end_s - (full.timeline.back().clock_s - e.clock_s);
  SplitMix64 rng(2026);
  std::set<std::size_t> results_seen;
  for (int k = 0; k < 12; ++k) {
    double at_s = 2.0 + (mission_end_s - 4.0) * rng.next_unit();
    while (at_s > land_command_s - 1.2 && at_s <= land_command_s)
      at_s = 2.0 + (mission_end_s - 4.0) * rng.next_unit();
    SimulatedVehicle vehicle;
    vehicle.pilot_sets_mode_at(at_s, mavlink::copter_mode::loiter);
    const auto db = dir.file(fmt::format("switch{}.db", k));
    std::filesystem::copy_file(taught, db);
    ReplayedProcessing processing(events, 30.0);
    auto flown = fly_with_store(vehicle, setup, db, processing);
    ASSERT_FALSE(flown.flown.has_value()) << "switch at " << at_s << " s went unnoticed";
    const Error& error = flown.flown.error();
    EXPECT_EQ(error.code, ErrorCode::pilot_override) << at_s << " s: " << error.message;
    EXPECT_NE(error.message.find("LOITER"), std::string::npos);
    const double switched_s = vehicle.pilot_switched_s();
    ASSERT_FALSE(std::isnan(switched_s));
    EXPECT_LE(vehicle.clock().now_s() - switched_s, 1.2) << "switch at " << at_s << " s";
    EXPECT_EQ(vehicle.mode(), mavlink::copter_mode::loiter) << at_s << " s";
    EXPECT_TRUE(vehicle.armed());
    // The operator's ground station is told, as a WARNING, that staygo stopped.
    ASSERT_FALSE(vehicle.texts().empty());
    EXPECT_EQ(vehicle.texts().back().text_string(), "staygo: pilot override, stopped");
    EXPECT_EQ(vehicle.texts().back().severity, static_cast<uint8_t>(mavlink::Severity::warning));
    for (const auto& c : vehicle.log()) {
      EXPECT_NE(c, "176:17") << at_s << " s: BRAKE over the pilot";
      EXPECT_NE(c, "176:6") << at_s << " s: RTL over the pilot";
    }
    ASSERT_GE(flown.lines.size(), 2u);
    EXPECT_NE(flown.lines[flown.lines.size() - 2].find("mission abandoned"), std::string::npos)
        << flown.lines[flown.lines.size() - 2];
    EXPECT_NE(flown.lines.back().find(fmt::format(
                  "pilot_override: recorded in the store {} as abandoned mission 1", db)),
              std::string::npos)
        << flown.lines.back();
    expect_abandoned_in(db, taught, setup, error, full, fmt::format("switch at {} s", at_s));
    results_seen.insert(abandoned_results(db));
  }
  // The moments reach every stage: abandoned before the first result and after the last.
  EXPECT_GE(results_seen.size(), 3u);
  EXPECT_EQ(*results_seen.begin(), 0u);
  EXPECT_EQ(*results_seen.rbegin(), 4u);
}

// An abort (the link lost in flight) is recorded the same way, with its own code, after the
// safe action (BRAKE then RTL, sent though the vehicle is no longer heard), in GUIDED and AUTO.
TEST(Executor, ALostLinkIsRecordedAsAnAbandonedMission) {
  for (const auto mode : {FlightMode::guided, FlightMode::auto_mission}) {
    const auto profile =
        mode == FlightMode::guided ? flight::Profile::guided : flight::Profile::auto_mission;
    const auto model = flight::make_kinematic_model({}, profile);
    const sim::MissionSetup setup(small_plan(), *model, {1.0, 10.0, 5.0});
    const sim::FixedEvents events({true, false, true, false});
    storage::testing::fixtures::TempDir dir;
    const auto taught = dir.file("taught.db");
    make_taught_store(taught, setup);
    ExecutorOptions options;
    options.mode = mode;
    sim::MissionResult full;
    double mission_end_s = 0;
    {
      SimulatedVehicle vehicle;
      const auto db = dir.file("full.db");
      std::filesystem::copy_file(taught, db);
      ReplayedProcessing processing(events, 10.0);
      auto flown = fly_with_store(vehicle, setup, db, processing, {}, options);
      ASSERT_TRUE(flown.flown.has_value()) << flown.flown.error().message;
      full = flown.flown->result;
      mission_end_s = vehicle.clock().now_s();
    }
    SimulatedVehicle vehicle;
    vehicle.silent_from(0.6 * mission_end_s);  // in the air, past POI 2's result
    const auto db = dir.file("lost.db");
    std::filesystem::copy_file(taught, db);
    ReplayedProcessing processing(events, 10.0);
    LinkOptions lo;
    lo.heartbeat_timeout_s = 2.5;  // HEARTBEATs come at 1 Hz
    auto flown = fly_with_store(vehicle, setup, db, processing, lo, options);
    const std::string where(to_string(mode));
    ASSERT_FALSE(flown.flown.has_value()) << where;
    const Error& error = flown.flown.error();
    EXPECT_EQ(error.code, ErrorCode::link_lost) << where << ": " << error.message;
    const auto log = vehicle.log();
    EXPECT_NE(std::find(log.begin(), log.end(), "176:17"), log.end()) << where << ": no BRAKE";
    EXPECT_NE(std::find(log.begin(), log.end(), "176:6"), log.end()) << where << ": no RTL";
    ASSERT_FALSE(flown.lines.empty());
    EXPECT_NE(flown.lines.back().find("link_lost: recorded in the store"), std::string::npos)
        << flown.lines.back();
    expect_abandoned_in(db, taught, setup, error, full, where);
    auto store = storage::Store::open(db);
    ASSERT_TRUE(store);
    EXPECT_GE(store->abandoned_missions()->front().visits.size(), 2u) << where;
  }
}

TEST(Calibrate, EmulatorGivesBackTheFlightModel) {
  SimulatedVehicle vehicle;
  std::vector<std::string> lines;
  const Logger log = [&](const std::string& l) { lines.push_back(l); };
  VehicleLink vl(vehicle.connection(), {}, log, vehicle.clock());
  ASSERT_TRUE(vl.wait_heartbeat().has_value());
  CalibrationPlan plan;
  plan.procs_s = {2, 6, 10, 14};
  auto rows = calibrate(vl, ExecutorOptions{}, plan, log);
  ASSERT_TRUE(rows.has_value()) << rows.error().message;
  const auto model = flight::make_kinematic_model({}, flight::Profile::guided);
  ASSERT_EQ(rows->size(), 1 + plan.legs_m.size() + plan.procs_s.size() + 1);
  for (const auto& r : *rows) {
    double expected = 0;
    if (r.kind == "takeoff") expected = model->takeoff_time_s();
    if (r.kind == "land") expected = model->land_time_s();
    if (r.kind == "leg") expected = model->leg_time_s(r.leg_m);
    if (r.kind == "penalty") expected = model->penalty_time_s(r.leg_m, *r.proc_s);
    EXPECT_NEAR(r.time_s, expected, 0.02 * expected)
        << r.kind << " " << r.leg_m << " " << r.proc_s.value_or(0);
  }
}

// ---- the vehicle's own parameters (issue 15.4) ----

// A vehicle at ArduCopter's defaults (WPNAV_SPEED 1000 cm/s), the run given no file: the
// model comes from the vehicle's values, so the policy's gains and penalties and the flown
// timeline are those of `simulate --params` with a file that says WPNAV_SPEED 1000, read here
// by the parameter-file reader (an independent path), and not the paper's 4 m/s.
TEST(VehicleParams, TheVehiclesWpnavSpeedMakesTheModel) {
  vehicle::VehicleConfig config;
  config.params = flight::arducopter_defaults();
  SimulatedVehicle vehicle({}, config);
  std::vector<std::string> log;
  VehicleLink link(
      vehicle.connection(), {}, [&](const std::string& l) { log.push_back(l); }, vehicle.clock());
  ASSERT_TRUE(link.wait_heartbeat());
  auto read = read_flight_params(link, flight::Profile::guided, FileParams{}, ParamsFrom::check);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_DOUBLE_EQ(read->params.wpnav_speed_mps, 10.0);
  EXPECT_TRUE(read->disagreements.empty());
  ASSERT_EQ(read->used.size(), flight::vehicle_params_used(flight::Profile::guided).size());
  for (const auto& u : read->used) EXPECT_EQ(u.source, "vehicle") << u.name;
  EXPECT_EQ(read->used.front().name, "WPNAV_SPEED");
  EXPECT_EQ(read->used.front().value, 1000.0);

  std::istringstream file_text("WPNAV_SPEED,1000\n");
  auto from_file = flight::parse_param_file(file_text, "copter.parm");
  ASSERT_TRUE(from_file);
  const auto file_model = flight::make_kinematic_model(from_file->params, flight::Profile::guided);
  const auto paper_model = flight::make_kinematic_model({}, flight::Profile::guided);
  const auto vehicle_model = flight::make_kinematic_model(read->params, flight::Profile::guided);
  const mission::TaskTimes tasks{1.0, 10.0, 5.0};
  const sim::MissionSetup from_vehicle(small_plan(), *vehicle_model, tasks);
  const sim::MissionSetup expected_setup(small_plan(), *file_model, tasks);
  const sim::MissionSetup paper(small_plan(), *paper_model, tasks);
  ASSERT_EQ(from_vehicle.legs().size(), expected_setup.legs().size());
  for (std::size_t i = 0; i < from_vehicle.legs().size(); ++i) {
    EXPECT_EQ(from_vehicle.legs()[i].flight_s, expected_setup.legs()[i].flight_s) << i;
    EXPECT_LT(from_vehicle.legs()[i].flight_s, 0.8 * paper.legs()[i].flight_s) << i;
  }

  const sim::FixedEvents events({true, false, true, false});
  sim::MissionResult expected;
  policies::ScriptedPolicy sim_policy({Decision::go, Decision::wait});
  sim::fly_mission(expected_setup, sim_policy, events, {8 * 3600.0, 0, 0, true}, expected);
  policies::ScriptedPolicy policy({Decision::go, Decision::wait});
  ReplayedProcessing processing(events, tasks.proc_s);
  MissionExecutor ex(link, from_vehicle, ExecutorOptions::from(read->params), {});
  auto flown = ex.fly(policy, processing, {8 * 3600.0, 0, 0});
  ASSERT_TRUE(flown) << flown.error().message;
  expect_same_timeline(expected, *flown);
}

// A file that sets WPNAV_SPEED 400 against the vehicle's 1000: refused (invalid_input, the
// CLI's exit status 2) in one line naming the parameter, both values and their sources,
// before anything is commanded; --params-from vehicle / file choose whose value flies.
TEST(VehicleParams, ADisagreeingFileIsRefusedUnlessTheUserChose) {
  vehicle::VehicleConfig config;
  config.params = flight::arducopter_defaults();
  SimulatedVehicle vehicle({}, config);
  VehicleLink link(
      vehicle.connection(), {}, [](const std::string&) {}, vehicle.clock());
  ASSERT_TRUE(link.wait_heartbeat());
  std::istringstream text("# paper\nWPNAV_SPEED,400\nWPNAV_ACCEL,250\n");
  auto parsed = flight::parse_param_file_lines(text, "paper.parm");
  ASSERT_TRUE(parsed);
  const FileParams file{parsed->file.params, "paper.parm", parsed->lines};

  auto refused = read_flight_params(link, flight::Profile::guided, file, ParamsFrom::check);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::invalid_input);
  const std::string& m = refused.error().message;
  EXPECT_NE(m.find("WPNAV_SPEED 400 cm/s (paper.parm:2) vs 1000 cm/s (vehicle)"), std::string::npos)
      << m;
  EXPECT_EQ(m.find("WPNAV_ACCEL"), std::string::npos) << m;  // the file agrees there
  EXPECT_EQ(m.find('\n'), std::string::npos);
  for (const auto& c : vehicle.log()) EXPECT_EQ(c.rfind("param:", 0), 0u) << c;  // nothing else
  EXPECT_FALSE(vehicle.armed());

  auto vehicle_wins = read_flight_params(link, flight::Profile::guided, file, ParamsFrom::vehicle);
  ASSERT_TRUE(vehicle_wins) << vehicle_wins.error().message;
  EXPECT_DOUBLE_EQ(vehicle_wins->params.wpnav_speed_mps, 10.0);
  ASSERT_EQ(vehicle_wins->disagreements.size(), 1u);
  EXPECT_EQ(vehicle_wins->warnings.size(), 1u);

  auto file_wins = read_flight_params(link, flight::Profile::guided, file, ParamsFrom::file);
  ASSERT_TRUE(file_wins) << file_wins.error().message;
  EXPECT_DOUBLE_EQ(file_wins->params.wpnav_speed_mps, 4.0);
  EXPECT_EQ(file_wins->used.front().source, "paper.parm:2");
  EXPECT_EQ(file_wins->used[1].source, "paper.parm:3");  // the file's wherever it sets one
  EXPECT_EQ(file_wins->used[2].name, "PSC_JERK_XY");
  EXPECT_EQ(file_wins->used[2].source, "vehicle");  // not in the file: the vehicle's
}

// A parameter the vehicle never answers (ArduPilot sends nothing for a name it lacks): the
// request is resent param_retries times, param_timeout_s apart (in simulated time), then one
// error names it; the others were read. With --params-from file the file's value stands in.
TEST(VehicleParams, AnUnansweredParameterIsAnErrorAfterTheRetries) {
  SimulatedVehicle vehicle({}, {}, "PSC_JERK_XY");
  VehicleLink link(
      vehicle.connection(), {}, [](const std::string&) {}, vehicle.clock());
  ASSERT_TRUE(link.wait_heartbeat());
  const double t0 = vehicle.clock().now_s();
  auto read = read_flight_params(link, flight::Profile::guided, FileParams{}, ParamsFrom::check);
  ASSERT_FALSE(read);
  EXPECT_EQ(read.error().code, ErrorCode::link_timeout);
  EXPECT_NE(read.error().message.find("PARAM_REQUEST_READ for PSC_JERK_XY (4 requests 1 s apart)"),
            std::string::npos)
      << read.error().message;
  const LinkOptions defaults;
  const auto log = vehicle.log();
  EXPECT_EQ(std::count(log.begin(), log.end(), "param:PSC_JERK_XY"), defaults.param_retries + 1);
  EXPECT_EQ(std::count(log.begin(), log.end(), "param:WPNAV_SPEED"), 1);  // answered at once
  const double waited = vehicle.clock().now_s() - t0;
  EXPECT_GE(waited, (defaults.param_retries + 1) * defaults.param_timeout_s);
  EXPECT_LT(waited, (defaults.param_retries + 1) * defaults.param_timeout_s + 1.0);

  std::istringstream text("PSC_JERK_XY 5\n");
  auto parsed = flight::parse_param_file_lines(text, "mine.parm");
  ASSERT_TRUE(parsed);
  auto stand_in =
      read_flight_params(link, flight::Profile::guided,
                         {parsed->file.params, "mine.parm", parsed->lines}, ParamsFrom::file);
  ASSERT_TRUE(stand_in) << stand_in.error().message;
  ASSERT_EQ(stand_in->warnings.size(), 1u);
  EXPECT_NE(stand_in->warnings[0].find("did not answer for PSC_JERK_XY"), std::string::npos);
}

}  // namespace
}  // namespace staygo::executor
