#pragma once
// One mission flown and recorded (`staygo fly`): the policy is the store's advisor or a policy
// of its own. With the advisor every result is recorded as it arrives (so the adaptive policy
// learns in flight, as in the simulator) and the mission is closed in one store transaction
// after landing; after any failure (the flight, the advisor, the store) the mission is recorded
// as an abandoned mission instead (storage::AbandonedMission: the error's code and message, the
// results so far), which the policy never learns from.
#include <optional>

#include "advisor/advisor.hpp"
#include "core/expected.hpp"
#include "executor/mission_executor.hpp"
#include "executor/processing.hpp"
#include "policies/policy.hpp"
#include "sim/simulator.hpp"

namespace staygo::executor {

// The advisor's decisions as a policy for the executor: decide() asks the advisor (which
// computes the hour, gain and penalty from its own setup), observe() records the visit. The
// mission is begun before takeoff and closed after landing, by fly_and_record's caller and
// fly_and_record. A failure cannot travel through policies::Policy, so it is kept: status().
class AdvisorPolicy final : public policies::Policy {
 public:
  explicit AdvisorPolicy(advisor::Advisor& advisor) : advisor_(advisor) {}
  std::string name() const override { return advisor_.policy().name(); }
  policies::Decision decide(const policies::VisitContext& visit) override;
  void observe(const policies::VisitOutcome& visit) override;
  const Status& status() const { return status_; }
  // p̂ of the last decision (nullopt without experience).
  std::optional<double> last_p() const { return last_p_; }

 private:
  advisor::Advisor& advisor_;
  Status status_ = Ok{};
  std::optional<double> last_p_;
};

struct RecordedFlight {
  sim::MissionResult result;
  std::optional<advisor::MissionSummary> summary;  // with an advisor: the stored mission
};

// Who decides: the advisor, its mission already begun (Advisor::begin_mission) for this
// request's setup, day and stream; or, without one, `own` (told end_mission after landing).
struct Decider {
  advisor::Advisor* advisor = nullptr;
  policies::Policy* own = nullptr;
};

// Flies the mission and records it. On a failure the advisor's mission is recorded as
// abandoned and one line says so ("pilot_override: recorded in the store F as abandoned mission
// N ..."; "... nothing was recorded" when that write failed or there is no store); the
// failure is returned.
Expected<RecordedFlight> fly_and_record(MissionExecutor& executor, Processing& processing,
                                        const FlightRequest& request, const Decider& decider,
                                        const Logger& log);

}  // namespace staygo::executor
