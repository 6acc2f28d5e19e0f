#include "executor/recorded_flight.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace staygo::executor {

policies::Decision AdvisorPolicy::decide(const policies::VisitContext& visit) {
  auto advice = advisor_.decide(visit.poi, visit.clock_s);
  if (!advice) {
    if (status_) status_ = advice.error();
    return policies::Decision::wait;
  }
  return advice->decision;
}

void AdvisorPolicy::observe(const policies::VisitOutcome& visit) {
  if (!status_) return;
  if (auto s = advisor_.record_visit(visit.poi, visit.clock_s, visit.decision, visit.event); !s)
    status_ = s.error();
}

namespace {

Expected<RecordedFlight> failed(storage::Advisor* advisor, const Logger& log, const Error& error,
                                const std::string& line) {
  if (advisor) advisor->abandon_mission();
  log(line);
  return error;
}

}  // namespace

Expected<RecordedFlight> fly_and_record(MissionExecutor& executor, Processing& processing,
                                        const FlightRequest& request, const Decider& decider,
                                        const Logger& log) {
  if ((decider.advisor == nullptr) == (decider.own == nullptr))
    throw std::logic_error("fly_and_record: give an advisor or a policy of its own");
  std::optional<AdvisorPolicy> advisor_policy;
  if (decider.advisor) advisor_policy.emplace(*decider.advisor);
  policies::Policy& policy = advisor_policy ? *advisor_policy : *decider.own;

  auto flown = executor.fly(policy, processing, request);
  if (!flown) return failed(decider.advisor, log, flown.error(), "nothing was recorded");
  RecordedFlight out{std::move(*flown), std::nullopt};
  if (!decider.advisor) {
    decider.own->end_mission({request.day, out.result.start_clock_s, out.result.mission_time_s,
                              out.result.daily_penalty_s, out.result.visits});
    return out;
  }
  if (!advisor_policy->status()) {
    const Error& e = advisor_policy->status().error();
    return failed(decider.advisor, log, e,
                  fmt::format("advisor: {}; nothing was recorded", e.message));
  }
  // Every visit was recorded in flight (AdvisorPolicy::observe).
  auto summary = decider.advisor->end_mission(out.result.end_clock_s);
  if (!summary)
    return failed(decider.advisor, log, summary.error(),
                  fmt::format("store {}: {}; nothing was recorded", decider.advisor->path(),
                              summary.error().message));
  log(fmt::format("recorded mission {} (day {}) in {}{}", summary->id, summary->day,
                  decider.advisor->path(),
                  summary->reset ? "; anomaly: the memory was reset to this mission" : ""));
  out.summary = *summary;
  return out;
}

}  // namespace staygo::executor
