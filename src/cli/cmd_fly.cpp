// staygo fly: the mission executor. Flies one mission on a vehicle over MAVLink (ArduCopter
// GUIDED), deciding at each POI with the simulator's policies, and records the mission in the
// experience store (--db). Outputs compare directly with `staygo simulate`.
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "advisor/advisor.hpp"
#include "cli/checks.hpp"
#include "cli/command.hpp"
#include "cli/mission_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/policy_options.hpp"
#include "cli/setup_options.hpp"
#include "cli/vehicle_connection.hpp"
#include "core/text.hpp"
#include "executor/mission_executor.hpp"
#include "executor/processing.hpp"
#include "sim/mission_log.hpp"
#include "world/trace.hpp"

namespace staygo::cli {
namespace {

struct FlyOptions {
  std::string connect;
  SetupOptions setup;
  PolicyOptions policy;
  std::string db;
  std::string process;
  std::string events;
  std::string timeline_file;
  std::string log_file;
  bool json = false;
  int sysid = 255;
  double telemetry_hz = 50;
  double link_timeout_s = 5;
  double connect_timeout_s = 15;
  double process_timeout_s = 600;
};

struct EventsSpec {
  int trace = 0;
  int day = 0;
};

Expected<EventsSpec> parse_events(const std::string& text) {
  const auto bad = Error{fmt::format("--events {}: expected trace:K:DAY", quote_value(text))};
  if (!text.starts_with("trace:")) return bad;
  const std::string rest = text.substr(6);
  const auto colon = rest.find(':');
  if (colon == std::string::npos) return bad;
  const auto k = parse_int(rest.substr(0, colon));
  const auto d = parse_int(rest.substr(colon + 1));
  if (!k || !d || *k < 0 || *d < 0 || *k > kIntMax || *d > kIntMax) return bad;
  return EventsSpec{static_cast<int>(*k), static_cast<int>(*d)};
}

// The advisor's decisions as a simulator policy: the executor calls decide() only; the
// mission is begun before takeoff and closed after landing, by run_fly.
class AdvisorPolicy final : public policies::Policy {
 public:
  explicit AdvisorPolicy(storage::Advisor& advisor) : advisor_(advisor) {}
  std::string name() const override { return advisor_.policy().name(); }
  policies::Decision decide(const policies::VisitContext& visit) override {
    auto advice = advisor_.decide(visit.poi, visit.clock_s);
    if (!advice) {
      if (status_) status_ = advice.error();
      return policies::Decision::wait;
    }
    return advice->decision;
  }
  // Each result goes to the advisor as soon as it is known, so the policy learns in flight.
  void observe(const policies::VisitOutcome& visit) override {
    if (!status_) return;
    if (auto s = advisor_.record_visit(visit.poi, visit.clock_s, visit.decision, visit.event); !s)
      status_ = s.error();
  }
  const Status& status() const { return status_; }

 private:
  storage::Advisor& advisor_;
  Status status_ = Ok{};
};

int run_fly(const FlyOptions& o) {
  auto setup = resolve(o.setup);
  if (!setup) return input_error(setup.error().message);
  const auto& w = *setup->world;
  if (!o.process.empty() && !o.events.empty())
    return input_error("--process and --events are alternatives: give one");
  if (o.process.empty() && o.events.empty())
    return input_error("processing: give --process CMD or --events trace:K:DAY");
  std::optional<EventsSpec> events_spec;
  std::optional<world::Trace> trace;
  if (!o.events.empty()) {
    auto e = parse_events(o.events);
    if (!e) return input_error(e.error().message);
    events_spec = *e;
    trace = world::generate_trace(w, static_cast<std::uint64_t>(e->trace));
    if (e->day >= trace->day_count())
      return input_error(fmt::format("--events {}: day {} is outside the world's days 0..{}",
                                     o.events, e->day, trace->day_count() - 1));
  }
  if (o.sysid < 1 || o.sysid > 255) return input_error("--sysid must be 1..255");
  if (auto c = check_connect(o.connect); !c) return input_error(c.error().message);

  // The policy: the store's advisor with --db, else a fresh one (learned: no experience).
  std::unique_ptr<policies::Policy> own_policy;
  std::optional<storage::Advisor> advisor;
  std::unique_ptr<AdvisorPolicy> advisor_policy;
  int day = events_spec ? events_spec->day : 0;
  const std::uint64_t stream = events_spec ? static_cast<std::uint64_t>(events_spec->trace) : 0;
  if (!o.db.empty()) {
    auto opened = open_store_advisor(o.db, o.policy);
    if (!opened) return store_error(opened.error());
    advisor.emplace(std::move(*opened));
    for (const auto& warning : advisor->warnings())
      fmt::print(stderr, "staygo: warning: {}\n", warning);
    auto stored = advisor->missions();
    if (!stored) return input_error(stored.error().message);
    const int next_day = stored->empty() ? 0 : stored->back().day + 1;
    if (events_spec && events_spec->day < next_day)
      return input_error(
          fmt::format("--events {}: {} already holds days up to {}", o.events, o.db, next_day - 1));
    if (!events_spec) day = next_day;
    auto begun = advisor->begin_mission(*setup->mission, setup->start_clock_s, day, stream);
    if (!begun) return input_error(begun.error().message);
    advisor_policy = std::make_unique<AdvisorPolicy>(*advisor);
  } else {
    auto made = make_policy(o.policy, w);
    if (!made) return input_error(made.error().message);
    own_policy = std::move(*made);
  }
  policies::Policy& policy = advisor_policy ? *advisor_policy : *own_policy;

  std::unique_ptr<executor::Processing> processing;
  std::optional<sim::TraceDay> trace_day;
  if (trace) {
    trace_day.emplace(*trace, events_spec->day);
    processing =
        std::make_unique<executor::ReplayedProcessing>(*trace_day, setup->mission->tasks().proc_s);
  } else {
    processing = std::make_unique<executor::CommandProcessing>(o.process);
  }

  const executor::Logger log = [](const std::string& line) {
    fmt::print(stderr, "staygo fly: {}\n", line);
  };
  flight::FlightParams params;
  if (!o.setup.params_file.empty()) {
    if (auto p = flight::load_param_file(o.setup.params_file)) params = p->params;
  }
  executor::LinkOptions link_options;
  link_options.heartbeat_timeout_s = o.link_timeout_s;
  link_options.connect_timeout_s = o.connect_timeout_s;
  auto session =
      connect_vehicle(o.connect, static_cast<uint8_t>(o.sysid), link_options, params, log);
  if (!session) {
    log(session.error().message);
    return 1;
  }
  executor::VehicleLink& vehicle = *session->link;
  auto options = executor::ExecutorOptions::from(params);
  options.telemetry_hz = o.telemetry_hz;
  options.process_timeout_s = o.process_timeout_s;
  executor::MissionExecutor ex(vehicle, *setup->mission, options, log);
  auto result = ex.fly(policy, *processing, {setup->start_clock_s, day, stream});
  if (!result) {
    if (advisor) advisor->abandon_mission();
    log("nothing was recorded");
    return 1;
  }
  if (advisor_policy && !advisor_policy->status()) {
    log(fmt::format("advisor: {}; nothing was recorded", advisor_policy->status().error().message));
    advisor->abandon_mission();
    return 1;
  }
  if (advisor) {
    // Every visit was recorded in flight (AdvisorPolicy::observe).
    auto summary = advisor->end_mission(result->end_clock_s);
    if (!summary) {
      log(fmt::format("store {}: {}; nothing was recorded", o.db, summary.error().message));
      advisor->abandon_mission();
      return 1;
    }
    log(fmt::format("recorded mission {} (day {}) in {}{}", summary->id, summary->day, o.db,
                    summary->reset ? "; anomaly: the memory was reset to this mission" : ""));
  } else {
    own_policy->end_mission({day, result->start_clock_s, result->mission_time_s,
                             result->daily_penalty_s, result->visits});
  }

  if (!o.timeline_file.empty()) {
    std::ofstream out(o.timeline_file);
    if (!out) return input_error(fmt::format("{}: cannot write the timeline", o.timeline_file));
    write_timeline_csv(out, *result);
  }
  if (!o.log_file.empty()) {
    std::ofstream out(o.log_file);
    if (!out) return input_error(fmt::format("{}: cannot write the mission log", o.log_file));
    sim::write_mission_log(out, {setup->plan.name, setup->plan.fingerprint(), day,
                                 result->start_clock_s, result->end_clock_s, result->visits});
  }
  if (o.json) {
    auto j = mission_json(*result);
    j["policy"] = policy.name();
    j["plan"] = setup->plan.name;
    j["world"] = w.name();
    j["scenario"] = o.setup.scenario;
    j["trace"] = events_spec ? nlohmann::json(events_spec->trace) : nlohmann::json(nullptr);
    j["day"] = day;
    j["proc_time_s"] = o.setup.tasks().proc_s;
    j["vehicle_clock_rate"] = vehicle.clock_rate();
    std::cout << j.dump(2) << "\n";
  } else {
    print_mission_text(*result, fmt::format("flown: {} policy, plan {}, day {}", policy.name(),
                                            setup->plan.name, day));
  }
  return 0;
}

const Registration registration{
    "fly", "Fly one mission on a vehicle over MAVLink (ArduCopter GUIDED), deciding at each POI",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<FlyOptions>();
      app.add_option("--connect", o->connect,
                     "Vehicle link: tcp:HOST:PORT, udp:HOST:PORT, serial:/dev/ttyX:BAUD, or "
                     "'emulator' (the built-in emulated ArduCopter, in simulated time)")
          ->required();
      o->policy.add_to(app, policies::PolicyKind::learned);
      o->setup.add_to(app);
      app.add_option("--db", o->db,
                     "Experience store (SQLite): the learned policy's memory; the flown mission "
                     "is recorded in it");
      app.add_option("--process", o->process,
                     "Processing per POI: shell command (env STAYGO_POI, STAYGO_HOUR, "
                     "STAYGO_CLOCK); exit 0 = no event, 1 = event, other = failure");
      app.add_option("--events", o->events,
                     "Replay the events of trace K's day DAY (trace:K:DAY; --world, --scenario); "
                     "processing takes --proc-time of vehicle time");
      app.add_option("--timeline", o->timeline_file, "Write the event timeline to this CSV");
      app.add_option("--log", o->log_file,
                     "Write the mission log (for 'staygo record') to this CSV");
      app.add_flag("--json", o->json, "Print JSON (as 'staygo simulate --json') instead of text");
      app.add_option("--sysid", o->sysid, "Our MAVLink system id (a GCS: 255)")
          ->capture_default_str()
          ->check(whole_number(1, 255));
      app.add_option("--telemetry-rate", o->telemetry_hz, "Position telemetry rate to request, Hz")
          ->capture_default_str()
          ->check(finite_positive(1000, "Hz"));
      app.add_option("--link-timeout", o->link_timeout_s,
                     "Seconds without a vehicle HEARTBEAT before the link counts as lost")
          ->capture_default_str()
          ->check(finite_positive());
      app.add_option("--connect-timeout", o->connect_timeout_s,
                     "Seconds to wait for the vehicle's first HEARTBEAT before giving up")
          ->capture_default_str()
          ->check(finite_positive());
      app.add_option("--process-timeout", o->process_timeout_s,
                     "Vehicle seconds one --process command may take; then it is killed (with "
                     "its process group) and the mission aborted")
          ->capture_default_str()
          ->check(finite_positive());
      return [o] { return run_fly(*o); };
    },
    85};

}  // namespace
}  // namespace staygo::cli
