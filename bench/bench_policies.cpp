// The perceptron predictor (P25): one decision, and a 61-day campaign on the flip7 world (with
// the oracle flown every day, as in the benchmark); the whole decision benchmark's simulation.
#include <benchmark/benchmark.h>

#include "app/setup.hpp"
#include "benchmark/benchmark.hpp"
#include "flight/flight_model.hpp"
#include "mission/plan.hpp"
#include "policies/perceptron_policy.hpp"
#include "sim/campaign.hpp"
#include "sim/simulator.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace {

struct Flip7Fixture {
  std::unique_ptr<staygo::flight::FlightModel> model =
      staygo::flight::make_kinematic_model({}, staygo::flight::Profile::guided);
  staygo::sim::MissionSetup setup{staygo::mission::paper_plan(), *model, {}};
  staygo::world::World world = *staygo::world::builtin_world("flip7");
  staygo::world::Trace trace = staygo::world::generate_trace(world, 0);
};

const Flip7Fixture& fixture() {
  static const Flip7Fixture f;
  return f;
}

// decide() at every POI of the paper plan in turn, after 20 days of history (full H = 8).
void BM_PerceptronDecision(benchmark::State& state) {
  const auto& f = fixture();
  staygo::policies::PerceptronPolicy policy;
  staygo::sim::MissionResult result;
  for (int day = 0; day < 20; ++day) {
    const staygo::sim::TraceDay events(f.trace, day);
    staygo::sim::fly_mission(f.setup, policy, events, {8 * 3600.0, day, 0, false}, result);
    policy.end_mission(
        {day, result.start_clock_s, result.mission_time_s, result.daily_penalty_s, result.visits});
  }
  const auto& plan = f.setup.plan();
  policy.begin_mission({&plan, 20, 0, 8 * 3600.0, 10});
  int poi = 1;
  for (auto _ : state) {
    const auto& leg = f.setup.leg_after(poi);
    const staygo::policies::VisitContext visit{poi, 8 * 3600.0, 8, leg.gain_s, leg.penalty_s};
    benchmark::DoNotOptimize(policy.decide(visit));
    poi = poi == 50 ? 1 : poi + 1;
  }
}
BENCHMARK(BM_PerceptronDecision);

void BM_PerceptronCampaign61Days(benchmark::State& state) {
  const auto& f = fixture();
  for (auto _ : state) {
    staygo::policies::PerceptronPolicy policy;
    const auto rows =
        staygo::sim::run_campaign(f.setup, f.world, f.trace, policy, {8 * 3600.0, 0, 60, 0});
    benchmark::DoNotOptimize(rows.back().ri_percent);
  }
}
BENCHMARK(BM_PerceptronCampaign61Days)->Unit(benchmark::kMicrosecond);

// The decision benchmark's simulation (no files): every built-in world x 3 scenarios x every
// benchmarked policy x 20 traces x 61 days, on one thread.
void BM_DecisionBenchmark(benchmark::State& state) {
  staygo::benchmark::BenchRequest request;
  request.setup = staygo::app::paper_setup();
  request.jobs = 1;
  for (auto _ : state) {
    auto result = staygo::benchmark::run_benchmark(request);
    benchmark::DoNotOptimize(result->missions_flown);
  }
}
BENCHMARK(BM_DecisionBenchmark)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
