// The full paper reproduction (E1-E5, 20 traces) without writing files: wall time and
// missions simulated per second, on 1 thread and on every core.
#include <benchmark/benchmark.h>

#include <thread>

#include "app/setup.hpp"
#include "experiments/reproduce.hpp"

namespace {

void BM_Reproduce(benchmark::State& state) {
  staygo::experiments::ReproduceRequest request;
  request.setup = staygo::app::paper_setup();
  request.traces = 20;
  request.jobs = static_cast<int>(state.range(0));
  std::size_t missions = 0;
  for (auto _ : state) {
    auto result = staygo::experiments::reproduce(request);
    if (!result) {
      state.SkipWithError(result.error().message.c_str());
      return;
    }
    missions = result->missions_flown;
  }
  state.counters["missions"] = static_cast<double>(missions);
  state.counters["missions_per_s"] = benchmark::Counter(
      static_cast<double>(missions * state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Reproduce)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace
