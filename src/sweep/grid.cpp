// The grid file: its sections, names and values, each checked through the settings'
// declarations (core/settings.hpp) before any cell is flown.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "app/toml_value.hpp"
#include "core/input_file.hpp"
#include "core/limits.hpp"
#include "core/text.hpp"
#include "flight/flight_model.hpp"
#include "mission/plan_io.hpp"
#include "sim/scenario.hpp"
#include "sweep/sweep.hpp"
#include "sweep/sweep_internal.hpp"
#include "world/world.hpp"

namespace staygo::sweep {

namespace st = staygo::settings;

const st::Schema<RunSettings>& run_settings() {
  static const st::Schema<RunSettings> schema(
      "run",
      {st::text(st::Info{.name = "world",
                         .option = "--world",
                         .description = "World: a built-in one or a TOML world file"},
                &RunSettings::world),
       st::text(st::Info{.name = "scenario",
                         .option = "--scenario",
                         .description = "Scenario: one of the setup's (out, out-in, in-out)"},
                &RunSettings::scenario)});
  return schema;
}

std::string_view to_string(Metric metric) {
  switch (metric) {
    case Metric::mean_ri:
      return "mean_ri";
    case Metric::median_ri:
      return "median_ri";
    case Metric::p95_ri:
      return "p95_ri";
    case Metric::worst_ri:
      return "worst_ri";
    case Metric::gain:
      return "gain";
    case Metric::resets:
      return "resets";
  }
  return "?";
}

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names{"mean_ri",  "median_ri", "p95_ri",
                                              "worst_ri", "gain",      "resets"};
  return names;
}

namespace {

// The grid's own settings ([sweep]), declared as every other setting is.
struct SweepSettings {
  int traces = 1;
  int days = 31;
  std::string metric_days;  // "A-B"; empty: 1..days-1
  Metric figure_metric = Metric::mean_ri;
  policies::PolicySettings baseline;  // only its policy is read
};

std::vector<std::pair<std::string, Metric>> metric_choices() {
  std::vector<std::pair<std::string, Metric>> out;
  for (const auto& name : metric_names())
    for (auto m : {Metric::mean_ri, Metric::median_ri, Metric::p95_ri, Metric::worst_ri,
                   Metric::gain, Metric::resets})
      if (to_string(m) == name) out.emplace_back(name, m);
  return out;
}

const st::Schema<SweepSettings>& sweep_settings() {
  static const st::Schema<SweepSettings> schema = [] {
    std::vector<st::Field<SweepSettings>> fields{
        st::count(st::Info{.name = "traces",
                           .unit = "traces",
                           .description = "Traces per cell: 0..traces-1 (trace k from seed k)",
                           .min = 1,
                           .max = 100000},
                  &SweepSettings::traces),
        st::count(st::Info{.name = "days",
                           .unit = "days",
                           .description = "Days flown per trace: 0..days-1 (a shorter world "
                                          "holds its last day)",
                           .min = 2,
                           .max = limits::kMaxDays},
                  &SweepSettings::days),
        st::text(st::Info{.name = "metric_days",
                          .description = "The days the metrics pool, A-B (default: 1 to the "
                                         "last day; day 0 has no experience)"},
                 &SweepSettings::metric_days),
        st::choice(st::Info{.name = "figure_metric", .description = "The metric the figures show"},
                   &SweepSettings::figure_metric, metric_choices())};
    // baseline: the policy setting's own declaration, under another name.
    auto baseline = policies::policy_settings().find("policy");
    auto nested = st::nest(st::Schema<policies::PolicySettings>("policy", {*baseline}),
                           &SweepSettings::baseline);
    nested.front().info.name = "baseline";
    nested.front().info.option.clear();
    nested.front().info.description = "The policy the gain metric compares with";
    fields.push_back(nested.front());
    return st::Schema<SweepSettings>("sweep", std::move(fields));
  }();
  return schema;
}

// Every setting an axis may name, as a field of CellConfig: by its grid name ("proc_time_s",
// "mission.proc_time_s", "flight.params.WPNAV_SPEED") or by its qualified name in the settings
// registry (`staygo settings`: "flight.WPNAV_SPEED", "policy.memory", "world.name").
struct AxisSetting {
  std::string qualified;
  std::string bare;
  st::Field<CellConfig> field;
  std::string registered;
};

// The registry's name of a grid's qualified name.
std::string registered_name(const std::string& qualified, const std::string& bare) {
  if (qualified.starts_with("flight.params.") || qualified.starts_with("learning."))
    return (qualified.starts_with("flight.") ? "flight." : "policy.") + bare;
  if (qualified == "run.world") return "world.name";
  if (qualified == "run.scenario") return "campaign.scenario";
  return qualified;
}

const std::vector<AxisSetting>& axis_settings() {
  static const std::vector<AxisSetting> table = [] {
    std::vector<AxisSetting> out;
    // [worlds] and [experiments] say what `reproduce` compares; a cell flies one world.
    for (const char* section : {"mission", "flight", "flight.params", "learning"}) {
      const auto* schema = app::setup_section(section);
      for (auto& f : st::nest(*schema, &CellConfig::setup))
        out.push_back({std::string(section) + "." + f.info.name, f.info.name, f, {}});
    }
    // The policy and its settings; the learner's are [learning]'s (the same declarations).
    const auto learner = policies::learner_settings().names();
    for (auto& f : st::nest(policies::policy_settings(), &CellConfig::policy)) {
      if (std::find(learner.begin(), learner.end(), f.info.name) != learner.end()) continue;
      out.push_back({"policy." + f.info.name, f.info.name, f, {}});
    }
    for (auto& f : st::nest(run_settings(), &CellConfig::run))
      out.push_back({"run." + f.info.name, f.info.name, f, {}});
    for (auto& s : out) s.registered = registered_name(s.qualified, s.bare);
    return out;
  }();
  return table;
}

// A world parameter as a setting of the cell: a probability, checked as the world file's
// declaration says ([0, 1]); whether the cell's world declares it is checked in check_files.
// How a grid names a world parameter's axis: "world_parameters.high" ([axes.world_parameters]).
constexpr std::string_view kWorldParameterSection = "world_parameters.";

AxisSetting world_parameter_setting(const std::string& name) {
  const std::string qualified = std::string(kWorldParameterPrefix) + name;
  st::Info info{.name = name,
                .description = "World parameter " + name + " (declared by the world file)",
                .kind = st::Kind::number,
                .min = 0,
                .max = 1};
  st::Field<CellConfig> field{
      info,
      [name, info](CellConfig& c, const st::Value& v) -> Status {
        auto x = st::check_number(info, v);
        if (!x) return x.error();
        c.run.world_parameters[name] = *x;
        return Ok{};
      },
      [name](const CellConfig& c) {
        const auto it = c.run.world_parameters.find(name);
        return st::Value(it == c.run.world_parameters.end() ? 0.0 : it->second);
      }};
  return {qualified, std::string(kWorldParameterSection) + name, std::move(field), qualified};
}

bool is_world_parameter(std::string_view qualified) {
  return qualified.substr(0, kWorldParameterPrefix.size()) == kWorldParameterPrefix;
}

std::vector<std::string> axis_names() {
  std::vector<std::string> names;
  for (const auto& s : axis_settings()) names.push_back(s.bare);
  return names;
}

const AxisSetting* find_axis_setting(std::string_view name) {
  for (const auto& s : axis_settings())
    if (s.qualified == name || s.bare == name || s.registered == name) return &s;
  return nullptr;
}

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

class GridReader {
 public:
  explicit GridReader(std::string source) : source_(std::move(source)) {}

  std::string where(const toml::node* node) const {
    if (!node || !node->source().begin) return source_;
    return fmt::format("{}:{}", source_, node->source().begin.line);
  }
  Error at(const toml::node* node, const std::string& what) const {
    return Error{ErrorCode::invalid_input, fmt::format("{}: {}", where(node), what)};
  }

  Status read_sweep(Grid& grid, const toml::table& table, SweepSettings& s,
                    const toml::node*& metrics, const toml::node*& zip, const toml::node*& heatmaps,
                    const toml::node*& metric_days) const {
    const auto& schema = sweep_settings();
    std::vector<std::string> keys = schema.names();
    keys.insert(keys.end(), {"metrics", "zip", "heatmaps"});
    for (const auto& [key, node] : table) {
      const std::string name(key.str());
      if (name == "metrics") {
        metrics = &node;
        continue;
      }
      if (name == "zip") {
        zip = &node;
        continue;
      }
      if (name == "heatmaps") {
        heatmaps = &node;
        continue;
      }
      const auto* field = schema.find(name);
      if (!field)
        return at(&node, fmt::format("sweep.{}: unknown key in [sweep]{}", name,
                                     st::did_you_mean(name, keys)));
      const auto value = app::setting_value(node);
      if (!value) return at(&node, fmt::format("sweep.{}: a table is not a value", name));
      if (auto ok = st::check_type(field->info, *value); !ok)
        return at(&node, fmt::format("sweep.{}: {}", name, ok.error().message));
      if (auto ok = field->set(s, *value); !ok)
        return at(&node, fmt::format("sweep.{}: {}", name, ok.error().message));
      if (name == "metric_days") metric_days = &node;
      if (name == "baseline") grid.baseline = s.baseline.policy;
    }
    return Ok{};
  }

  // An axis's values: a list, a range table {from, to, step}, or one value (fixed).
  Status read_axis(const AxisSetting& setting, const std::string& key, const toml::node& node,
                   Axis& axis) const {
    const auto& info = setting.field.info;
    const std::string name = "axes." + key;
    std::vector<std::pair<st::Value, const toml::node*>> values;
    const bool list_kind = info.kind == st::Kind::numbers || info.kind == st::Kind::counts;
    if (const auto* range = node.as_table()) {
      if (auto ok = read_range(*range, name, values); !ok) return ok;
    } else if (const auto* array = node.as_array();
               array && (!list_kind || (!array->empty() && (*array)[0].is_array()))) {
      if (array->empty())
        return at(&node, fmt::format("{}: an axis needs at least one value", name));
      for (const auto& item : *array) {
        auto v = app::setting_value(item);
        if (!v) return at(&item, fmt::format("{}: a table is not a value", name));
        values.emplace_back(std::move(*v), &item);
      }
    } else {
      auto v = app::setting_value(node);
      if (!v) return at(&node, fmt::format("{}: a date or time is not a value", name));
      values.emplace_back(std::move(*v), &node);
    }
    CellConfig scratch;
    std::set<std::string> seen;
    for (auto& [value, item] : values) {
      if (auto ok = st::check_type(info, value); !ok)
        return at(item, fmt::format("{}: {}", name, ok.error().message));
      if (auto ok = setting.field.set(scratch, value); !ok)
        return at(item, fmt::format("{}: {}", name, ok.error().message));
      auto label = st::to_text(setting.field.get(scratch));
      if (!seen.insert(label).second)
        return at(item, fmt::format("{}: the value {} is given twice", name, label));
      axis.labels.push_back(std::move(label));
      axis.values.push_back(std::move(value));
    }
    axis.name = key;
    axis.qualified = setting.qualified;
    axis.where = where(&node);
    return Ok{};
  }

  Status read_range(const toml::table& range, const std::string& name,
                    std::vector<std::pair<st::Value, const toml::node*>>& values) const {
    const std::vector<std::string> keys{"from", "to", "step"};
    for (const auto& [key, node] : range) {
      const std::string k(key.str());
      if (std::find(keys.begin(), keys.end(), k) == keys.end())
        return at(&node, fmt::format("{}: unknown key {} in a range (keys: from, to, step){}", name,
                                     k, st::did_you_mean(k, keys)));
    }
    double x[3] = {0, 0, 0};
    bool integral = true;
    for (int i = 0; i < 3; ++i) {
      const auto* node = range.get(keys[static_cast<std::size_t>(i)]);
      if (!node)
        return at(&range, fmt::format("{}: a range needs from, to and step ({} is missing)", name,
                                      keys[static_cast<std::size_t>(i)]));
      if (const auto* n = node->as_integer()) {
        x[i] = static_cast<double>(n->get());
      } else if (const auto* d = node->as_floating_point(); d && std::isfinite(d->get())) {
        x[i] = d->get();
        integral = false;
      } else {
        return at(node, fmt::format("{}: {} must be a finite number", name,
                                    keys[static_cast<std::size_t>(i)]));
      }
    }
    const toml::node* step_node = range.get("step");
    if (!(x[2] > 0)) return at(step_node, fmt::format("{}: step must be positive", name));
    if (x[1] < x[0]) return at(range.get("to"), fmt::format("{}: to is below from", name));
    const double n = std::floor((x[1] - x[0]) / x[2] * (1 + 1e-12)) + 1;
    if (n > 1e6) return at(step_node, fmt::format("{}: the range has more than 10^6 values", name));
    for (int i = 0; i < static_cast<int>(n); ++i) {
      const double v = x[0] + x[2] * i;
      if (integral)
        values.emplace_back(st::Value(static_cast<std::int64_t>(std::llround(v))), step_node);
      else
        values.emplace_back(st::Value(v), step_node);
    }
    return Ok{};
  }

  // A list of lists of axis names (zip groups, heatmap pairs).
  Expected<std::vector<std::vector<std::size_t>>> name_groups(
      const toml::node& node, const std::string& key, const Grid& grid,
      const std::map<std::string, const toml::node*>& fixed) const {
    std::vector<std::vector<std::size_t>> out;
    const auto* outer = node.as_array();
    if (!outer) return at(&node, fmt::format("sweep.{}: write [[\"a\", \"b\"], ...]", key));
    for (const auto& group : *outer) {
      const auto* inner = group.as_array();
      if (!inner) return at(&group, fmt::format("sweep.{}: write [[\"a\", \"b\"], ...]", key));
      std::vector<std::size_t> ids;
      for (const auto& item : *inner) {
        const auto text = item.value<std::string>();
        if (!text) return at(&item, fmt::format("sweep.{}: an axis name is text", key));
        std::size_t id = grid.axes.size();
        for (std::size_t a = 0; a < grid.axes.size(); ++a)
          if (grid.axes[a].name == *text) id = a;
        if (id == grid.axes.size()) {
          if (fixed.count(*text))
            return at(&item,
                      fmt::format("sweep.{}: {} has one value: it is not an axis", key, *text));
          std::vector<std::string> names;
          for (const auto& a : grid.axes) names.push_back(a.name);
          return at(&item, fmt::format("sweep.{}: {} is not an axis of [axes]{}", key, *text,
                                       st::did_you_mean(*text, names)));
        }
        if (std::find(ids.begin(), ids.end(), id) != ids.end())
          return at(&item, fmt::format("sweep.{}: {} is named twice", key, *text));
        ids.push_back(id);
      }
      out.push_back(std::move(ids));
    }
    return out;
  }

 private:
  std::string source_;
};

// Every file a value names is loaded once here, so a missing plan or a world that does not fit
// the plan is refused before any cell flies.
Status check_files(Grid& grid, const GridReader& reader,
                   const std::map<std::string, const toml::node*>& fixed) {
  std::vector<std::string> plans{grid.base.setup.plan}, worlds{grid.base.run.world},
      scenarios{grid.base.run.scenario}, calibrations{grid.base.setup.calibration_file};
  std::map<std::string, std::string> where;
  for (const auto& axis : grid.axes) {
    std::vector<std::string>* list = nullptr;
    if (axis.qualified == "mission.plan") list = &plans;
    if (axis.qualified == "run.world") list = &worlds;
    if (axis.qualified == "run.scenario") list = &scenarios;
    if (axis.qualified == "flight.calibration") list = &calibrations;
    if (!list) continue;
    *list = axis.labels;
    where[axis.qualified] = axis.where + ": axes." + axis.name;
  }
  const auto fail = [&](const std::string& qualified, const Error& e) {
    const auto at = where.find(qualified);
    const std::string prefix =
        at != where.end() ? at->second : fmt::format("{}: {}", grid.source, qualified);
    return Error{ErrorCode::invalid_input, fmt::format("{}: {}", prefix, e.message)};
  };
  for (const auto& name : scenarios)
    if (auto s = sim::find_scenario(grid.base.setup.scenarios, name); !s)
      return fail("run.scenario", s.error());
  for (const auto& table : calibrations) {
    if (table.empty()) continue;
    if (auto t = flight::load_calibration_table(table); !t)
      return fail("flight.calibration", t.error());
  }
  // Every world must declare every parameter the grid sets, each checked on its own so the
  // message names its line (with the axis's first value: the others are probabilities,
  // checked when the grid was read).
  struct Parameter {
    world::WorldParameterValues value;
    std::string where;
  };
  std::vector<Parameter> parameters;
  for (const auto& axis : grid.axes) {
    if (!is_world_parameter(axis.qualified)) continue;
    CellConfig scratch;
    const auto setting =
        world_parameter_setting(axis.qualified.substr(kWorldParameterPrefix.size()));
    if (auto ok = setting.field.set(scratch, axis.values.front()); !ok) return ok.error();
    parameters.push_back({scratch.run.world_parameters, axis.where + ": axes." + axis.name});
  }
  for (const auto& [name, node] : fixed) {
    if (name.compare(0, kWorldParameterSection.size(), kWorldParameterSection) != 0) continue;
    const auto bare = name.substr(kWorldParameterSection.size());
    parameters.push_back(
        {{{bare, grid.base.run.world_parameters.at(bare)}}, reader.where(node) + ": axes." + name});
  }
  for (const auto& plan_name : plans) {
    auto plan = mission::load_plan(plan_name);
    if (!plan) return fail("mission.plan", plan.error());
    grid.plan_pois.push_back(plan->poi_count());
    for (const auto& world_name : worlds) {
      if (auto w = world::load_world(world_name, *plan); !w) return fail("run.world", w.error());
      for (const auto& parameter : parameters)
        if (auto w = world::load_world(world_name, *plan, parameter.value); !w)
          return Error{ErrorCode::invalid_input,
                       fmt::format("{}: {}", parameter.where, w.error().message)};
    }
  }
  return Ok{};
}

}  // namespace

std::size_t Grid::cell_count() const {
  std::size_t n = 1;
  for (const auto& d : dimensions) n *= axes[d.front()].values.size();
  return n;
}

std::optional<std::size_t> Grid::axis_index(std::string_view qualified) const {
  for (std::size_t a = 0; a < axes.size(); ++a)
    if (axes[a].qualified == qualified) return a;
  return std::nullopt;
}

std::vector<std::size_t> Grid::value_indices(std::size_t cell) const {
  std::vector<std::size_t> out(axes.size(), 0);
  for (std::size_t d = dimensions.size(); d-- > 0;) {
    const std::size_t n = axes[dimensions[d].front()].values.size();
    for (auto a : dimensions[d]) out[a] = cell % n;
    cell /= n;
  }
  return out;
}

Expected<CellConfig> Grid::cell_config(std::size_t cell) const {
  CellConfig config = base;
  const auto indices = value_indices(cell);
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const auto& q = axes[a].qualified;
    std::optional<AxisSetting> parameter;
    if (is_world_parameter(q))
      parameter = world_parameter_setting(q.substr(kWorldParameterPrefix.size()));
    const auto* setting = parameter ? &*parameter : find_axis_setting(q);
    if (auto ok = setting->field.set(config, axes[a].values[indices[a]]); !ok)
      return ok.error().prefixed(axes[a].where + ": axes." + axes[a].name);
  }
  return config;
}

const st::Field<CellConfig>* axis_field(std::string_view qualified) {
  const auto* s = find_axis_setting(qualified);
  return s ? &s->field : nullptr;
}

Expected<Grid> parse_grid(std::string_view text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    return Error{ErrorCode::invalid_input, fmt::format("{}:{}: {}", source, e.source().begin.line,
                                                       quote_value(e.description(), 120))};
  }
  Grid grid;
  grid.source = source;
  grid.text = std::string(text);
  grid.hash = fnv1a(text);
  const GridReader reader(source);
  SweepSettings s;
  const toml::node *metrics = nullptr, *zip = nullptr, *heatmaps = nullptr, *metric_days = nullptr;
  const toml::table* axes = nullptr;
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (name == "sweep" && node.is_table()) {
      if (auto ok =
              reader.read_sweep(grid, *node.as_table(), s, metrics, zip, heatmaps, metric_days);
          !ok)
        return ok.error();
    } else if (name == "axes" && node.is_table()) {
      axes = node.as_table();
    } else {
      return reader.at(&node, fmt::format("{}: unknown section (sections: [sweep], [axes]){}", name,
                                          st::did_you_mean(name, {"sweep", "axes"})));
    }
  }
  grid.traces = s.traces;
  grid.days = s.days;
  grid.figure_metric = s.figure_metric;
  grid.first_metric_day = 1;
  grid.last_metric_day = s.days - 1;
  if (!s.metric_days.empty()) {
    auto range = parse_int_range(s.metric_days, 0, s.days - 1);
    if (!range)
      return reader.at(metric_days, fmt::format("sweep.metric_days: {} (days 0..{})",
                                                range.error().message, s.days - 1));
    grid.first_metric_day = range->first;
    grid.last_metric_day = range->last;
  }
  if (metrics) {
    const auto* list = metrics->as_array();
    if (!list || list->empty())
      return reader.at(metrics, fmt::format("sweep.metrics: a list of metrics ({})",
                                            fmt::join(metric_names(), ", ")));
    const auto& info = sweep_settings().find("figure_metric")->info;
    for (const auto& item : *list) {
      auto value = app::setting_value(item);
      auto i = value ? st::check_choice(info, *value)
                     : Expected<std::size_t>(Error{ErrorCode::invalid_input, "not text"});
      if (!i) return reader.at(&item, fmt::format("sweep.metrics: {}", i.error().message));
      const auto m = metric_choices()[*i].second;
      if (std::find(grid.metrics.begin(), grid.metrics.end(), m) != grid.metrics.end())
        return reader.at(&item, fmt::format("sweep.metrics: {} is named twice", to_string(m)));
      grid.metrics.push_back(m);
    }
  } else {
    grid.metrics = {Metric::mean_ri, Metric::median_ri, Metric::worst_ri, Metric::resets};
  }
  const bool wants_gain =
      std::find(grid.metrics.begin(), grid.metrics.end(), Metric::gain) != grid.metrics.end();
  if (wants_gain && !grid.baseline)
    return reader.at(metrics, "sweep.metrics: gain needs sweep.baseline (a policy, e.g. \"wait\")");
  if (!wants_gain) grid.baseline.reset();  // flown only for the gain
  if (std::find(grid.metrics.begin(), grid.metrics.end(), grid.figure_metric) == grid.metrics.end())
    grid.figure_metric = grid.metrics.front();

  // [axes]: in file order; one value is a fixed setting, two or more an axis.
  std::map<std::string, const toml::node*> fixed;
  std::set<std::string> qualified_seen;
  if (axes) {
    // toml++ keeps a table's keys sorted: the axes in the order the file writes them.
    std::vector<std::pair<std::string, const toml::node*>> in_file_order;
    for (const auto& [key, node] : *axes) in_file_order.emplace_back(std::string(key.str()), &node);
    std::stable_sort(in_file_order.begin(), in_file_order.end(), [](const auto& a, const auto& b) {
      const auto pa = a.second->source().begin, pb = b.second->source().begin;
      return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
    });
    // [axes.world_parameters]: one axis per parameter of the world file, in its place.
    for (std::size_t i = 0; i < in_file_order.size(); ++i) {
      if (in_file_order[i].first != "world_parameters") continue;
      const auto* table = in_file_order[i].second->as_table();
      if (!table)
        return reader.at(in_file_order[i].second,
                         "axes.world_parameters: a table of world parameters "
                         "([axes.world_parameters] high = [0.5, 0.6])");
      std::vector<std::pair<std::string, const toml::node*>> inner;
      for (const auto& [key, node] : *table)
        inner.emplace_back(std::string(kWorldParameterSection) + std::string(key.str()), &node);
      std::stable_sort(inner.begin(), inner.end(), [](const auto& a, const auto& b) {
        const auto pa = a.second->source().begin, pb = b.second->source().begin;
        return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
      });
      in_file_order.erase(in_file_order.begin() + static_cast<std::ptrdiff_t>(i));
      in_file_order.insert(in_file_order.begin() + static_cast<std::ptrdiff_t>(i), inner.begin(),
                           inner.end());
      break;
    }
    for (const auto& [name, node_ptr] : in_file_order) {
      const toml::node& node = *node_ptr;
      std::optional<AxisSetting> parameter;
      if (name.compare(0, kWorldParameterSection.size(), kWorldParameterSection) == 0)
        parameter = world_parameter_setting(name.substr(kWorldParameterSection.size()));
      const auto* setting = parameter ? &*parameter : find_axis_setting(name);
      if (!setting)
        return reader.at(&node, fmt::format("axes.{}: unknown setting{}", name,
                                            st::did_you_mean(name, axis_names())));
      if (!qualified_seen.insert(setting->qualified).second)
        return reader.at(&node,
                         fmt::format("axes.{}: {} is given twice", name, setting->qualified));
      Axis axis;
      if (auto ok = reader.read_axis(*setting, name, node, axis); !ok) return ok.error();
      if (axis.values.size() == 1) {
        if (auto ok = setting->field.set(grid.base, axis.values.front()); !ok)
          return reader.at(&node, fmt::format("axes.{}: {}", name, ok.error().message));
        fixed[name] = &node;
        continue;
      }
      grid.axes.push_back(std::move(axis));
    }
  }
  // Dimensions: each axis alone, but a zip group's axes move together.
  std::vector<int> group_of(grid.axes.size(), -1);
  std::vector<std::vector<std::size_t>> groups;
  if (zip) {
    auto read = reader.name_groups(*zip, "zip", grid, fixed);
    if (!read) return read.error();
    groups = std::move(*read);
    const auto* list = zip->as_array();
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const auto* node = list->get(g);
      if (groups[g].size() < 2)
        return reader.at(node, "sweep.zip: a zip group names two axes or more");
      for (auto a : groups[g]) {
        if (group_of[a] >= 0)
          return reader.at(node,
                           fmt::format("sweep.zip: {} is in two zip groups", grid.axes[a].name));
        group_of[a] = static_cast<int>(g);
        if (grid.axes[a].values.size() != grid.axes[groups[g].front()].values.size())
          return reader.at(node,
                           fmt::format("sweep.zip: {} has {} values but {} has {}: zipped axes "
                                       "have as many values",
                                       grid.axes[a].name, grid.axes[a].values.size(),
                                       grid.axes[groups[g].front()].name,
                                       grid.axes[groups[g].front()].values.size()));
      }
    }
  }
  std::vector<bool> placed(groups.size(), false);
  for (std::size_t a = 0; a < grid.axes.size(); ++a) {
    if (group_of[a] < 0) {
      grid.dimensions.push_back({a});
    } else if (!placed[static_cast<std::size_t>(group_of[a])]) {
      placed[static_cast<std::size_t>(group_of[a])] = true;
      auto group = groups[static_cast<std::size_t>(group_of[a])];
      std::sort(group.begin(), group.end());
      grid.dimensions.push_back(group);
    }
  }
  double cells = 1;
  for (const auto& d : grid.dimensions)
    cells *= static_cast<double>(grid.axes[d.front()].values.size());
  if (cells > 1e9)
    return reader.at(axes, fmt::format("[axes]: {:.0f} cells: a grid has at most 10^9", cells));
  if (heatmaps) {
    auto read = reader.name_groups(*heatmaps, "heatmaps", grid, fixed);
    if (!read) return read.error();
    const auto* list = heatmaps->as_array();
    for (std::size_t h = 0; h < read->size(); ++h) {
      if ((*read)[h].size() != 2)
        return reader.at(list->get(h), "sweep.heatmaps: a heatmap names two axes");
      grid.heatmaps.emplace_back((*read)[h][0], (*read)[h][1]);
    }
  }
  if (auto ok = check_files(grid, reader, fixed); !ok) return ok.error();
  return grid;
}

Expected<Grid> load_grid(const std::filesystem::path& file) {
  auto text = read_input_file(file.string(), "grid");
  if (!text) return text.error();
  return parse_grid(*text, file.string());
}

}  // namespace staygo::sweep
