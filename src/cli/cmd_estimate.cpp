// staygo estimate: fit a regressor on an experience file and print p̂ (paper §V, paper-setup §5).
#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "cli/checks.hpp"
#include "cli/command.hpp"
#include "cli/settings_options.hpp"
#include "cli/settings_registry.hpp"
#include "core/input_file.hpp"
#include "core/limits.hpp"
#include "core/text.hpp"
#include "learning/experience_csv.hpp"
#include "learning/experience_memory.hpp"
#include "learning/regressor.hpp"
#include "policies/learned_policy.hpp"

namespace {

struct Options {
  std::string experience;
  // The learner's declared settings; estimate's own default is H = inf (the whole file).
  staygo::policies::LearnerSettings learner{.memory = std::nullopt};
  std::string pois;
  std::string hours;
  bool json = false;
  std::shared_ptr<staygo::cli::CommandSettings> settings;
};

int run(const Options& o) {
  using namespace staygo;
  auto regressor = learning::make_regressor(o.learner.regressor);
  const auto memory_limit = o.learner.memory;
  std::optional<IntRange> poi_range, hour_range;
  if (!o.pois.empty()) {
    auto r = parse_int_range(o.pois, 1, limits::kMaxPois);
    if (!r) return cli::input_error("--pois: " + r.error().message);
    poi_range = *r;
  }
  if (!o.hours.empty()) {
    auto r = parse_int_range(o.hours, 0, 23);
    if (!r) return cli::input_error("--hours: " + r.error().message);
    hour_range = *r;
  }

  const auto text = read_input_file(o.experience, "experience");
  if (!text) return cli::input_error(text.error().message);
  std::istringstream file(*text);
  const auto entries = learning::parse_experience_csv(file, o.experience);
  if (!entries) return cli::input_error(entries.error().message);
  if (entries->empty()) return cli::input_error(fmt::format("{}: no entries", o.experience));

  learning::ExperienceMemory memory(memory_limit);
  if (auto loaded = memory.load(*entries); !loaded) return cli::input_error(loaded.error().message);
  int max_poi = 1;
  std::set<std::pair<int, int>> present;
  for (const auto& e : *entries) {
    max_poi = std::max(max_poi, e.poi);
    present.insert({e.poi, e.hour});
  }
  std::vector<int> all_hours(24);
  for (int h = 0; h < 24; ++h) all_hours[static_cast<std::size_t>(h)] = h;
  const auto data = memory.training_set({IntRange{1, max_poi}, all_hours});
  if (auto fitted = regressor->fit(data.features, data.targets, &data.weights); !fitted)
    return cli::input_error(fmt::format("{}: {}", o.experience, fitted.error().message));

  // The pairs asked: the grid of --pois x --hours (a missing range: the file's), else every
  // pair present in the file.
  std::vector<std::pair<int, int>> asked;
  if (poi_range || hour_range) {
    int poi_lo = present.begin()->first, poi_hi = present.rbegin()->first;
    int hour_lo = 23, hour_hi = 0;
    for (const auto& [poi, hour] : present) {
      hour_lo = std::min(hour_lo, hour);
      hour_hi = std::max(hour_hi, hour);
    }
    const IntRange pr = poi_range.value_or(IntRange{poi_lo, poi_hi});
    const IntRange hr = hour_range.value_or(IntRange{hour_lo, hour_hi});
    for (int poi = pr.first; poi <= pr.last; ++poi)
      for (int hour = hr.first; hour <= hr.last; ++hour) asked.push_back({poi, hour});
  } else {
    asked.assign(present.begin(), present.end());
  }

  nlohmann::json out = nlohmann::json::array();
  if (!o.json) fmt::print("{:>5} {:>4} {:>10}\n", "poi", "hour", "p");
  for (const auto& [poi, hour] : asked) {
    const std::array<double, 2> x{static_cast<double>(poi), static_cast<double>(hour)};
    const double p = std::clamp(regressor->predict_row(x), 0.0, 1.0);
    if (o.json) {
      out.push_back({{"poi", poi}, {"hour", hour}, {"p", p}});
    } else {
      fmt::print("{:>5} {:>4} {:>10.6f}\n", poi, hour, p);
    }
  }
  if (o.json) std::cout << out.dump() << '\n';
  return 0;
}

staygo::cli::Runner setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.add_option("--experience", o->experience,
                 "Experience CSV 'poi,hour,event' (optionally ',mission'), oldest first")
      ->required();
  o->settings =
      std::make_shared<staygo::cli::CommandSettings>("estimate", staygo::cli::settings_registry());
  o->settings->bind("policy", staygo::policies::learner_settings(), o->learner);
  o->settings->add_to(app);
  app.add_option("--pois", o->pois,
                 "Predict for POIs A-B (with --hours: the grid; default: the pairs in the file)")
      ->check(staygo::cli::int_range(1, staygo::limits::kMaxPois));
  app.add_option("--hours", o->hours, "Predict for hours A-B (0-23)")
      ->check(staygo::cli::int_range(0, 23));
  app.add_flag("--json", o->json, "Print a JSON array of {poi, hour, p} instead of a table");
  return [o] { return run(*o); };
}

const staygo::cli::Registration registration{
    "estimate", "Fit a regressor on an experience file and print the estimated probabilities",
    setup, 60};

}  // namespace
