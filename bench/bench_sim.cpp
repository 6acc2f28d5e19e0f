// One mission of the paper setup flown by each static policy, and a 31-day learned campaign.
#include <benchmark/benchmark.h>

#include "flight/flight_model.hpp"
#include "mission/plan.hpp"
#include "policies/learned_policy.hpp"
#include "policies/static_policies.hpp"
#include "sim/campaign.hpp"
#include "sim/simulator.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace {

struct PaperFixture {
  std::unique_ptr<staygo::flight::FlightModel> model =
      staygo::flight::make_kinematic_model({}, staygo::flight::Profile::guided);
  staygo::sim::MissionSetup setup{staygo::mission::paper_plan(), *model, {}};
  staygo::world::World world = *staygo::world::builtin_world("stable");
  staygo::world::Trace trace = staygo::world::generate_trace(world, 0);
};

const PaperFixture& fixture() {
  static const PaperFixture f;
  return f;
}

void BM_MissionStaticPolicy(benchmark::State& state, const char* name) {
  const auto& f = fixture();
  auto policy = std::move(*staygo::policies::make_static_policy(name, f.world));
  staygo::sim::MissionResult result;
  int day = 0;
  for (auto _ : state) {
    const staygo::sim::TraceDay events(f.trace, day);
    staygo::sim::fly_mission(f.setup, *policy, events, {8 * 3600.0, day, 0, false}, result);
    benchmark::DoNotOptimize(result.mission_time_s);
    day = (day + 1) % 31;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["missions_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_MissionStaticPolicy, wait, "wait");
BENCHMARK_CAPTURE(BM_MissionStaticPolicy, go, "go");
BENCHMARK_CAPTURE(BM_MissionStaticPolicy, random, "random");
BENCHMARK_CAPTURE(BM_MissionStaticPolicy, oracle, "oracle");

// A whole learned campaign: 31 days, tree, H = 12, reset1, each day also flown by the oracle.
void BM_LearnedCampaign31Days(benchmark::State& state) {
  const auto& f = fixture();
  for (auto _ : state) {
    auto policy = std::move(*staygo::policies::LearnedPolicy::make({}));
    const auto rows =
        staygo::sim::run_campaign(f.setup, f.world, f.trace, *policy, {8 * 3600.0, 0, 30, 0});
    benchmark::DoNotOptimize(rows.back().ri_percent);
  }
}
BENCHMARK(BM_LearnedCampaign31Days)->Unit(benchmark::kMicrosecond);

}  // namespace
