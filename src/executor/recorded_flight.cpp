#include "executor/recorded_flight.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "policies/adaptive_policy.hpp"
#include "policies/learned_policy.hpp"

namespace staygo::executor {

policies::Decision AdvisorPolicy::decide(const policies::VisitContext& visit) {
  auto advice = advisor_.decide(visit.poi, visit.clock_s);
  last_p_.reset();
  if (!advice) {
    if (status_) status_ = advice.error();
    return policies::Decision::wait;
  }
  if (std::isfinite(advice->p)) last_p_ = advice->p;
  return advice->decision;
}

void AdvisorPolicy::observe(const policies::VisitOutcome& visit) {
  if (!status_) return;
  if (auto s = advisor_.record_visit(visit.poi, visit.clock_s, visit.decision, visit.event); !s)
    status_ = s.error();
}

namespace {

// p̂ as the policy that decided saw it: the advisor's, or a learning policy's own.
std::optional<double> estimate(const std::optional<AdvisorPolicy>& advisor,
                               const policies::Policy& policy,
                               const policies::VisitContext& visit) {
  if (advisor) return advisor->last_p();
  double p = std::numeric_limits<double>::quiet_NaN();
  if (const auto* learned = dynamic_cast<const policies::LearnedPolicy*>(&policy))
    p = learned->estimate(visit.poi, visit.hour);
  else if (const auto* adaptive = dynamic_cast<const policies::AdaptivePolicy*>(&policy))
    p = adaptive->estimate(visit.poi, visit.hour);
  if (!std::isfinite(p)) return std::nullopt;
  return p;
}

// The mission ends without being stored whole: with an advisor it is recorded as an abandoned
// mission (its code, reason and results so far; not learned from), and the line says so.
Expected<RecordedFlight> failed(advisor::Advisor* advisor, const Logger& log, const Error& error,
                                const std::string& what, double stopped_clock_s) {
  const std::string prefix = what.empty() ? std::string() : what + ": ";
  if (!advisor) {
    log(prefix + "nothing was recorded");
    return error;
  }
  auto abandoned = advisor->abandon_mission(error, stopped_clock_s);
  if (!abandoned) {
    log(fmt::format("{}store {}: {}; nothing was recorded", prefix, advisor->path(),
                    abandoned.error().message));
    return error;
  }
  log(
      fmt::format("{}{}: recorded in the store {} as abandoned mission {} (day {}, {} of its "
                  "results; not learned from)",
                  prefix, to_string(error.code), advisor->path(), abandoned->id, abandoned->day,
                  abandoned->visits));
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
  executor.set_estimator(
      [&](const policies::VisitContext& visit) { return estimate(advisor_policy, policy, visit); });

  auto flown = executor.fly(policy, processing, request);
  if (!flown) return failed(decider.advisor, log, flown.error(), "", executor.stopped_clock_s());
  RecordedFlight out{std::move(*flown), std::nullopt};
  if (!decider.advisor) {
    decider.own->end_mission({request.day, out.result.start_clock_s, out.result.mission_time_s,
                              out.result.daily_penalty_s, out.result.visits});
    return out;
  }
  if (!advisor_policy->status()) {
    const Error& e = advisor_policy->status().error();
    return failed(decider.advisor, log, e, fmt::format("advisor: {}", e.message),
                  out.result.end_clock_s);
  }
  // Every visit was recorded in flight (AdvisorPolicy::observe).
  auto summary = decider.advisor->end_mission(out.result.end_clock_s);
  if (!summary)
    return failed(decider.advisor, log, summary.error(),
                  fmt::format("store {}: {}; not recorded as a mission", decider.advisor->path(),
                              summary.error().message),
                  out.result.end_clock_s);
  log(fmt::format("recorded mission {} (day {}) in {}{}", summary->id, summary->day,
                  decider.advisor->path(),
                  summary->reset ? "; anomaly: the memory was reset to this mission" : ""));
  out.summary = *summary;
  return out;
}

}  // namespace staygo::executor
