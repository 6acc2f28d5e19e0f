// staygo advise: the advisor's p̂ and stay/go decision for every POI and hour of a mission's
// context, from the experience in a store.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "advisor/advisor.hpp"
#include "cli/command.hpp"
#include "cli/policy_options.hpp"
#include "cli/settings_options.hpp"
#include "cli/settings_registry.hpp"
#include "cli/setup_options.hpp"
#include "core/text.hpp"

namespace staygo::cli {
namespace {

struct AdviseOptions {
  SetupOptions setup;
  PolicyOptions learned;  // the store's settings: --regressor, --memory, ..., --cell-switch, ...
  std::string db;
  std::string policy;  // empty: the store's (a store not created yet: learned)
  bool json = false;
  std::shared_ptr<CommandSettings> settings;
};

// Every declared store setting under its name, as a JSON number or string.
nlohmann::json settings_json(const storage::Settings& s) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& f : storage::store_settings().fields()) {
    const auto v = f.get(s);
    if (const auto* i = std::get_if<std::int64_t>(&v.data))
      out[f.info.name] = *i;
    else if (const auto* d = std::get_if<double>(&v.data))
      out[f.info.name] = *d;
    else
      out[f.info.name] = settings::to_text(v);
  }
  return out;
}

int run_advise(const AdviseOptions& o) {
  auto start = parse_clock(o.setup.start_clock);
  if (!start) return input_error("--start: " + start.error().message);
  if (auto ok = policies::check(o.learned.settings.adaptive); !ok)
    return input_error(ok.error().prefixed("--low-prior-mean, --high-prior-mean").message);
  auto setup = resolve(o.setup, /*with_world=*/false, /*with_scenario=*/false);
  if (!setup) return input_error(setup.error().message);
  // Advice never creates or writes a store: without one there is simply no experience yet (and
  // the settings are those a new store would get from the options).
  std::error_code ec;
  const bool exists = std::filesystem::exists(o.db, ec);
  storage::OpenOptions open;
  open.mode = exists ? storage::OpenMode::read_only : storage::OpenMode::create_if_missing;
  open.settings_for_new = new_store_settings(o.learned);
  if (!o.policy.empty()) {
    if (auto ok = storage::store_settings().set(open.settings_for_new, "policy",
                                                settings::Value(o.policy));
        !ok)
      return input_error("--policy: " + ok.error().message);
  }
  auto advisor = advisor::Advisor::open(exists ? o.db : ":memory:", open);
  if (!advisor) return store_error(advisor.error());
  if (!o.policy.empty() && advisor->settings().policy != open.settings_for_new.policy)
    return input_error(fmt::format("--policy {}: {} was created with the {} policy", o.policy, o.db,
                                   policies::to_string(advisor->settings().policy)));
  if (exists) {
    if (auto same = check_store_settings(o.learned, advisor->settings(), o.db); !same)
      return input_error(same.error().message);
  }
  for (const auto& w : advisor->warnings()) fmt::print(stderr, "staygo: warning: {}\n", w);
  auto estimates = advisor->begin_mission(*setup->mission, *start);
  if (!estimates) return input_error(estimates.error().message);
  advisor->abandon_mission();

  if (o.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& e : estimates->estimates) {
      rows.push_back({{"poi", e.poi},
                      {"hour", e.hour},
                      {"p", std::isnan(e.p) ? nlohmann::json(nullptr) : nlohmann::json(e.p)},
                      {"decision", to_string(e.decision)}});
    }
    nlohmann::json out = {{"estimates", rows},
                          {"missions", estimates->missions},
                          {"has_experience", estimates->has_experience},
                          {"day", estimates->day},
                          {"start", format_clock(*start, 0)},
                          {"plan", setup->plan.name},
                          {"settings", settings_json(advisor->settings())}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("store {}: {} missions; {}\n", exists ? o.db : o.db + " (not created yet)",
             estimates->missions, storage::describe(advisor->settings()));
  if (!estimates->has_experience) {
    fmt::print(
        "no experience for this plan and these hours yet: the drone will wait at every POI\n");
  }
  fmt::print("{:>4} {:>4} {:>8} {}\n", "poi", "hour", "p", "decision");
  for (const auto& e : estimates->estimates) {
    fmt::print("{:>4} {:>4} {:>8} {}\n", e.poi, e.hour,
               std::isnan(e.p) ? std::string("-") : fmt::format("{:.4f}", e.p),
               to_string(e.decision));
  }
  return 0;
}

const Registration registration{
    "advise", "Onboard advisor: p̂ and the stay/go decision at every POI and hour, from a store",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<AdviseOptions>();
      app.add_option("--db", o->db, "Experience store (SQLite); a missing file means no experience")
          ->required();
      o->settings = std::make_shared<CommandSettings>("advise", settings_registry());
      o->setup.bind(*o->settings);
      o->learned.bind(*o->settings);
      o->settings->add_to(app);
      o->settings->option("campaign.start")->required();
      app.add_option("--policy", o->policy,
                     "learned or adaptive; default: the store's (a new store: learned)");
      app.add_flag("--json", o->json, "Write JSON instead of a table");
      return [o] { return run_advise(*o); };
    },
    70};

}  // namespace
}  // namespace staygo::cli
