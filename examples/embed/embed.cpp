// An application that embeds the staygo advisor, built outside the staygo tree against the
// installed package (find_package(staygo), <staygo/staygo.hpp>; README.md beside this file).
//
//   staygo-embed STORE PLAN HH:MM [--params FILE.parm] [--fly EVENTS]
//
// Opens the experience store STORE, prints p̂ and the stay/go decision at every POI and hour of
// the mission starting at HH:MM over PLAN (a .plan, WPL or CSV file, or "paper"): the same
// advice as `staygo advise --db STORE --plan PLAN --start HH:MM`. With --fly it then flies the
// mission on paper, asking decide() at each POI in turn: EVENTS has one 0 or 1 per POI (1: the
// on-board computation found something, the drone must act there), and the mission is recorded
// in the store, so the next advice learns from it.
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

#include <staygo/staygo.hpp>

namespace {

int fail(const staygo::Error& error) {
  std::fprintf(stderr, "staygo-embed: %s\n", error.message.c_str());
  return 1;
}

int usage() {
  std::fprintf(stderr,
               "usage: staygo-embed STORE PLAN HH:MM [--params FILE.parm] [--fly EVENTS]\n");
  return 2;
}

// "HH:MM" -> seconds after midnight; negative when malformed.
double parse_start(const std::string& text) {
  int hours = 0;
  int minutes = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d:%d%c", &hours, &minutes, &extra) != 2) return -1;
  if (hours < 0 || hours > 23 || minutes < 0 || minutes > 59) return -1;
  return hours * 3600.0 + minutes * 60.0;
}

const char* decision_name(staygo::policies::Decision decision) {
  return decision == staygo::policies::Decision::go ? "go" : "wait";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) return usage();
  const std::string store_path = argv[1];
  const std::string plan_name = argv[2];
  const double start_s = parse_start(argv[3]);
  if (start_s < 0) return usage();
  std::string params_file;
  std::string events;
  for (int i = 4; i + 1 < argc; i += 2) {
    const std::string_view option = argv[i];
    if (option == "--params")
      params_file = argv[i + 1];
    else if (option == "--fly")
      events = argv[i + 1];
    else
      return usage();
  }
  if ((argc - 4) % 2 != 0) return usage();

  // The mission: the plan, the vehicle's parameters (ArduPilot's defaults for the paper's
  // mission, or the vehicle's .parm file), the flight model pricing every leg, the task times.
  auto plan = staygo::mission::load_plan(plan_name);
  if (!plan) return fail(plan.error());
  staygo::flight::FlightParams params;
  if (!params_file.empty()) {
    auto loaded = staygo::flight::load_param_file(params_file);
    if (!loaded) return fail(loaded.error());
    params = loaded->params;
  }
  const auto model = staygo::flight::make_kinematic_model(params, staygo::flight::Profile::guided);
  auto setup = staygo::sim::MissionSetup::make(*plan, *model, staygo::mission::TaskTimes{});
  if (!setup) return fail(setup.error());

  // The advisor over the store: every stored mission replayed through the learned policy.
  auto advisor = staygo::advisor::Advisor::open(store_path);
  if (!advisor) return fail(advisor.error());
  auto estimates = advisor->begin_mission(**setup, start_s);
  if (!estimates) return fail(estimates.error());
  std::printf("missions %lld\nday %d\nhas_experience %d\n",
              static_cast<long long>(estimates->missions), estimates->day,
              estimates->has_experience ? 1 : 0);
  for (const auto& e : estimates->estimates) {
    std::printf("estimate %d %d %.17g %s\n", e.poi, e.hour, e.p, decision_name(e.decision));
  }
  if (events.empty()) {
    advisor->abandon_mission();  // a look-ahead only: nothing is recorded
    return 0;
  }

  // The mission, on paper: at each POI ask decide(), then say what happened. The clock is the
  // application's (here the flight model's leg times and the task times; on a vehicle, its own).
  const auto& plan_ref = (*setup)->plan();
  if (events.size() != plan_ref.poi_count()) {
    std::fprintf(stderr, "staygo-embed: --fly needs one 0/1 per POI (%zu)\n", plan_ref.poi_count());
    return 2;
  }
  const auto& tasks = (*setup)->tasks();
  double clock_s = start_s + (*setup)->takeoff_s() + (*setup)->first_leg_s();
  for (int poi = 1; poi <= static_cast<int>(plan_ref.poi_count()); ++poi) {
    auto advice = advisor->decide(poi, clock_s);
    if (!advice) return fail(advice.error());
    const bool event = events[static_cast<std::size_t>(poi - 1)] == '1';
    if (auto ok = advisor->record_visit(poi, clock_s, advice->decision, event); !ok)
      return fail(ok.error());
    const auto& leg = (*setup)->leg_after(poi);
    clock_s += tasks.sense_s + leg.flight_s;
    if (advice->decision == staygo::policies::Decision::wait)
      clock_s += tasks.proc_s + (event ? tasks.action_s : 0.0);
    else if (event)
      clock_s += leg.penalty_s + tasks.action_s;
  }
  auto summary = advisor->end_mission(clock_s + (*setup)->land_s());
  if (!summary) return fail(summary.error());
  std::printf("recorded mission %lld day %d visits %zu daily_penalty_s %.17g reset %d\n",
              static_cast<long long>(summary->id), summary->day, summary->visits,
              summary->daily_penalty_s, summary->reset ? 1 : 0);
  return 0;
}
