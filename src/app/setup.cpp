#include "app/setup.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>
#include <algorithm>
#include <fstream>
#include <sstream>

#include "app/paper_setup_text.hpp"
#include "app/toml_value.hpp"
#include "core/text.hpp"
#include "mission/task_settings.hpp"

namespace staygo::app {

const std::string& paper_setup_toml() {
  static const std::string text(kPaperSetupToml);
  return text;
}

namespace st = staygo::settings;

std::optional<st::Value> setting_value(const toml::node& node) {
  if (const auto* i = node.as_integer()) return st::Value(static_cast<std::int64_t>(i->get()));
  if (const auto* d = node.as_floating_point()) return st::Value(d->get());
  if (const auto* t = node.as_string()) return st::Value(t->get());
  if (const auto* b = node.as_boolean()) return st::Value(b->get());
  if (const auto* a = node.as_array()) {
    st::Value::List items;
    for (const auto& item : *a) {
      auto v = setting_value(item);
      if (!v) return std::nullopt;
      items.push_back(std::move(*v));
    }
    return st::Value(std::move(items));
  }
  return std::nullopt;  // a table, a date or a time
}

namespace {

std::vector<st::Field<SetupConfig>> plus(std::vector<st::Field<SetupConfig>> a,
                                         std::vector<st::Field<SetupConfig>> b) {
  for (auto& f : b) a.push_back(std::move(f));
  return a;
}

std::vector<st::Schema<SetupConfig>> make_setup_settings() {
  std::vector<st::Schema<SetupConfig>> sections;
  sections.emplace_back(
      "mission",
      plus({st::text(st::Info{.name = "plan",
                              .option = "--plan",
                              .description = "Mission plan: 'paper', or a CSV / QGC .plan / QGC "
                                             "WPL file"},
                     &SetupConfig::plan)},
           st::nest(mission::task_time_settings(), &SetupConfig::tasks)));
  sections.emplace_back(
      "flight",
      std::vector<st::Field<SetupConfig>>{
          st::choice(
              st::Info{.name = "profile",
                       .option = "--profile",
                       .description = "Flight profile: guided (GUIDED position targets) or "
                                      "auto (AUTO S-curves)"},
              &SetupConfig::profile,
              {{"guided", flight::Profile::guided}, {"auto", flight::Profile::auto_mission}}),
          st::text(st::Info{.name = "calibration",
                            .option = "--calibration",
                            .description = "Calibration table CSV (kind,leg_m,proc_s,time_s) "
                                           "instead of the flight model ('': none)"},
                   &SetupConfig::calibration_file)});
  sections.emplace_back("flight.params",
                        st::nest(flight::flight_param_settings(), &SetupConfig::params));
  sections.emplace_back(
      "worlds",
      std::vector<st::Field<SetupConfig>>{
          st::text(st::Info{.name = "stable",
                            .description = "The stable world: 'stable' or a TOML world file"},
                   &SetupConfig::stable_world),
          st::text(st::Info{.name = "changing",
                            .description = "The changing world (E2, E4): 'changing' or a TOML "
                                           "world file"},
                   &SetupConfig::changing_world)});
  sections.emplace_back("learning", st::nest(policies::learner_settings(), &SetupConfig::learning));
  sections.emplace_back(
      "experiments",
      std::vector<st::Field<SetupConfig>>{
          // Trace k is generated from seed k; 100 000 traces is days of computing already.
          st::count(st::Info{.name = "traces",
                             .option = "--traces",
                             .unit = "traces",
                             .description = "Traces per configuration (trace k from seed k)",
                             .min = 1,
                             .max = 100000},
                    &SetupConfig::traces),
          st::counts_or_inf(st::Info{.name = "memories",
                                     .unit = "entries",
                                     .description = "E1/E2: the memories H compared",
                                     .min = 1,
                                     .max = 1000000},
                            &SetupConfig::memories),
          st::numbers(st::Info{.name = "proc_times_s",
                               .unit = "s",
                               .description = "E5: the procT values compared",
                               .min = 0,
                               .max = 86400},
                      &SetupConfig::proc_times_s),
          st::number(st::Info{.name = "convergence_ri_percent",
                              .unit = "%",
                              .description = "A day has converged when the mean RI is below "
                                             "this",
                              .min = 0,
                              .max = 1000},
                     &SetupConfig::convergence_ri_percent)});
  return sections;
}

std::vector<std::string> section_names() {
  std::vector<std::string> names{"scenario"};
  for (const auto& s : setup_settings()) names.push_back(s.section());
  return names;
}

class SetupReader {
 public:
  explicit SetupReader(std::string source) : source_(std::move(source)) {}

  Error at(const toml::node* node, const std::string& what) const {
    if (!node || !node->source().begin)
      return Error{ErrorCode::invalid_input, fmt::format("{}: {}", source_, what)};
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}:{}: {}", source_, node->source().begin.line, what)};
  }

  // Every key of a section's table through its schema; unknown keys are errors.
  Status read_section(SetupConfig& c, const st::Schema<SetupConfig>& schema,
                      const toml::table& table) const {
    for (const auto& [key, node] : table) {
      const std::string name(key.str());
      if (schema.section() == "flight" && name == "params" && node.is_table()) continue;
      const auto* field = schema.find(name);
      if (!field) {
        return at(&node, fmt::format("unknown key {} in [{}]{}", name, schema.section(),
                                     st::did_you_mean(name, schema.names())));
      }
      const auto value = setting_value(node);
      const std::string qualified = schema.section() + "." + name;
      if (!value) return at(&node, fmt::format("{}: a table is not a value", qualified));
      // TOML is typed: traces = "20" is a mistake the command line's text cannot make.
      if (auto ok = st::check_type(field->info, *value); !ok)
        return at(&node, fmt::format("{}: {}", qualified, ok.error().message));
      if (auto ok = field->set(c, *value); !ok)
        return at(&node, fmt::format("{}: {}", qualified, ok.error().message));
      c.origins[qualified] = {at(&node, "").message, *schema.text(c, name)};
    }
    return Ok{};
  }

  Status read_scenarios(SetupConfig& c, const toml::node& node) const {
    const auto* list = node.as_array();
    if (!list) return at(&node, "scenario must be written [[scenario]] (an array of tables)");
    const std::vector<std::string> keys{"name", "start", "boundary"};
    for (const auto& item : *list) {
      const auto* s = item.as_table();
      if (!s) return at(&item, "each [[scenario]] must be a table");
      for (const auto& [key, value] : *s) {
        const std::string k(key.str());
        if (std::find(keys.begin(), keys.end(), k) == keys.end())
          return at(&value, fmt::format("unknown key {} in [[scenario]]{} (keys: name, start, "
                                        "boundary)",
                                        k, st::did_you_mean(k, keys)));
      }
      const auto name = (*s)["name"].value<std::string>();
      if (!name || name->empty()) return at(&item, "a [[scenario]] needs a name (text)");
      for (const auto& known : c.scenarios)
        if (known.name == *name)
          return at((*s).get("name"), fmt::format("scenario {} is given twice", *name));
      const auto start = (*s)["start"].value<std::string>();
      const auto boundary = (*s)["boundary"].value<std::string>();
      if (start.has_value() == boundary.has_value())
        return at(&item, fmt::format("scenario {}: give exactly one of start or boundary (a "
                                     "clock \"HH:MM\")",
                                     *name));
      const toml::node* clock_node = (*s).get(start ? "start" : "boundary");
      auto clock = parse_clock(start ? *start : *boundary);
      if (!clock)
        return at(clock_node, fmt::format("scenario {}: {}: {}", *name,
                                          start ? "start" : "boundary", clock.error().message));
      sim::Scenario scenario;
      scenario.name = *name;
      scenario.kind =
          start ? sim::Scenario::Kind::fixed_start : sim::Scenario::Kind::half_at_boundary;
      scenario.clock_s = *clock;
      c.scenarios.push_back(scenario);
    }
    return Ok{};
  }

 private:
  std::string source_;
};

}  // namespace

const std::vector<st::Schema<SetupConfig>>& setup_settings() {
  static const std::vector<st::Schema<SetupConfig>> sections = make_setup_settings();
  return sections;
}

const st::Schema<SetupConfig>* setup_section(std::string_view name) {
  for (const auto& s : setup_settings())
    if (s.section() == name) return &s;
  return nullptr;
}

Status set_setting(SetupConfig& setup, std::string_view qualified_name, std::string_view text) {
  const auto dot = qualified_name.rfind('.');
  const std::string section(dot == std::string_view::npos ? std::string_view{}
                                                          : qualified_name.substr(0, dot));
  const std::string name(dot == std::string_view::npos ? qualified_name
                                                       : qualified_name.substr(dot + 1));
  const auto* schema = setup_section(section);
  if (!schema) {
    return Error{
        ErrorCode::invalid_input,
        fmt::format("unknown setting '{}': expected section.name, sections {}{}", qualified_name,
                    fmt::join(section_names(), ", "), st::did_you_mean(section, section_names()))};
  }
  if (auto ok = schema->set(setup, name, st::Value(std::string(text))); !ok)
    return ok.error().prefixed(std::string(qualified_name));
  return Ok{};
}

Error at_setting(const SetupConfig& setup, std::string_view qualified_name, const Error& error) {
  const auto origin = setup.origins.find(qualified_name);
  if (origin == setup.origins.end()) return error;
  const auto dot = qualified_name.rfind('.');
  const auto* schema = setup_section(qualified_name.substr(0, dot));
  if (!schema || schema->text(setup, qualified_name.substr(dot + 1)) != origin->second.text)
    return error;
  // origin->second.where ends in ": " (SetupReader::at with no text).
  return error.prefixed(origin->second.where + std::string(qualified_name));
}

Expected<SetupConfig> parse_setup_toml(std::istream& in, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(in, source);
  } catch (const toml::parse_error& e) {
    // toml++ quotes the text it saw, which may hold the line's newline: one printable line.
    return Error{ErrorCode::invalid_input, fmt::format("{}:{}: {}", source, e.source().begin.line,
                                                       quote_value(e.description(), 120))};
  }
  SetupConfig c;
  c.source = source;
  const SetupReader reader(source);
  // Every section and key must be known, so a typo is an error instead of a silent default.
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (name == "scenario") {
      if (auto ok = reader.read_scenarios(c, node); !ok) return ok.error();
      continue;
    }
    const auto* schema = setup_section(name);
    const auto* table = node.as_table();
    if (!schema || !table) {
      return reader.at(&node, fmt::format("unknown section [{}]{}", name,
                                          st::did_you_mean(name, section_names())));
    }
    if (auto ok = reader.read_section(c, *schema, *table); !ok) return ok.error();
    if (name == "flight") {
      if (const auto* params = (*table)["params"].as_table()) {
        if (auto ok = reader.read_section(c, *setup_section("flight.params"), *params); !ok)
          return ok.error();
      }
    }
  }
  if (c.scenarios.empty()) return reader.at(nullptr, "no [[scenario]] given");
  return c;
}

Expected<std::unique_ptr<flight::FlightModel>> make_flight_model(
    const SetupConfig& setup, const std::string& params_file, const std::string& calibration_file) {
  const std::string table = calibration_file.empty() ? setup.calibration_file : calibration_file;
  if (!table.empty()) {
    auto loaded = flight::load_calibration_table(table);
    if (!loaded && calibration_file.empty())
      return at_setting(setup, "flight.calibration", loaded.error());
    return loaded;
  }
  flight::FlightParams resolved = setup.params;
  if (!params_file.empty()) {
    auto user = flight::load_param_file(params_file, resolved);
    if (!user) return user.error();
    for (const auto& name : user->unknown_names) {
      fmt::print(stderr, "staygo: warning: {}: unknown parameter {} ignored\n", params_file, name);
    }
    resolved = user->params;
  }
  return flight::make_kinematic_model(resolved, setup.profile);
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

}  // namespace staygo::app
