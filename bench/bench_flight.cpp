// Cost of one timing call of the kinematic model (the simulator caches one per distinct leg).
#include <benchmark/benchmark.h>

#include "flight/flight_model.hpp"

namespace {

using namespace staygo::flight;

void BM_LegTime50m(benchmark::State& state, Profile profile) {
  const auto model = make_kinematic_model(FlightParams{}, profile);
  for (auto _ : state) benchmark::DoNotOptimize(model->leg_time_s(50.0));
}

void BM_PenaltyTime50m(benchmark::State& state, Profile profile) {
  const auto model = make_kinematic_model(FlightParams{}, profile);
  for (auto _ : state) benchmark::DoNotOptimize(model->penalty_time_s(50.0, 10.0));
}

// A guided leg of state.range(0) metres: the steady cruise is skipped in closed form, so the
// cost stops growing with the length once a leg cruises for more than about a minute.
void BM_GuidedLegTime(benchmark::State& state) {
  const auto model = make_kinematic_model(FlightParams{}, Profile::guided);
  const auto distance_m = static_cast<double>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(model->leg_time_s(distance_m));
}
BENCHMARK(BM_GuidedLegTime)
    ->Arg(50)
    ->Arg(500)
    ->Arg(5000)
    ->Arg(50000)
    ->Arg(6400000)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(BM_LegTime50m, guided, Profile::guided);
BENCHMARK_CAPTURE(BM_PenaltyTime50m, guided, Profile::guided);
BENCHMARK_CAPTURE(BM_LegTime50m, auto, Profile::auto_mission);
BENCHMARK_CAPTURE(BM_PenaltyTime50m, auto, Profile::auto_mission);

}  // namespace
