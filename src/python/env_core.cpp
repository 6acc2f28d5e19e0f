#include "python/env_core.hpp"

#include <cmath>

#include "world/world.hpp"

namespace staygo::python {

EnvCore::EnvCore(cli::ResolvedSetup setup, int trace, int first_day, EnvConfig config)
    : setup_(std::move(setup)),
      config_(config),
      trace_(trace),
      day_(first_day),
      oracle_(*setup_.world) {
  const auto n = setup_.plan.poi_count();
  ring_.assign(n * 24 * static_cast<std::size_t>(config_.history), 0);
  count_.assign(n * 24, 0);
  next_.assign(n * 24, 0);
  neighbours_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j &&
          mission::distance_m(setup_.plan.pois[i], setup_.plan.pois[j]) <= config_.neighbourhood_m)
        neighbours_[i].push_back(static_cast<int>(j));
  events_ = world::generate_trace(*setup_.world, static_cast<std::uint64_t>(trace_));
}

void EnvCore::reset(std::optional<int> trace, std::optional<int> day) {
  bool new_trace = false;
  if (trace && *trace != trace_) {
    trace_ = *trace;
    new_trace = true;
  }
  if (day) {
    day_ = *day;
  } else if (started_) {
    ++day_;
  }
  if (!trace && day_ >= day_count()) {  // the campaign is over: the next trace, from day 0
    ++trace_;
    day_ = 0;
    new_trace = true;
  }
  if (new_trace) {
    events_ = world::generate_trace(*setup_.world, static_cast<std::uint64_t>(trace_));
    std::fill(count_.begin(), count_.end(), 0);
    std::fill(next_.begin(), next_.end(), 0);
  }
  started_ = true;
  const auto n = setup_.plan.poi_count();
  today_visits_.assign(n, 0);
  today_events_.assign(n, 0);
  today_ = std::make_unique<sim::TraceDay>(events_, day_);
  const sim::MissionRequest request{setup_.start_clock_s, day_, static_cast<std::uint64_t>(trace_),
                                    false};
  // The oracle on the same events, for info and RI.
  sim::MissionResult best;
  sim::fly_mission(*setup_.mission, oracle_, *today_, request, best);
  oracle_time_s_ = best.mission_time_s;
  policies::MissionContext context;
  context.plan = &setup_.plan;
  context.day = day_;
  oracle_.begin_mission(context);
  stepper_.emplace(*setup_.mission, *today_, request, result_);
  clock_s_ = setup_.start_clock_s;
  last_event_ = false;
  observe();
}

void EnvCore::remember(int poi, int hour, bool event) {
  const auto cell = static_cast<std::size_t>(poi - 1) * 24 + static_cast<std::size_t>(hour);
  const auto k = static_cast<std::size_t>(config_.history);
  ring_[cell * k + static_cast<std::size_t>(next_[cell])] = event ? 1 : 0;
  next_[cell] = (next_[cell] + 1) % config_.history;
  count_[cell] = std::min(count_[cell] + 1, config_.history);
  today_visits_[static_cast<std::size_t>(poi - 1)] = 1;
  today_events_[static_cast<std::size_t>(poi - 1)] = event ? 1 : 0;
}

void EnvCore::observe() {
  if (done()) return;  // the last observation stays (Gymnasium's terminal observation)
  const auto& v = stepper_->visit();
  const auto i = static_cast<std::size_t>(v.poi - 1);
  const auto& poi = setup_.plan.pois[i];
  const auto k = static_cast<std::size_t>(config_.history);
  const auto memory = [&](std::size_t p, int& visits) {
    const std::size_t cell = p * 24 + static_cast<std::size_t>(v.hour);
    int events = 0;
    for (int j = 0; j < count_[cell]; ++j) events += ring_[cell * k + static_cast<std::size_t>(j)];
    visits += count_[cell];
    return events;
  };
  int visits = 0;
  const int events = memory(i, visits);
  int near_visits = 0, near_events = 0, today_visits = 0, today_events = 0;
  for (int j : neighbours_[i]) {
    near_events += memory(static_cast<std::size_t>(j), near_visits);
    today_visits += today_visits_[static_cast<std::size_t>(j)];
    today_events += today_events_[static_cast<std::size_t>(j)];
  }
  const auto rate = [](int e, int n) { return n > 0 ? static_cast<double>(e) / n : 0.0; };
  obs_ = {static_cast<double>(v.poi),
          poi.x_m,
          poi.y_m,
          static_cast<double>(v.hour),
          v.clock_s,
          setup_.mission->tasks().proc_s,
          v.penalty_s,
          v.gain_s,
          rate(events, visits),
          static_cast<double>(visits),
          rate(near_events, near_visits),
          static_cast<double>(near_visits),
          rate(today_events, today_visits),
          static_cast<double>(day_)};
  p_ = setup_.world->p(std::min(day_, day_count() - 1), v.poi, v.hour);
  oracle_action_ = oracle_.decide(v) == policies::Decision::go ? 1 : 0;
}

double EnvCore::step(int action) {
  if (done()) return 0.0;
  const auto& outcome =
      stepper_->apply(action == 1 ? policies::Decision::go : policies::Decision::wait);
  last_event_ = outcome.event;
  remember(outcome.poi, outcome.hour, outcome.event);
  const double now = stepper_->done() ? result_.end_clock_s : stepper_->visit().clock_s;
  const double reward = -(now - clock_s_);
  clock_s_ = now;
  observe();
  return reward;
}

}  // namespace staygo::python
