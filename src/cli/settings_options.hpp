#pragma once
// Command-line options for declared settings (core/settings.hpp): the option's name, its
// --help line (description, unit, range, default) and its check all come from the
// declaration, so an option reads and refuses a value exactly as the setup TOML and the
// experience store do ("--memory: 0 is outside 1..1000000 or inf entries", exit status 2).
#include <CLI/CLI.hpp>

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/registry.hpp"
#include "core/settings.hpp"

namespace staygo::cli {

// Adds the setting's option (info.option) to `app`, writing into `target` when given. The
// default shown is target's value when the option is added (the command's own default).
// `target` and `schema` must outlive the parse.
template <typename S>
CLI::Option* add_setting(CLI::App& app, const settings::Schema<S>& schema, S& target,
                         std::string_view name) {
  const auto* field = schema.find(name);
  if (!field || field->info.option.empty())
    throw std::logic_error("add_setting: no option for setting '" + std::string(name) + "'");
  settings::Info shown = field->info;
  shown.default_text = settings::to_text(field->get(target));
  const std::string option = field->info.option;
  auto* opt = app.add_option_function<std::string>(
      option,
      [&schema, &target, key = std::string(name), option](const std::string& text) {
        if (auto ok = schema.set(target, key, settings::Value(text)); !ok)
          throw CLI::ValidationError(option, ok.error().message);
      },
      shown.help());
  opt->type_name(field->info.kind == settings::Kind::choice ? "CHOICE"
                 : field->info.kind == settings::Kind::text ? "TEXT"
                                                            : "VALUE");
  return opt;
}

// A check of one option value (or each element of a list option) by a declaration, for an
// option that is not itself a setting but takes its values (validate's --proc-time list takes
// procT values): the declaration's words, "-1 is outside [0, 86400] s".
inline CLI::Validator declared_value(const settings::Info& info) {
  return CLI::Validator(
      [info](std::string& text) -> std::string {
        const settings::Value value(text);
        if (info.kind == settings::Kind::number || info.kind == settings::Kind::numbers) {
          if (auto ok = settings::check_number(info, value); !ok) return ok.error().message;
        } else if (auto ok = settings::check_count(info, value); !ok) {
          return ok.error().message;
        }
        return {};
      },
      info.range_text());
}

// A setting whose struct is only known after parsing (reproduce's --traces over the setup
// file's): the option's text is checked at once against the declaration and kept in `text`,
// to be applied later with Schema::set (which then cannot fail).
template <typename S>
CLI::Option* add_setting_override(CLI::App& app, const settings::Schema<S>& schema,
                                  std::string_view name, std::optional<std::string>& text) {
  const auto* field = schema.find(name);
  if (!field || field->info.option.empty())
    throw std::logic_error("add_setting_override: no option for '" + std::string(name) + "'");
  const std::string option = field->info.option;
  return app.add_option_function<std::string>(
      option,
      [&schema, &text, key = std::string(name), option](const std::string& given) {
        S scratch{};
        if (auto ok = schema.set(scratch, key, settings::Value(given)); !ok)
          throw CLI::ValidationError(option, ok.error().message);
        text = given;
      },
      field->info.help());
}

// A command's settings on its command line, from the registry (core/registry.hpp): for every
// setting the registry says the command uses, its named option when it declares one
// (`--proc-time`) and `--set NAME=VALUE` (repeatable, any of them by qualified name), both
// checked by the declaration and written into the struct bound to its section. An error names
// the option ("--proc-time: -1 is outside [0, 86400] s", "--set: mission.proc_time_s: ...").
// Assignments are kept in the order given (named options first), so a command whose structs
// are only known after parsing (reproduce and bench over their --setup file) replays them.
class CommandSettings {
 public:
  CommandSettings(std::string command, const settings::Registry& registry)
      : command_(std::move(command)), registry_(&registry) {}

  // The section's struct (it must outlive the parse).
  template <typename S>
  CommandSettings& bind(std::string section, const settings::Schema<S>& schema, S& target) {
    bindings_.add(settings::Binding(std::move(section), schema, target));
    return *this;
  }
  // Adds the named options (but of the qualified names in `without`, which the command spells
  // its own way) and --set. Every setting the registry gives the command must be bound
  // (std::logic_error), unless `only_bound` (the Python module's partial option sets).
  void add_to(CLI::App& app, const std::vector<std::string>& without = {}, bool only_bound = false);

  // Whether the setting was given, by its option or --set.
  bool given(std::string_view qualified) const;
  // The named option added for `qualified`, or nullptr.
  CLI::Option* option(std::string_view qualified) const;
  // The assignments given, in order: (qualified name, value text).
  const std::vector<std::pair<std::string, std::string>>& assignments() const {
    return assignments_;
  }
  // Sets every assignment again on `other` (their values were checked when parsed).
  Status replay(const settings::Bindings& other) const;
  const settings::Bindings& bindings() const { return bindings_; }
  const std::string& command() const { return command_; }

 private:
  std::string command_;
  const settings::Registry* registry_;
  settings::Bindings bindings_;
  std::vector<std::pair<std::string, std::string>> assignments_;
  std::vector<std::pair<std::string, CLI::Option*>> options_;
};

}  // namespace staygo::cli
