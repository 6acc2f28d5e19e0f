#include "advisor/advisor.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/text.hpp"
#include "learning/experience_memory.hpp"
#include "mission/plan.hpp"
#include "policies/adaptive_policy.hpp"
#include "policies/learned_policy.hpp"
#include "sim/mission_log.hpp"
#include "sim/mission_setup.hpp"

namespace staygo::advisor {

namespace {

class StorePolicy;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

struct Advisor::Impl {
  explicit Impl(storage::Store s) : store(std::move(s)) {}

  storage::Store store;
  // Exactly one of the two is made by replay(): the simulator's own policy objects.
  std::unique_ptr<policies::LearnedPolicy> learned;
  std::unique_ptr<policies::AdaptivePolicy> adaptive;
  // const like the pointers: decide() does not change what the advisor has learned.
  policies::Policy& active() const {
    return adaptive ? static_cast<policies::Policy&>(*adaptive) : *learned;
  }
  bool has_model() const { return adaptive ? true : learned->has_model(); }
  double estimate(int poi, int hour) const {
    return adaptive ? adaptive->estimate(poi, hour) : learned->estimate(poi, hour);
  }
  std::vector<int> context_hours() const {
    return adaptive ? learning::context_hours(context.start_clock_s, store.settings().op_time_s)
                    : learned->context_hours();
  }
  std::int64_t missions = 0;
  int last_day = -1;
  std::optional<std::string> fingerprint;  // of the store's plan, once a mission is stored
  std::vector<std::string> warnings;

  // The open mission.
  bool open = false;
  mission::Plan plan;
  std::string plan_fingerprint;
  std::vector<sim::LegCost> legs;  // empty when begun from a log or by the simulator
  policies::MissionContext context;
  std::vector<policies::VisitOutcome> visits;

  std::unique_ptr<StorePolicy> adapter;
  Status adapter_status = Ok{};

  Status replay();
  Status begin(const mission::Plan& p, std::string fp, int day, std::uint64_t stream,
               double start_clock_s, double proc_s);
  Expected<MissionSummary> close(storage::MissionRecord record);
  std::string where() const { return store.path(); }
};

namespace {

// The simulator's side of the advisor: the simulator computes gain and penalty itself, so a
// decision is the learned policy's own, and each closed mission goes to the store.
class StorePolicy final : public policies::Policy {
 public:
  explicit StorePolicy(Advisor::Impl& impl) : impl_(&impl) {}

  std::string name() const override { return impl_->active().name(); }

  void begin_mission(const policies::MissionContext& context) override {
    impl_->open = false;
    if (context.plan == nullptr) throw std::logic_error("StorePolicy: mission without a plan");
    auto begun = impl_->begin(*context.plan, context.plan->fingerprint(), context.day,
                              context.stream, context.start_clock_s, context.proc_s);
    if (!begun) fail(begun.error());
    if (!impl_->open) impl_->active().begin_mission(context);  // keep learning in memory
  }

  policies::Decision decide(const policies::VisitContext& visit) override {
    return impl_->active().decide(visit);
  }

  void observe(const policies::VisitOutcome& visit) override { impl_->active().observe(visit); }

  policies::MissionReport end_mission(const policies::MissionOutcome& outcome) override {
    if (impl_->open && impl_->adapter_status) {
      storage::MissionRecord record;
      record.end_clock_s = outcome.start_clock_s + outcome.mission_time_s;
      record.visits.assign(outcome.visits.begin(), outcome.visits.end());
      auto closed = impl_->close(std::move(record));
      if (closed) return policies::MissionReport{closed->reset};
      fail(closed.error());
    }
    // Not stored (an earlier failure): the campaign goes on learning in memory alone.
    impl_->open = false;
    return impl_->active().end_mission(outcome);
  }

 private:
  void fail(const Error& error) {
    if (impl_->adapter_status) impl_->adapter_status = error;
  }
  Advisor::Impl* impl_;
};

// The learned policy only needs the plan's POI count to fit; replayed missions carry that.
mission::Plan plan_with(std::size_t poi_count) {
  mission::Plan p;
  p.name = "replay";
  p.pois.resize(poi_count);
  return p;
}

}  // namespace

Status Advisor::Impl::replay() {
  learned.reset();
  adaptive.reset();
  if (store.settings().policy == policies::PolicyKind::adaptive) {
    if (auto valid = policies::check(store.settings().adaptive); !valid)
      return valid.error().prefixed(where() + ": stored settings");
    adaptive = std::make_unique<policies::AdaptivePolicy>(store.settings().adaptive);
  } else {
    auto made = policies::LearnedPolicy::make(store.settings());
    if (!made) return made.error().prefixed(where() + ": stored settings");
    learned = std::move(*made);
  }
  auto stored = store.missions();
  if (!stored) return stored.error();
  missions = 0;
  last_day = -1;
  fingerprint.reset();
  warnings.clear();
  std::map<std::size_t, mission::Plan> stubs;
  for (const auto& m : *stored) {
    auto& stub = stubs.try_emplace(m.visits.size(), plan_with(m.visits.size())).first->second;
    policies::MissionContext context{&stub, m.day, m.stream, m.start_clock_s, 0};
    // As the mission was flown: every result observed in visiting order, then the close.
    policies::Policy& policy = active();
    policy.begin_mission(context);
    for (const auto& visit : m.visits) policy.observe(visit);
    const policies::MissionOutcome outcome{m.day, m.start_clock_s, m.end_clock_s - m.start_clock_s,
                                           m.daily_penalty_s, m.visits};
    const auto report = policy.end_mission(outcome);
    if (report.memory_reset != m.reset) {
      warnings.push_back(fmt::format(
          "{}: mission {} (day {}) is stored with reset = {} but the policy now says {}; "
          "the experience follows the policy",
          where(), m.id, m.day, m.reset ? "yes" : "no", report.memory_reset ? "yes" : "no"));
    }
    if (!fingerprint) fingerprint = m.fingerprint;
    last_day = m.day;
    ++missions;
  }
  return Ok{};
}

Status Advisor::Impl::begin(const mission::Plan& p, std::string fp, int day, std::uint64_t stream,
                            double start_clock_s, double proc_s) {
  open = false;
  if (fingerprint && *fingerprint != fp)
    return Error{
        ErrorCode::invalid_input,
        fmt::format(
            "{}: plan '{}' (fingerprint {}) is not the store's plan (fingerprint {}); use another "
            "store for another plan",
            where(), p.name, fp, *fingerprint)};
  if (p.poi_count() == 0)
    return Error{ErrorCode::invalid_input, fmt::format("plan '{}' has no POIs", p.name)};
  if (!std::isfinite(start_clock_s) || start_clock_s < 0)
    return Error{ErrorCode::invalid_input,
                 fmt::format("start clock {} is not a time of day", start_clock_s)};
  plan = p;
  plan_fingerprint = std::move(fp);
  context = policies::MissionContext{&plan, day, stream, start_clock_s, proc_s};
  active().begin_mission(context);
  visits.clear();
  visits.reserve(plan.poi_count());
  open = true;
  return Ok{};
}

Expected<MissionSummary> Advisor::Impl::close(storage::MissionRecord record) {
  record.plan_name = plan.name;
  record.fingerprint = plan_fingerprint;
  record.day = context.day;
  record.stream = context.stream;
  record.start_clock_s = context.start_clock_s;
  record.daily_penalty_s = policies::daily_penalty_s(record.visits);
  // Refuse before learning anything, so a bad mission leaves memory and store as they were.
  if (auto ok = store.check_new_mission(record); !ok) return ok.error();
  const policies::MissionOutcome outcome{record.day, record.start_clock_s,
                                         record.end_clock_s - record.start_clock_s,
                                         record.daily_penalty_s, record.visits};
  record.reset = active().end_mission(outcome).memory_reset;
  auto id = store.insert_mission(record);
  if (!id) {
    // The store is unchanged; rebuild the memory from it and keep the mission open.
    auto restored = replay();
    if (restored)
      restored = begin(plan, plan_fingerprint, record.day, record.stream, record.start_clock_s,
                       context.proc_s);
    if (!restored)
      return Error{ErrorCode::invalid_input,
                   id.error().message + "; then " + restored.error().message};
    // The reopened mission has seen these results already (the adaptive policy learns from them).
    for (const auto& visit : record.visits) active().observe(visit);
    return id.error();
  }
  open = false;
  ++missions;
  last_day = record.day;
  if (!fingerprint) fingerprint = record.fingerprint;
  return MissionSummary{*id, record.day, record.visits.size(), record.daily_penalty_s,
                        record.reset};
}

Advisor::Advisor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Advisor::Advisor(Advisor&&) noexcept = default;
Advisor& Advisor::operator=(Advisor&&) noexcept = default;
Advisor::~Advisor() = default;

Expected<Advisor> Advisor::open(const std::string& path, const storage::OpenOptions& options) {
  auto store = storage::Store::open(path, options);
  if (!store) return store.error();
  // A store with problems (opened read-only) would replay missions it cannot vouch for.
  if (!store->problems().empty()) return Error{ErrorCode::invalid_input, store->problem_summary()};
  auto impl = std::make_unique<Impl>(std::move(*store));
  if (auto ok = impl->replay(); !ok) return ok.error();
  impl->adapter = std::make_unique<StorePolicy>(*impl);
  return Advisor(std::move(impl));
}

const storage::Settings& Advisor::settings() const { return impl_->store.settings(); }
const std::string& Advisor::path() const { return impl_->store.path(); }
std::int64_t Advisor::mission_count() const { return impl_->missions; }
const std::vector<std::string>& Advisor::warnings() const { return impl_->warnings; }
std::vector<learning::Entry> Advisor::experience() const {
  if (impl_->learned) return impl_->learned->memory().entries();
  // The adaptive policy keeps no entry list: its experience is every stored result.
  std::vector<learning::Entry> entries;
  if (auto stored = impl_->store.missions()) {
    std::int64_t mission = 0;
    for (const auto& m : *stored) {
      for (const auto& v : m.visits) entries.push_back({v.poi, v.hour, v.event, mission});
      ++mission;
    }
  }
  return entries;
}
Expected<std::vector<storage::MissionRecord>> Advisor::missions() const {
  return impl_->store.missions();
}

Expected<MissionEstimates> Advisor::begin_mission(const sim::MissionSetup& setup,
                                                  double start_clock_s, std::optional<int> day,
                                                  std::uint64_t stream) {
  auto& s = *impl_;
  if (s.open)
    return Error{ErrorCode::invalid_input,
                 "a mission is already open: end_mission() or abandon_mission() first"};
  const int d = day.value_or(s.last_day + 1);
  if (auto ok = s.begin(setup.plan(), setup.plan().fingerprint(), d, stream, start_clock_s,
                        setup.tasks().proc_s);
      !ok)
    return ok.error();
  s.legs = setup.legs();

  MissionEstimates out;
  out.day = d;
  out.missions = s.missions;
  out.has_experience = s.has_model() && s.missions > 0;
  out.hours = s.context_hours();
  for (int poi = 1; poi <= static_cast<int>(s.plan.poi_count()); ++poi) {
    const auto& leg = s.legs[static_cast<std::size_t>(poi - 1)];
    for (int hour : out.hours) {
      const policies::VisitContext visit{poi, hour * 3600.0, hour, leg.gain_s, leg.penalty_s};
      out.estimates.push_back(Estimate{poi, hour, s.estimate(poi, hour), s.active().decide(visit)});
    }
  }
  return out;
}

Expected<Advice> Advisor::decide(int poi, double clock_s) const {
  const auto& s = *impl_;
  if (!s.open || s.legs.empty())
    return Error{ErrorCode::invalid_input, "no mission begun: call begin_mission() first"};
  if (poi < 1 || poi > static_cast<int>(s.plan.poi_count()))
    return Error{ErrorCode::invalid_input, fmt::format("POI {} is not in plan '{}' (POIs 1..{})",
                                                       poi, s.plan.name, s.plan.poi_count())};
  if (!std::isfinite(clock_s) || clock_s < 0)
    return Error{ErrorCode::invalid_input,
                 fmt::format("POI {}: clock {} is not a time of day", poi, clock_s)};
  const auto& leg = s.legs[static_cast<std::size_t>(poi - 1)];
  Advice a;
  a.hour = hour_of(clock_s);
  a.gain_s = leg.gain_s;
  a.penalty_s = leg.penalty_s;
  a.decision =
      s.active().decide(policies::VisitContext{poi, clock_s, a.hour, a.gain_s, a.penalty_s});
  a.p = s.has_model() ? s.estimate(poi, a.hour) : kNaN;
  a.expected_gain_s = (1.0 - a.p) * a.gain_s - a.p * a.penalty_s;
  return a;
}

Status Advisor::record_visit(int poi, double clock_s, policies::Decision decision, bool event) {
  auto& s = *impl_;
  if (!s.open)
    return Error{ErrorCode::invalid_input, "no mission begun: call begin_mission() first"};
  const int n = static_cast<int>(s.plan.poi_count());
  if (poi < 1 || poi > n)
    return Error{ErrorCode::invalid_input,
                 fmt::format("POI {} is not in plan '{}' (POIs 1..{})", poi, s.plan.name, n)};
  const int expected = static_cast<int>(s.visits.size()) + 1;
  if (poi != expected)
    return Error{ErrorCode::invalid_input,
                 fmt::format("POI {} recorded out of visiting order: expected POI {}", poi,
                             expected > n ? n : expected)};
  const double last_s = s.visits.empty() ? s.context.start_clock_s : s.visits.back().clock_s;
  if (!std::isfinite(clock_s) || clock_s < last_s)
    return Error{ErrorCode::invalid_input,
                 fmt::format("POI {}: clock {} goes backwards (before {})", poi,
                             format_clock(clock_s), format_clock(last_s))};
  policies::VisitOutcome v;
  v.poi = poi;
  v.clock_s = clock_s;
  v.hour = hour_of(clock_s);
  v.decision = decision;
  v.event = event;
  if (!s.legs.empty()) {
    v.gain_s = s.legs[static_cast<std::size_t>(poi - 1)].gain_s;
    v.penalty_s = s.legs[static_cast<std::size_t>(poi - 1)].penalty_s;
  }
  s.visits.push_back(v);
  s.active().observe(v);
  return Ok{};
}

Expected<MissionSummary> Advisor::end_mission(double end_clock_s) {
  auto& s = *impl_;
  if (!s.open)
    return Error{ErrorCode::invalid_input, "no mission begun: call begin_mission() first"};
  if (s.visits.size() != s.plan.poi_count())
    return Error{ErrorCode::invalid_input,
                 fmt::format("only {} of the plan's {} POIs were recorded", s.visits.size(),
                             s.plan.poi_count())};
  storage::MissionRecord record;
  record.end_clock_s = end_clock_s;
  record.visits = s.visits;
  return s.close(std::move(record));
}

void Advisor::abandon_mission() { impl_->open = false; }

Expected<AbandonedSummary> Advisor::abandon_mission(const Error& why, double end_clock_s) {
  auto& s = *impl_;
  if (!s.open)
    return Error{ErrorCode::invalid_input, "no mission begun: call begin_mission() first"};
  s.open = false;
  storage::AbandonedMission record;
  record.plan_name = s.plan.name;
  record.fingerprint = s.plan_fingerprint;
  record.day = s.context.day;
  record.stream = s.context.stream;
  record.start_clock_s = s.context.start_clock_s;
  const double last_s = s.visits.empty() ? s.context.start_clock_s : s.visits.back().clock_s;
  record.end_clock_s = std::isfinite(end_clock_s) ? std::max(end_clock_s, last_s) : last_s;
  record.poi_count = static_cast<std::int64_t>(s.plan.poi_count());
  record.code = why.code;
  // One line: a message that carries a line break (a process's output) keeps its words.
  record.reason = why.message;
  for (char& c : record.reason)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  record.visits = s.visits;
  auto id = s.store.insert_abandoned(record);
  // Not learned from: back to the policy of the complete missions (the adaptive policy
  // observed these results in flight).
  auto restored = s.replay();
  if (!id) {
    if (!restored)
      return Error{id.error().code, id.error().message + "; then " + restored.error().message};
    return id.error();
  }
  if (!restored) return restored.error();
  return AbandonedSummary{*id, record.day, record.visits.size(), record.code};
}

Expected<std::vector<storage::AbandonedMission>> Advisor::abandoned_missions() const {
  return impl_->store.abandoned_missions();
}

Expected<MissionSummary> Advisor::record_log(const sim::MissionLog& log, const mission::Plan& plan,
                                             const std::string& source) {
  auto& s = *impl_;
  if (s.open)
    return Error{ErrorCode::invalid_input,
                 "a mission is already open: end_mission() or abandon_mission() first"};
  const std::string fp = plan.fingerprint();
  if (log.fingerprint != fp)
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}:2: the log's plan fingerprint {} is not plan '{}''s ({})", source,
                             log.fingerprint, plan.name, fp)};
  if (log.visits.size() != plan.poi_count())
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: the log has {} visits but plan '{}' has {} POIs", source,
                             log.visits.size(), plan.name, plan.poi_count())};
  if (auto ok = s.begin(plan, fp, log.day, 0, log.start_clock_s, 0); !ok) return ok.error();
  s.legs.clear();
  // The policy sees the log's results as it would have in flight (the adaptive policy learns
  // from them).
  for (const auto& visit : log.visits) s.active().observe(visit);
  storage::MissionRecord record;
  record.end_clock_s = log.end_clock_s;
  record.visits = log.visits;
  auto closed = s.close(std::move(record));
  s.open = false;
  if (!closed)
    return Error{ErrorCode::invalid_input, fmt::format("{}: {}", source, closed.error().message)};
  return closed;
}

policies::Policy& Advisor::policy() { return *impl_->adapter; }
Status Advisor::policy_status() const { return impl_->adapter_status; }

}  // namespace staygo::advisor
