#include "experiments/config.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/text.hpp"
#include "experiments/paper_setup_text.hpp"

namespace staygo::experiments {

const std::string& paper_setup_toml() {
  static const std::string text(kPaperSetupToml);
  return text;
}

namespace {

std::string where(const std::string& source, const toml::node* node) {
  if (!node) return source;
  return fmt::format("{}:{}", source, node->source().begin.line);
}

}  // namespace

Expected<SetupConfig> parse_setup_toml(std::istream& in, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(in, source);
  } catch (const toml::parse_error& e) {
    return Error{fmt::format("{}:{}: {}", source, e.source().begin.line, e.description())};
  }
  SetupConfig c;
  c.source = source;
  auto fail = [&](const toml::node* node, const std::string& what) {
    return Error{fmt::format("{}: {}", where(source, node), what)};
  };
  // Every key must be known, so a typo is an error instead of a silent default.
  const std::vector<std::pair<std::string, std::vector<std::string>>> known{
      {"mission", {"plan", "sense_time_s", "proc_time_s", "action_time_s"}},
      {"flight", {"profile", "calibration", "params"}},
      {"worlds", {"stable", "changing"}},
      {"learning", {"regressor", "memory", "reset", "op_time_s", "seed"}},
      {"experiments", {"traces", "memories", "proc_times_s", "convergence_ri_percent"}},
      {"scenario", {}}};
  for (const auto& [key, node] : root) {
    // A copy: clang 14 cannot capture a structured binding in a lambda.
    const std::string section_name(key.str());
    const auto section = std::find_if(known.begin(), known.end(),
                                      [&](const auto& k) { return k.first == section_name; });
    if (section == known.end()) return fail(&node, fmt::format("unknown section [{}]", key.str()));
    if (const auto* table = node.as_table()) {
      for (const auto& [sub, subnode] : *table) {
        const auto& keys = section->second;
        if (std::find(keys.begin(), keys.end(), sub.str()) == keys.end()) {
          return fail(&subnode, fmt::format("unknown key {}.{}", key.str(), sub.str()));
        }
      }
    }
  }
  auto number = [&](const toml::node_view<toml::node> v, double& out, const char* name,
                    double min) -> std::optional<Error> {
    if (!v) return std::nullopt;
    const auto value = v.value<double>();
    if (!value || *value < min)
      return fail(v.node(), fmt::format("{} must be a number >= {}", name, min));
    out = *value;
    return std::nullopt;
  };
  auto text = [&](const toml::node_view<toml::node> v, std::string& out,
                  const char* name) -> std::optional<Error> {
    if (!v) return std::nullopt;
    const auto value = v.value<std::string>();
    if (!value) return fail(v.node(), fmt::format("{} must be a string", name));
    out = *value;
    return std::nullopt;
  };
  std::optional<Error> err;
  if ((err = text(root["mission"]["plan"], c.plan, "mission.plan"))) return *err;
  if ((err = number(root["mission"]["sense_time_s"], c.tasks.sense_s, "mission.sense_time_s", 0)))
    return *err;
  if ((err = number(root["mission"]["proc_time_s"], c.tasks.proc_s, "mission.proc_time_s", 0)))
    return *err;
  if ((err =
           number(root["mission"]["action_time_s"], c.tasks.action_s, "mission.action_time_s", 0)))
    return *err;
  if ((err = text(root["flight"]["profile"], c.profile, "flight.profile"))) return *err;
  if ((err = text(root["flight"]["calibration"], c.calibration_file, "flight.calibration")))
    return *err;
  if (const auto* params = root["flight"]["params"].as_table()) {
    // Written as a parameter file so the one parameter parser checks names and ranges.
    for (const auto& [name, value] : *params) {
      const auto v = value.value<double>();
      if (!v) return fail(&value, fmt::format("flight.params.{} must be a number", name.str()));
      c.params_text += fmt::format("{},{}\n", name.str(), *v);
    }
  }
  if ((err = text(root["worlds"]["stable"], c.stable_world, "worlds.stable"))) return *err;
  if ((err = text(root["worlds"]["changing"], c.changing_world, "worlds.changing"))) return *err;
  if (const auto* scenarios = root["scenario"].as_array()) {
    for (const auto& node : *scenarios) {
      const auto* s = node.as_table();
      if (!s) return fail(&node, "each [[scenario]] must be a table");
      sim::Scenario scenario;
      const auto name = (*s)["name"].value<std::string>();
      if (!name) return fail(&node, "a [[scenario]] needs a name");
      scenario.name = *name;
      const auto start = (*s)["start"].value<std::string>();
      const auto boundary = (*s)["boundary"].value<std::string>();
      if (start.has_value() == boundary.has_value()) {
        return fail(&node,
                    fmt::format("scenario {}: give exactly one of start or boundary", *name));
      }
      auto clock = parse_clock(start ? *start : *boundary);
      if (!clock) return fail(&node, fmt::format("scenario {}: {}", *name, clock.error().message));
      scenario.kind =
          start ? sim::Scenario::Kind::fixed_start : sim::Scenario::Kind::half_at_boundary;
      scenario.clock_s = *clock;
      c.scenarios.push_back(scenario);
    }
  }
  if (c.scenarios.empty()) return fail(nullptr, "no [[scenario]] given");
  if ((err = text(root["learning"]["regressor"], c.regressor, "learning.regressor"))) return *err;
  if ((err = text(root["learning"]["memory"], c.memory, "learning.memory"))) return *err;
  if ((err = text(root["learning"]["reset"], c.reset, "learning.reset"))) return *err;
  if ((err = number(root["learning"]["op_time_s"], c.op_time_s, "learning.op_time_s", 0)))
    return *err;
  double seed = 0;
  if ((err = number(root["learning"]["seed"], seed, "learning.seed", 0))) return *err;
  c.learning_seed = static_cast<std::uint64_t>(seed);
  double traces = c.traces;
  if ((err = number(root["experiments"]["traces"], traces, "experiments.traces", 1))) return *err;
  c.traces = static_cast<int>(traces);
  if (const auto* memories = root["experiments"]["memories"].as_array()) {
    for (const auto& m : *memories) {
      const auto v = m.value<std::string>();
      if (!v) return fail(&m, "experiments.memories holds strings like \"12\" or \"inf\"");
      c.memories.push_back(*v);
    }
  }
  if (const auto* procs = root["experiments"]["proc_times_s"].as_array()) {
    for (const auto& p : *procs) {
      const auto v = p.value<double>();
      if (!v || *v < 0) return fail(&p, "experiments.proc_times_s holds numbers >= 0");
      c.proc_times_s.push_back(*v);
    }
  }
  if ((err = number(root["experiments"]["convergence_ri_percent"], c.convergence_ri_percent,
                    "experiments.convergence_ri_percent", 0))) {
    return *err;
  }
  return c;
}

Expected<std::unique_ptr<flight::FlightModel>> make_flight_model(
    const SetupConfig& setup, const std::string& params_file, const std::string& calibration_file) {
  const std::string table = calibration_file.empty() ? setup.calibration_file : calibration_file;
  if (!table.empty()) {
    return flight::load_calibration_table(table);
  }
  auto profile = flight::parse_profile(setup.profile);
  if (!profile) return Error{"--profile: " + profile.error().message};
  std::istringstream params_in(setup.params_text);
  auto params = flight::parse_param_file(params_in, setup.source + " [flight.params]");
  if (!params) return params.error();
  flight::FlightParams resolved = params->params;
  if (!params_file.empty()) {
    auto user = flight::load_param_file(params_file, resolved);
    if (!user) return user.error();
    for (const auto& name : user->unknown_names) {
      fmt::print(stderr, "staygo: warning: {}: unknown parameter {} ignored\n", params_file, name);
    }
    resolved = user->params;
  }
  return flight::make_kinematic_model(resolved, *profile);
}

const SetupConfig& paper_setup() {
  static const SetupConfig config = [] {
    std::istringstream in(paper_setup_toml());
    auto parsed = parse_setup_toml(in, "built-in config/paper.toml");
    if (!parsed) throw std::logic_error(parsed.error().message);
    return *parsed;
  }();
  return config;
}

}  // namespace staygo::experiments
