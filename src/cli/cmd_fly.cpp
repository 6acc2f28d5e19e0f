// staygo fly: the mission executor. Flies one mission on a vehicle over MAVLink (ArduCopter
// GUIDED), deciding at each POI with the simulator's policies, and records the mission in the
// experience store (--db). Outputs compare directly with `staygo simulate`.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>

#include "advisor/advisor.hpp"
#include "cli/checks.hpp"
#include "cli/command.hpp"
#include "cli/mission_output.hpp"
#include "cli/policy_options.hpp"
#include "cli/settings_options.hpp"
#include "cli/settings_registry.hpp"
#include "cli/setup_options.hpp"
#include "cli/vehicle_connection.hpp"
#include "core/output_file.hpp"
#include "core/text.hpp"
#include "executor/mission_executor.hpp"
#include "executor/mission_transfer.hpp"
#include "executor/operator_mission.hpp"
#include "executor/processing.hpp"
#include "executor/recorded_flight.hpp"
#include "world/trace.hpp"

namespace staygo::cli {
namespace {

struct FlyOptions {
  std::string connect;
  std::string mode = "guided";
  // fly's settings: which were given (--mode auto downloads the mission without a plan, and
  // implies --profile auto).
  std::shared_ptr<CommandSettings> settings;
  SetupOptions setup;
  PolicyOptions policy;
  std::string db;
  std::string process;
  std::string events;
  std::string timeline_file;
  std::string log_file;
  LinkSettings link;
  bool json = false;
};

struct EventsSpec {
  int trace = 0;
  int day = 0;
};

Expected<EventsSpec> parse_events(const std::string& text) {
  const auto bad = Error{ErrorCode::invalid_input,
                         fmt::format("--events {}: expected trace:K:DAY", quote_value(text))};
  if (!text.starts_with("trace:")) return bad;
  const std::string rest = text.substr(6);
  const auto colon = rest.find(':');
  if (colon == std::string::npos) return bad;
  const auto k = parse_int(rest.substr(0, colon));
  const auto d = parse_int(rest.substr(colon + 1));
  if (!k || !d || *k < 0 || *d < 0 || *k > kIntMax || *d > kIntMax) return bad;
  return EventsSpec{static_cast<int>(*k), static_cast<int>(*d)};
}

// What the mission replays or runs at each POI, checked before anything flies.
struct ProcessingSpec {
  std::optional<EventsSpec> events;
  std::optional<world::Trace> trace;  // with events
};

// Exit status on bad input (nonzero), else 0 with `out` filled.
int parse_processing(const FlyOptions& o, const world::World& w, ProcessingSpec& out) {
  if (!o.process.empty() && !o.events.empty())
    return input_error("--process and --events are alternatives: give one");
  if (o.process.empty() && o.events.empty())
    return input_error("processing: give --process CMD or --events trace:K:DAY");
  if (o.events.empty()) return 0;
  auto e = parse_events(o.events);
  if (!e) return input_error(e.error().message);
  out.events = *e;
  out.trace = world::generate_trace(w, static_cast<std::uint64_t>(e->trace));
  if (e->day >= out.trace->day_count())
    return input_error(fmt::format("--events {}: day {} is outside the world's days 0..{}",
                                   o.events, e->day, out.trace->day_count() - 1));
  return 0;
}

// The decider: the store's advisor with --db (its mission begun for this day), else a fresh
// policy (learned: no experience).
struct Deciders {
  std::optional<advisor::Advisor> advisor;
  std::unique_ptr<policies::Policy> own;
  int day = 0;
  std::uint64_t stream = 0;
  executor::Decider decider() {
    return {advisor ? &*advisor : nullptr, advisor ? nullptr : own.get()};
  }
  std::string name() { return advisor ? advisor->policy().name() : own->name(); }
};

// Opens the store (or makes the policy) before anything connects: a bad store or policy is
// refused first. begin_decider() then starts the store's mission on the setup flown.
int open_decider(const FlyOptions& o, const ResolvedSetup& setup, const ProcessingSpec& spec,
                 Deciders& out) {
  out.day = spec.events ? spec.events->day : 0;
  out.stream = spec.events ? static_cast<std::uint64_t>(spec.events->trace) : 0;
  if (o.db.empty()) {
    auto made = make_policy(o.policy, *setup.world);
    if (!made) return input_error(made.error().message);
    out.own = std::move(*made);
    return 0;
  }
  auto opened = open_store_advisor(o.db, o.policy);
  if (!opened) return store_error(opened.error());
  out.advisor.emplace(std::move(*opened));
  for (const auto& warning : out.advisor->warnings())
    fmt::print(stderr, "staygo: warning: {}\n", warning);
  auto stored = out.advisor->missions();
  if (!stored) return input_error(stored.error().message);
  const int next_day = stored->empty() ? 0 : stored->back().day + 1;
  if (spec.events && spec.events->day < next_day)
    return input_error(
        fmt::format("--events {}: {} already holds days up to {}", o.events, o.db, next_day - 1));
  if (!spec.events) out.day = next_day;
  return 0;
}

int begin_decider(const ResolvedSetup& setup, Deciders& out) {
  if (!out.advisor) return 0;
  auto begun = out.advisor->begin_mission(*setup.mission, setup.start_clock_s, out.day, out.stream);
  if (!begun) return input_error(begun.error().message);
  return 0;
}

void print_flight(const FlyOptions& o, const ResolvedSetup& setup, const ProcessingSpec& spec,
                  Deciders& deciders, const sim::MissionResult& result, double vehicle_clock_rate,
                  const executor::VehicleFlightParams& flight_params) {
  if (!o.json) {
    print_mission_text(result, fmt::format("flown: {} policy, plan {}, day {}", deciders.name(),
                                           setup.plan.name, deciders.day));
    fmt::print("flight parameters (--params-from {}): {}\n", o.link.params_from,
               executor::describe(flight_params.used));
    return;
  }
  auto j = mission_json(result);
  j["policy"] = deciders.name();
  j["plan"] = setup.plan.name;
  j["world"] = setup.world->name();
  j["scenario"] = o.setup.scenario;
  j["trace"] = spec.events ? nlohmann::json(spec.events->trace) : nlohmann::json(nullptr);
  j["day"] = deciders.day;
  j["proc_time_s"] = o.setup.tasks().proc_s;
  j["vehicle_clock_rate"] = vehicle_clock_rate;
  j["params_from"] = o.link.params_from;
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : flight_params.used)
    params.push_back(
        {{"name", p.name}, {"value", p.value}, {"unit", p.unit}, {"source", p.source}});
  j["flight_params"] = params;
  std::cout << j.dump(2) << "\n";
}

// --mode auto without --plan: the operator's mission on the vehicle, downloaded as
// QGroundControl does and flown as it is (executor/operator_mission.hpp says which items are POIs
// and which are refused). A refused mission is bad input (exit 2), a failed download a failure.
int vehicle_mission(executor::VehicleLink& link, const FlyOptions& o, double mission_alt_m,
                    const executor::Logger& log, std::optional<executor::OperatorMission>& out) {
  auto items = executor::download_mission(link);
  if (!items || items->size() < 2) {  // no mission to fly is the vehicle's state, not bad input
    log(items ? "the vehicle holds no mission (no item after home)" : items.error().message);
    return 1;
  }
  auto read = executor::read_operator_mission(std::move(*items), o.link.pois, mission_alt_m);
  if (!read) return input_error(read.error().message);
  out = std::move(*read);
  log(out->describe());
  return 0;
}

int run_fly(const FlyOptions& o) {
  auto mode = executor::parse_flight_mode(o.mode);
  if (!mode) return input_error(mode.error().message);
  SetupOptions setup_options = o.setup;
  const bool auto_mode = *mode == executor::FlightMode::auto_mission;
  if (auto_mode) {
    if (o.settings->given("flight.profile") &&
        setup_options.config.profile != flight::Profile::auto_mission)
      return input_error(
          "--mode auto flies AUTO S-curves: --profile guided does not model it (give --profile "
          "auto, or leave --profile out)");
    setup_options.config.profile = flight::Profile::auto_mission;
  }
  const bool download = auto_mode && !o.settings->given("mission.plan");
  if (!download && !o.link.pois.empty())
    return input_error(
        "--pois names items of the vehicle's mission: give it with --mode auto "
        "and no --plan");
  auto setup = resolve(setup_options);
  if (!setup) return input_error(setup.error().message);
  ProcessingSpec spec;
  if (int rc = parse_processing(o, *setup->world, spec)) return rc;
  if (auto c = check_connect(o.connect); !c) return input_error(c.error().message);
  // Before the flight: an output that cannot be written fails now, not after landing.
  for (const std::string* out : {&o.timeline_file, &o.log_file}) {
    if (out->empty() || *out == "-") continue;
    if (auto writable = probe_output_file(*out); !writable) {
      return output_error(writable.error().message);
    }
  }
  // The run's own parameters (the setup's, --params over them): the built-in emulator flies
  // with them, and the vehicle's are checked against them.
  auto file = load_file_params(o.setup.params_file, o.setup.config.params);
  if (!file) return input_error(file.error().message);
  if (auto from = check_params_from(o.link.params_from, file->path); !from)
    return input_error(from.error().message);
  // With a plan, the store or policy is opened before anything connects (a bad store is
  // refused first); without one (--mode auto), after the vehicle's mission is downloaded.
  Deciders deciders;
  if (!download)
    if (int rc = open_decider(o, *setup, spec, deciders)) return rc;

  const executor::Logger log = [](const std::string& line) {
    fmt::print(stderr, "staygo fly: {}\n", line);
  };
  auto session = connect_vehicle(o.connect, o.link.own_sysid(), o.link.own_component_id(),
                                 o.link.link_options(), file->params, log);
  if (!session) {
    log(session.error().message);
    return 1;
  }
  std::optional<executor::OperatorMission> operator_mission;
  const mission::Plan* vehicle_plan = nullptr;
  if (download) {
    if (int rc =
            vehicle_mission(*session->link, o, file->params.mission_alt_m, log, operator_mission))
      return rc;
    vehicle_plan = &operator_mission->plan;
    setup = resolve(setup_options, true, true, vehicle_plan);
    if (!setup) return input_error(setup.error().message);
    spec = {};
    if (int rc = parse_processing(o, *setup->world, spec)) return rc;
    if (int rc = open_decider(o, *setup, spec, deciders)) return rc;
  }
  // Before takeoff: the flight model from the vehicle's own parameters.
  executor::VehicleFlightParams flown_params;
  if (int rc = read_vehicle_flight_params(*session->link, setup_options.config.profile, *file,
                                          o.link.params_from, log, flown_params))
    return rc;
  // The setup rebuilt on them (the first one stays: the policy may hold its world).
  auto flown_setup = resolve(setup_options, true, true, vehicle_plan, &flown_params.params);
  if (!flown_setup) return input_error(flown_setup.error().message);
  executor::LegModels leg_models;
  if (operator_mission) {
    // Its legs at the speeds its DO_CHANGE_SPEED items set.
    auto legs = executor::leg_models(*operator_mission, flown_params.params,
                                     setup_options.config.calibration_file.empty());
    if (!legs) return input_error(legs.error().message);
    leg_models = std::move(*legs);
    auto mission = sim::MissionSetup::make(flown_setup->plan, *flown_setup->flight,
                                           flown_setup->mission->tasks(), leg_models.legs);
    if (!mission) return input_error(mission.error().message);
    flown_setup->mission = std::move(*mission);
  }
  if (int rc = begin_decider(*flown_setup, deciders)) return rc;
  const flight::FlightParams& params = flown_params.params;

  std::unique_ptr<executor::Processing> processing;
  std::optional<sim::TraceDay> trace_day;
  if (spec.trace) {
    trace_day.emplace(*spec.trace, spec.events->day);
    processing = std::make_unique<executor::ReplayedProcessing>(
        *trace_day, flown_setup->mission->tasks().proc_s);
  } else {
    processing = std::make_unique<executor::CommandProcessing>(o.process);
  }
  auto options = executor::ExecutorOptions::from(params);
  options.mode = *mode;
  options.telemetry_hz = o.link.telemetry_rate_hz;
  options.process_timeout_s = o.link.process_timeout_s;
  executor::MissionExecutor ex(*session->link, *flown_setup->mission, options, log);
  if (operator_mission) ex.fly_vehicle_mission(&*operator_mission);
  auto flown = executor::fly_and_record(ex, *processing,
                                        {flown_setup->start_clock_s, deciders.day, deciders.stream},
                                        deciders.decider(), log);
  if (!flown) return 1;
  if (int rc = write_mission_files(o.timeline_file, o.log_file, flown_setup->plan, deciders.day,
                                   flown->result))
    return rc;
  print_flight(o, *flown_setup, spec, deciders, flown->result, session->link->clock_rate(),
               flown_params);
  return 0;
}

const Registration registration{
    "fly",
    "Fly one mission on a vehicle over MAVLink (ArduCopter GUIDED, or an uploaded AUTO mission), "
    "deciding at each POI",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<FlyOptions>();
      app.add_option("--connect", o->connect,
                     "Vehicle link: tcp:HOST:PORT, udp:HOST:PORT, serial:/dev/ttyX:BAUD, or "
                     "'emulator' (the built-in emulated ArduCopter, in simulated time)")
          ->required();
      o->settings = std::make_shared<CommandSettings>("fly", settings_registry());
      o->policy.settings.policy = policies::PolicyKind::learned;
      o->policy.bind(*o->settings);
      o->setup.bind(*o->settings);
      o->settings->bind("fly", link_settings(), o->link);
      o->settings->add_to(app);
      add_world_parameter_option(app, o->setup.world_parameters);
      app.add_option("--mode", o->mode,
                     "How the legs are flown: guided (a position target per leg) or auto (the "
                     "plan uploaded as an AUTO mission, each POI a NAV_WAYPOINT held until "
                     "staygo moves on; implies --profile auto; without --plan, the operator's "
                     "mission on the vehicle is flown as uploaded: its waypoints with a hold, or "
                     "--pois, are the POIs)")
          ->capture_default_str();
      app.add_option("--db", o->db,
                     "Experience store (SQLite): the learned policy's memory; the flown mission "
                     "is recorded in it (one that does not complete as an abandoned mission, "
                     "with its error code and reason, listed by 'staygo history' and never "
                     "learned from)");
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
      return [o] { return run_fly(*o); };
    },
    85};

}  // namespace
}  // namespace staygo::cli
