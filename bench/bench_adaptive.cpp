// The adaptive policy: one decision with its observe step, and a 61-day campaign (each day also
// flown by the oracle, as every campaign is).
#include <benchmark/benchmark.h>

#include "core/splitmix64.hpp"
#include "flight/flight_model.hpp"
#include "mission/plan.hpp"
#include "policies/adaptive_policy.hpp"
#include "sim/campaign.hpp"
#include "world/trace.hpp"
#include "world/world.hpp"

namespace {

// decide() then observe() at one POI, POIs in visiting order, a mission begun every 50 POIs
// (begin_mission and end_mission amortised over the mission's 50 decisions, as in flight).
void BM_AdaptiveDecideAndObserve(benchmark::State& state) {
  const auto plan = staygo::mission::paper_plan();
  staygo::policies::AdaptivePolicy policy;
  staygo::SplitMix64 rng(3);
  std::vector<staygo::policies::VisitOutcome> visits(50);
  int day = 0;
  int poi = 1;
  policy.begin_mission({&plan, day, 0, 8 * 3600.0, 10});
  for (auto _ : state) {
    const double clock_s = 8 * 3600.0 + 20.0 * poi;
    const staygo::policies::VisitContext visit{poi, clock_s, 8, 10, 15};
    const auto decision = policy.decide(visit);
    const bool event = rng.next_unit() < (poi > 20 && poi <= 45 ? 0.6 : 0.1);
    visits[static_cast<std::size_t>(poi - 1)] = {poi, 8, clock_s, decision, event, 10, 15};
    policy.observe(visits[static_cast<std::size_t>(poi - 1)]);
    if (++poi > 50) {
      benchmark::DoNotOptimize(policy.end_mission({day, 8 * 3600.0, 1000, 0, visits}));
      poi = 1;
      policy.begin_mission({&plan, ++day, 0, 8 * 3600.0, 10});
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AdaptiveDecideAndObserve)->Unit(benchmark::kNanosecond);

struct Fixture {
  std::unique_ptr<staygo::flight::FlightModel> model =
      staygo::flight::make_kinematic_model({}, staygo::flight::Profile::guided);
  staygo::sim::MissionSetup setup{staygo::mission::paper_plan(), *model, {}};
  // 61 days: the stable world's table held over days 0..60.
  staygo::world::World world = [] {
    const auto stable = *staygo::world::builtin_world("stable");
    staygo::world::World w("stable61", 61, stable.poi_count(), 0.0);
    for (int d = 0; d < 61; ++d)
      for (int poi = 1; poi <= stable.poi_count(); ++poi)
        for (int h = 0; h < 24; ++h) w.set_p(d, poi, h, stable.p(0, poi, h));
    return w;
  }();
  staygo::world::Trace trace = staygo::world::generate_trace(world, 0);
};

void BM_AdaptiveCampaign61Days(benchmark::State& state) {
  static const Fixture f;
  for (auto _ : state) {
    staygo::policies::AdaptivePolicy policy;
    const auto rows =
        staygo::sim::run_campaign(f.setup, f.world, f.trace, policy, {8 * 3600.0, 0, 60, 0});
    benchmark::DoNotOptimize(rows.back().ri_percent);
  }
}
BENCHMARK(BM_AdaptiveCampaign61Days)->Unit(benchmark::kMicrosecond);

}  // namespace
